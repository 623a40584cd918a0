#include "integration/generalized_alpha.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/errors.h"

namespace wt {

GeneralizedAlphaOptions GeneralizedAlphaOptions::Newmark(double dt) {
  GeneralizedAlphaOptions o;
  o.time_step = dt;
  return o;
}

GeneralizedAlphaOptions GeneralizedAlphaOptions::ChungHulbert(double dt, double rho_infinity) {
  // Chung & Hulbert (1993), eqs. (25), (17), (20), in the convention x_{n+1-a}.
  GeneralizedAlphaOptions o;
  o.time_step = dt;
  o.alpha_m = (2 * rho_infinity - 1) / (rho_infinity + 1);
  o.alpha_f = rho_infinity / (rho_infinity + 1);
  o.gamma = 0.5 - o.alpha_m + o.alpha_f;
  o.beta = 0.25 * std::pow(1 - o.alpha_m + o.alpha_f, 2);
  return o;
}

GeneralizedAlphaOptions GeneralizedAlphaOptions::Hht(double dt, double alpha) {
  GeneralizedAlphaOptions o;
  o.time_step = dt;
  o.alpha_m = 0.0;
  o.alpha_f = alpha;
  o.gamma = 0.5 + alpha;
  o.beta = 0.25 * (1 + alpha) * (1 + alpha);
  return o;
}

bool GeneralizedAlphaOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(time_step > 0) || !std::isfinite(time_step)) return fail("time_step must be > 0");
  if (!(alpha_m <= alpha_f && alpha_f <= 0.5))
    return fail("unconditional stability needs alpha_m <= alpha_f <= 1/2");
  if (!(beta >= 0.25 + 0.5 * (alpha_f - alpha_m) - 1e-12))
    return fail("unconditional stability needs beta >= 1/4 + (alpha_f - alpha_m)/2");
  if (!(gamma > 0)) return fail("gamma must be > 0");
  return newton.IsValid(error);
}

GeneralizedAlpha::GeneralizedAlpha(const SecondOrderSystem& system,
                                   std::span<LocalNonlinearity* const> nonlinearities,
                                   const GeneralizedAlphaOptions& options)
    : system_(system),
      local_set_(nonlinearities),
      nonlinearity_(local_set_.empty() ? nullptr : &local_set_),
      options_(options),
      newton_(options.newton) {
  std::string error;
  WT_CHECK(options_.IsValid(&error), error);
  const double dt = options_.time_step, b = options_.beta, g = options_.gamma;
  const SparseMatrix effective = ((1 - options_.alpha_m) / (b * dt * dt)) * system_.mass +
                                 ((1 - options_.alpha_f) * g / (b * dt)) * system_.damping +
                                 (1 - options_.alpha_f) * system_.stiffness;
  factor_.compute(effective);
  WT_CHECK(factor_.info() == Eigen::Success, "the effective matrix is not factorable");

  const int n = system_.size();
  response_column_.assign(n, -1);
  std::vector<int> potential = nonlinearity_ ? nonlinearity_->PotentialDofs() : std::vector<int>{};
  std::sort(potential.begin(), potential.end());
  potential.erase(std::unique(potential.begin(), potential.end()), potential.end());
  responses_.resize(n, static_cast<Eigen::Index>(potential.size()));
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
  for (size_t c = 0; c < potential.size(); ++c) {
    const int dof = potential[c];
    WT_CHECK(dof >= 0 && dof < n, "potential local DOF out of range");
    unit(dof) = 1.0;
    responses_.col(static_cast<Eigen::Index>(c)) = factor_.solve(unit);
    unit(dof) = 0.0;
    response_column_[dof] = static_cast<int>(c);
  }
  for (Eigen::VectorXd* v : {&u_, &v_, &a_, &rhs_, &work_, &predicted_, &a_bar_, &v_bar_})
    v->setZero(n);
}

std::string GeneralizedAlpha::name() const {
  std::ostringstream s;
  s << "generalized-alpha (alpha_m=" << options_.alpha_m << ", alpha_f=" << options_.alpha_f
    << ", beta=" << options_.beta << ", gamma=" << options_.gamma << ")";
  return s.str();
}

void GeneralizedAlpha::Initialize(double t0, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                                  const Eigen::VectorXd& a0) {
  time_ = t0;
  u_ = u0;
  v_ = v0;
  a_ = a0;
  newton_.Reset();
  if (!nonlinearity_) return;
  const LocalVector force = nonlinearity_->AcceptStateAt(t0, u_, v_);
  newton_.Record(nonlinearity_->dofs(), force);
}

void GeneralizedAlpha::Predict() {
  const double dt = options_.time_step, b = options_.beta, g = options_.gamma;
  const double am = options_.alpha_m, af = options_.alpha_f;
  const double c0 = 1.0 / (b * dt * dt), c1 = g / (b * dt);
  // Affine parts of a(u) = c0 u + a_bar and v(u) = c1 u + v_bar.
  a_bar_ = -c0 * u_ - (c0 * dt) * v_ - (0.5 / b - 1.0) * a_;
  v_bar_ = -c1 * u_ + (1.0 - g / b) * v_ + (dt * (1.0 - 0.5 * g / b)) * a_;
  rhs_ = system_.constant_load;
  work_ = (1 - am) * a_bar_ + am * a_;
  rhs_.noalias() -= system_.mass * work_;
  work_ = (1 - af) * v_bar_ + af * v_;
  rhs_.noalias() -= system_.damping * work_;
  if (af != 0.0) {
    work_.noalias() = system_.stiffness * u_;
    rhs_ -= af * work_;
    const LocalForceHistory& history = newton_.history();
    const std::vector<int>& last_dofs = history.last_dofs();
    for (size_t i = 0; i < last_dofs.size(); ++i)
      rhs_(last_dofs[i]) += af * history.last_force()(static_cast<Eigen::Index>(i));
  }
  predicted_ = factor_.solve(rhs_);
}

void GeneralizedAlpha::SolveLocal(std::span<const int> dofs, long step_index, double t_next) {
  const double af = options_.alpha_f;
  const int m = static_cast<int>(dofs.size());
  LocalLinearization& linear = newton_.Linearization(m);
  // H = (1 - alpha_f) K_eff^-1 restricted to S; v_S = c1 u_S + v_bar.
  for (int j = 0; j < m; ++j) {
    const int column = response_column_[dofs[j]];
    WT_CHECK(column >= 0, "local DOF outside the precomputed set");
    for (int i = 0; i < m; ++i) linear.flexibility(i, j) = (1 - af) * responses_(dofs[i], column);
  }
  for (int i = 0; i < m; ++i) {
    linear.predicted(i) = predicted_(dofs[i]);
    linear.velocity_offset(i) = v_bar_(dofs[i]);
  }
  linear.rate = options_.gamma / (options_.beta * options_.time_step);
  const LocalNewtonResult result = newton_.Solve(nonlinearity_, dofs);
  if (!result.converged())
    ThrowContactNotConverged(step_index, t_next, options_.newton.max_iterations);
  const LocalVector& force = newton_.force();
  for (int j = 0; j < m; ++j)
    predicted_.noalias() += ((1 - af) * force(j)) * responses_.col(response_column_[dofs[j]]);
  stats_.newton_iterations += result.iterations;
  stats_.max_newton_iterations = std::max(stats_.max_newton_iterations, result.iterations);
}

void GeneralizedAlpha::Step() {
  const double dt = options_.time_step, b = options_.beta, g = options_.gamma;
  const double c0 = 1.0 / (b * dt * dt), c1 = g / (b * dt);
  const long step_index = stats_.steps + 1;
  const double t_next = time_ + dt;

  Predict();
  std::span<const int> dofs;
  if (nonlinearity_) {
    nonlinearity_->BeginStep(t_next);
    dofs = nonlinearity_->dofs();
  }
  const int m = static_cast<int>(dofs.size());
  if (m > 0) SolveLocal(dofs, step_index, t_next);
  if (nonlinearity_) nonlinearity_->AcceptStep();

  // Newmark updates from the new displacement.
  a_bar_ += c0 * predicted_;  // a_{n+1}
  v_bar_ += c1 * predicted_;  // v_{n+1}
  u_.swap(predicted_);
  a_.swap(a_bar_);
  v_.swap(v_bar_);
  newton_.Record(dofs, m > 0 ? newton_.force() : LocalVector());
  time_ = t_next;
  ++stats_.steps;
  if ((stats_.steps & 63) == 0 || m == 0) {
    const double size = u_.cwiseAbs().maxCoeff();
    if (!std::isfinite(size) || size > 1.0 || !v_.allFinite()) {
      ThrowDiverged(step_index, t_next, size);
    }
  }
}

}  // namespace wt
