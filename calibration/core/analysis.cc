#include "core/analysis.h"

#include <cmath>
#include <sstream>

#include "base/format.h"

namespace wt::calib {
namespace {

constexpr double kPoorRelativeError = 0.25;  // SE above 25 % of the value: poorly determined
constexpr double kHighCorrelation = 0.98;    // |rho| above this: the pair is not separable
constexpr double kIllConditioned = 1e8;      // of the range-scaled Jacobian
constexpr double kAutocorrelated = 0.5;      // lag-1 autocorrelation of the residuals
constexpr double kUnconvergedStep = 0.5;     // Gauss-Newton step above 0.5 SE: not converged

std::string Format(double x) { return FormatSignificant(x, 3); }

// The Jacobian and the residuals as AnalyzeFit maps them (kept as maps: the same expressions
// as before the split, so that the same vectorised reductions run).
using JacobianMap = Eigen::Map<const Eigen::MatrixXd>;
using ResidualMap = Eigen::Map<const Eigen::VectorXd>;

// The parameters' values, bounds and whether each ended at a bound (no simulation).
std::vector<ParameterEstimate> DescribeParameters(const CalibrationProblem& problem,
                                                  const std::vector<double>& u) {
  std::vector<ParameterEstimate> estimates;
  for (int j = 0; j < problem.num_parameters(); ++j) {
    const ParameterInfo& p = problem.parameters()[j];
    ParameterEstimate e;
    e.name = p.name;
    e.log = p.log;
    e.initial = problem.ToPhysical(j, p.initial);
    e.lower = problem.ToPhysical(j, p.lower);
    e.upper = problem.ToPhysical(j, p.upper);
    e.value = problem.ToPhysical(j, u[j]);
    const double range = p.upper - p.lower;
    e.at_bound = u[j] - p.lower < 1e-6 * range || p.upper - u[j] < 1e-6 * range;
    estimates.push_back(e);
  }
  return estimates;
}

// J = U S V' by SVD, with (J'J)^-1 = V S^-2 V' (small singular values floored at the
// tolerance) and C = s^2 (J'J)^-1.
struct Decomposition {
  Eigen::MatrixXd v;
  Eigen::VectorXd inverse_sq;  // S^-2
  Eigen::MatrixXd covariance;
};

Decomposition Decompose(const JacobianMap& jacobian, double s2) {
  const int m = static_cast<int>(jacobian.rows()), n = static_cast<int>(jacobian.cols());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  const double tolerance = sigma(0) * 1e-12 * std::max(m, n);
  Decomposition d;
  d.inverse_sq = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k)
    d.inverse_sq(k) =
        sigma(k) > tolerance ? 1.0 / (sigma(k) * sigma(k)) : 1.0 / (tolerance * tolerance);
  d.v = svd.matrixV();
  d.covariance = s2 * svd.matrixV() * d.inverse_sq.asDiagonal() * svd.matrixV().transpose();
  return d;
}

// Conditioning with columns scaled by the parameter ranges (unit-free).
double ScaledConditionNumber(const CalibrationProblem& problem, const JacobianMap& jacobian) {
  const int n = problem.num_parameters();
  Eigen::MatrixXd scaled = jacobian;
  for (int j = 0; j < n; ++j)
    scaled.col(j) *= problem.parameters()[j].upper - problem.parameters()[j].lower;
  Eigen::JacobiSVD<Eigen::MatrixXd> scaled_svd(scaled);
  const Eigen::VectorXd ss = scaled_svd.singularValues();
  return ss(n - 1) > 0 ? ss(0) / ss(n - 1) : INFINITY;
}

// Standard errors (delta method), sensitivities and the poorly-determined warnings.
void EstimateErrors(const CalibrationProblem& problem, const JacobianMap& jacobian,
                    const Eigen::MatrixXd& covariance, FitAnalysis& a) {
  const int n = problem.num_parameters(), m = problem.num_residuals();
  for (int j = 0; j < n; ++j) {
    ParameterEstimate& e = a.parameters[j];
    const double se_u = std::sqrt(std::max(covariance(j, j), 0.0));
    e.standard_error = e.log ? e.value * se_u : se_u;
    e.relative_error = e.standard_error / std::abs(e.value);
    // RMS residual change per 1 % change of the value.
    const double du = e.log ? 0.01 : 0.01 * std::abs(e.value);
    e.sensitivity = jacobian.col(j).norm() * du / std::sqrt(static_cast<double>(m));
    const bool nuisance = problem.parameters()[j].kind != ParameterInfo::Kind::kModel;
    const double relative = nuisance ? e.standard_error / (e.upper - e.lower) : e.relative_error;
    if (!(relative <= kPoorRelativeError)) {
      e.well_determined = false;
      a.warnings.push_back(e.name + " is poorly determined: standard error " +
                           Format(e.standard_error) + " (" + Format(100 * relative) +
                           (nuisance ? " % of its range)" : " % of its value)") +
                           "; the data do not pin it down");
    }
    if (e.at_bound) a.warnings.push_back(e.name + " ended at a bound: its error is not reliable");
  }
}

// Convergence check: the Gauss-Newton step from the best point, -(J'J)^-1 J'r, should be
// small against the standard errors; a derivative-free method can stop on its cost tolerance
// well before that.
void CheckConvergence(const CalibrationProblem& problem, const std::vector<double>& u,
                      const JacobianMap& jacobian, const ResidualMap& residuals,
                      const Decomposition& d, FitAnalysis& a) {
  const Eigen::VectorXd step =
      -(d.v * d.inverse_sq.asDiagonal() * d.v.transpose()) * (jacobian.transpose() * residuals);
  for (int j = 0; j < problem.num_parameters(); ++j) {
    const double se_u = std::sqrt(std::max(d.covariance(j, j), 0.0));
    const ParameterInfo& p = problem.parameters()[j];
    const bool room = u[j] + step(j) > p.lower && u[j] + step(j) < p.upper;
    if (se_u > 0 && room && std::abs(step(j)) > kUnconvergedStep * se_u) {
      a.converged = false;
      a.warnings.push_back(
          "the fit has not converged: a Gauss-Newton step from the best point "
          "would move " +
          a.parameters[j].name + " by " + Format(std::abs(step(j)) / se_u) +
          " standard errors; restart from case.fitted.toml or use ceres_lm");
    }
  }
}

// Lag-1 autocorrelation of the trace residuals (within each channel).
void CheckAutocorrelation(int traces, const std::vector<double>& r, FitAnalysis& a) {
  if (traces <= 2) return;
  double num = 0, den = 0;
  for (int i = 0; i < traces; ++i) {
    den += r[i] * r[i];
    if (i + 1 < traces) num += r[i] * r[i + 1];
  }
  a.residual_lag1_autocorrelation = den > 0 ? num / den : 0;
  if (a.residual_lag1_autocorrelation > kAutocorrelated) {
    const double rho = a.residual_lag1_autocorrelation;
    a.warnings.push_back("the trace residuals are autocorrelated (lag-1 " + Format(rho) +
                         "): the standard errors are optimistic, by about a factor " +
                         Format(std::sqrt((1 + rho) / (1 - rho))));
  }
}

}  // namespace

FitAnalysis AnalyzeFit(const CalibrationProblem& problem, const std::vector<double>& u) {
  FitAnalysis a;
  const int n = problem.num_parameters(), m = problem.num_residuals();
  std::vector<double> r(m), jacobian(static_cast<size_t>(m) * n);
  std::string error;
  a.parameters = DescribeParameters(problem, u);
  if (!problem.Residuals(u, r, &error, "analysis") || !problem.Jacobian(u, r, jacobian, &error)) {
    a.warnings.push_back("the Jacobian at the best point could not be computed: " + error);
    return a;
  }
  a.jacobian_ok = true;
  const JacobianMap J(jacobian.data(), m, n);
  const ResidualMap res(r.data(), m);
  const double cost = 0.5 * res.squaredNorm();
  a.s2 = m > n ? 2 * cost / (m - n) : NAN;
  const Decomposition d = Decompose(J, a.s2);
  a.condition_number = ScaledConditionNumber(problem, J);
  a.correlation = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j)
        a.correlation(i, j) =
            d.covariance(i, j) / std::sqrt(d.covariance(i, i) * d.covariance(j, j));
  EstimateErrors(problem, J, d.covariance, a);
  CheckConvergence(problem, u, J, res, d, a);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::abs(a.correlation(i, j)) > kHighCorrelation)
        a.warnings.push_back(a.parameters[i].name + " and " + a.parameters[j].name +
                             " are correlated (" + Format(a.correlation(i, j)) +
                             "): the data constrain a combination of them, not each one");
  if (a.condition_number > kIllConditioned)
    a.warnings.push_back("the problem is ill-conditioned (condition number " +
                         Format(a.condition_number) + ")");
  CheckAutocorrelation(problem.num_trace_residuals(), r, a);
  return a;
}

}  // namespace wt::calib
