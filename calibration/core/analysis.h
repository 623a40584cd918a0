// How far to trust a fit: covariance, standard errors, correlations, conditioning and
// identifiability, from the Jacobian at the best point.
//
// Covariance (optimiser coordinates u): C = s^2 (J'J)^-1 with s^2 = 2 cost / (m - n), computed
// by SVD (J = U S V', C = s^2 V S^-2 V'). Standard errors of physical values by the delta
// method (x = exp(u) for log-scaled parameters: SE_x = x SE_u).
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
  bool at_bound = false;
};

struct FitAnalysis {
  std::vector<ParameterEstimate> parameters;
  Eigen::MatrixXd correlation;
  double condition_number = NAN;               // of J with columns scaled to the parameter ranges
  double s2 = NAN;                             // residual variance factor 2 cost / (m - n)
  double residual_lag1_autocorrelation = NAN;  // of the trace residuals
  std::vector<std::string> warnings;
  bool jacobian_ok = false;
  bool converged = true;  // the Gauss-Newton step from the fit is below 0.5 SE everywhere
};

// Evaluates r and J at u (2 + n simulations, the Jacobian's in parallel).
FitAnalysis AnalyzeFit(const CalibrationProblem& problem, const std::vector<double>& u);

}  // namespace wt::calib
