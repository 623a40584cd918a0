// How far to trust a fit: covariance, standard errors, correlations, conditioning and
// identifiability, from the Jacobian at the best point.
//
// Covariance (optimiser coordinates u): C = s^2 (J'J)^-1 with s^2 = 2 cost / (m - n), computed
// by SVD (J = U S V', C = s^2 V S^-2 V'). Standard errors of physical values by the delta
// method (x = exp(u) for log-scaled parameters: SE_x = x SE_u).
//
// Whether the fit describes the data (docs/calibration.md, "When is a fit successful"):
//  * the noise test: over the residual rows with a stated sd (trace channels with noise_sd,
//    targets, priors), s^2 = sum r^2 / nu with nu = rows - n must lie inside the two-sided
//    band [chi^2_{a/2}(nu), chi^2_{1-a/2}(nu)] / nu, a = optimizer.noise_test_significance.
//    Above it: the model does not describe the data or the sd is understated (a failure);
//    below it: the sd is overstated (a warning only: a noise-free exact fit is converged);
//  * no parameter within optimizer.bound_tolerance of its range of a bound, unless its
//    allow_at_bound is set.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/outcome.h"
#include "core/problem.h"

namespace wt::calib {

struct ParameterEstimate {
  std::string name;
  bool log = false;
  double initial = 0, lower = 0, upper = 0;  // physical
  double value = 0;                          // physical
  double standard_error = NAN;               // physical
  double relative_error = NAN;               // SE / |value|
  double sensitivity = 0;  // RMS change of the scaled residuals per 1 % change of the value
  bool well_determined = true;
  bool at_bound = false;          // within optimizer.bound_tolerance of its range of a bound
  bool allowed_at_bound = false;  // the spec's allow_at_bound
};

// The chi-squared test of s^2 against the stated noise.
struct NoiseTest {
  bool applied = false;
  std::string not_applied;          // why not, when not applied
  int degrees_of_freedom = 0;       // rows with a stated sd minus the free parameters
  double s2 = NAN;                  // sum of their squared residuals / degrees_of_freedom
  double significance = NAN;        // two-sided
  double lower = NAN, upper = NAN;  // the band of s^2
  bool above = false, below = false;
};

// Standard normal quantile: z with Phi(z) = probability, by bisection on std::erfc (to ~1e-15).
double NormalQuantile(double probability);
// chi^2 quantile with `dof` degrees of freedom at `probability`, by the Wilson-Hilferty
// approximation dof (1 - 2/(9 dof) + z sqrt(2/(9 dof)))^3: relative error below 1e-3 for
// dof >= 30 at the 1e-3 tails, a few % for dof < 10 (the band is then approximate).
double ChiSquaredQuantile(double probability, int dof);

struct FitAnalysis {
  std::vector<ParameterEstimate> parameters;
  Eigen::MatrixXd correlation;
  double condition_number = NAN;               // of J with columns scaled to the parameter ranges
  double s2 = NAN;                             // residual variance factor 2 cost / (m - n)
  double residual_lag1_autocorrelation = NAN;  // of the trace residuals
  std::vector<std::string> warnings;
  bool jacobian_ok = false;
  // The Gauss-Newton step from the fit is below 0.5 SE everywhere (false as well when the
  // Jacobian at the fit could not be computed).
  bool converged = true;
  NoiseTest noise;
  bool bounds_ok = true;  // no parameter at a bound without allow_at_bound
  // The residuals are consistent with the stated noise (or the test was not applied) and no
  // parameter sits on a bound it may not sit on.
  bool DescribesData() const { return !noise.above && bounds_ok; }
};

// Evaluates r and J at u (2 + n simulations, the Jacobian's in parallel).
FitAnalysis AnalyzeFit(const CalibrationProblem& problem, const std::vector<double>& u);

}  // namespace wt::calib
