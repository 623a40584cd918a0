#include "ceres/ceres_solver.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

#include "base/interrupt.h"

namespace wt::calib {
namespace {

// Residuals and Jacobian of the whole problem at one point, shared by the per-row cost
// functions (Ceres evaluates all residual blocks at the same parameters in turn).
class SharedEvaluation {
 public:
  SharedEvaluation(const CalibrationProblem& problem, double band_hz)
      : problem_(problem), band_hz_(band_hz) {}

  // Row `row` of r and (if wanted) of J at u; false if the simulation failed.
  bool Row(const double* u, int row, double* residual, double* jacobian_row) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int n = problem_.num_parameters(), m = problem_.num_residuals();
    const bool same = !u_.empty() && std::equal(u_.begin(), u_.end(), u);
    if (!same) {
      u_.assign(u, u + n);
      r_.assign(m, 0.0);
      ok_ = problem_.Residuals(u_, r_, &error_, "residual", band_hz_);
      has_jacobian_ = false;
    }
    if (!ok_) return false;
    if (jacobian_row && !has_jacobian_) {
      jacobian_.assign(static_cast<size_t>(m) * n, 0.0);
      jacobian_ok_ = problem_.Jacobian(u_, r_, jacobian_, &error_, band_hz_);
      has_jacobian_ = true;
    }
    *residual = r_[row];
    if (jacobian_row) {
      if (!jacobian_ok_) return false;
      for (int j = 0; j < n; ++j) jacobian_row[j] = jacobian_[static_cast<size_t>(j) * m + row];
    }
    return true;
  }
  const std::string& error() const { return error_; }

 private:
  const CalibrationProblem& problem_;
  const double band_hz_;
  std::mutex mutex_;
  std::vector<double> u_, r_, jacobian_;  // jacobian_ column-major m x n
  bool ok_ = false, has_jacobian_ = false, jacobian_ok_ = false;
  std::string error_;
};

// One residual of the problem: residual block of size 1 over the single parameter block u.
class RowCost final : public ceres::CostFunction {
 public:
  RowCost(SharedEvaluation* shared, int row, int n) : shared_(shared), row_(row) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return shared_->Row(parameters[0], row_, residuals,
                        jacobians && jacobians[0] ? jacobians[0] : nullptr);
  }

 private:
  SharedEvaluation* shared_;
  int row_;
};

class Progress final : public ceres::IterationCallback {
 public:
  // evaluations_before: the problem's evaluations before this start (the budget is per start).
  Progress(const CalibrationProblem& problem, const double* u, const OptimizerSettings& settings,
           long evaluations_before, bool* interrupted, bool* budget_exhausted)
      : problem_(problem),
        u_(u),
        settings_(settings),
        evaluations_before_(evaluations_before),
        interrupted_(interrupted),
        budget_exhausted_(budget_exhausted),
        start_(std::chrono::steady_clock::now()) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ostringstream line;
    line << "ceres iteration " << s.iteration << " cost " << s.cost << " best [";
    for (int j = 0; j < problem_.num_parameters(); ++j)
      line << (j ? ", " : "") << problem_.parameters()[j].name << "="
           << problem_.ToPhysical(j, u_[j]);
    const long used = static_cast<long>(problem_.evaluations().size()) - evaluations_before_;
    line << "] evaluations " << used << " simulations " << problem_.simulations() << " t=" << t
         << " s\n";
    std::cerr << line.str();
    if (InterruptRequested()) {
      *interrupted_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    if (used >= settings_.max_evaluations) {
      *budget_exhausted_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const CalibrationProblem& problem_;
  const double* u_;
  const OptimizerSettings& settings_;
  long evaluations_before_;
  bool* interrupted_;
  bool* budget_exhausted_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

SolverOutcome SolveWithCeres(const CalibrationProblem& problem, std::span<const double> u0,
                             const OptimizerSettings& settings, double band_hz) {
  const int n = problem.num_parameters(), m = problem.num_residuals();
  const long evaluations_before = static_cast<long>(problem.evaluations().size());
  std::vector<double> u(u0.begin(), u0.end());
  SharedEvaluation shared(problem, band_hz);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  for (int row = 0; row < m; ++row) {
    ceres::LossFunction* loss = nullptr;
    if (row < problem.num_trace_residuals()) {
      if (settings.robust_loss == RobustLoss::kHuber)
        loss = new ceres::HuberLoss(settings.robust_scale);
      else if (settings.robust_loss == RobustLoss::kCauchy)
        loss = new ceres::CauchyLoss(settings.robust_scale);
    }
    ceres_problem.AddResidualBlock(new RowCost(&shared, row, n), loss, u.data());
  }
  for (int j = 0; j < n; ++j) {
    ceres_problem.SetParameterLowerBound(u.data(), j, problem.parameters()[j].lower);
    ceres_problem.SetParameterUpperBound(u.data(), j, problem.parameters()[j].upper);
  }
  ceres::Solver::Options options;
  options.trust_region_strategy_type =
      settings.method == Method::kCeresDogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = settings.relative_tolerance;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-6;  // relative, in optimiser coordinates
  // Once at the minimum, finite-difference noise makes every further step "unsuccessful";
  // stop when the trust region has collapsed instead of shrinking it to 1e-32.
  options.min_trust_region_radius = 1e-9;
  options.max_consecutive_nonmonotonic_steps = 0;
  // With bounds, Ceres runs a projected line search along each trust-region step; its default
  // cubic interpolation asks for the gradient at every trial point, i.e. our whole
  // finite-difference Jacobian (n simulations) for a step that is then often rejected.
  // Bisection needs costs only: a rejected step costs one simulation.
  options.line_search_interpolation_type = ceres::BISECTION;
  options.num_threads = 1;  // our Jacobian is already parallel
  options.logging_type = ceres::SILENT;
  options.update_state_every_iteration = true;
  bool interrupted = false, budget_exhausted = false;
  Progress progress(problem, u.data(), settings, evaluations_before, &interrupted,
                    &budget_exhausted);
  options.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);
  interrupted = interrupted || InterruptRequested();  // also before the first iteration ended

  SolverOutcome outcome;
  outcome.u = u;
  // Ceres leaves final_cost at -1 when it could not evaluate the start (a failed simulation,
  // Ctrl-C): no cost, not a cost of -1 that would beat every other start.
  const bool evaluated = !summary.iterations.empty() && summary.initial_cost >= 0.0;
  outcome.cost = evaluated ? summary.final_cost : NAN;
  outcome.iterations = static_cast<int>(summary.iterations.size());
  outcome.evaluations = static_cast<long>(problem.evaluations().size()) - evaluations_before;
  if (interrupted)
    outcome.termination = "interrupted";
  else if (budget_exhausted)
    outcome.termination = "evaluation budget of " + std::to_string(settings.max_evaluations) +
                          " exhausted (optimizer.max_evaluations, per start)";
  else
    outcome.termination = summary.message;
  outcome.success = summary.IsSolutionUsable() && !interrupted && evaluated;
  for (const ceres::IterationSummary& it : summary.iterations)
    outcome.cost_history.push_back(it.cost);
  outcome.brief_report = summary.BriefReport();
  return outcome;
}

}  // namespace wt::calib
