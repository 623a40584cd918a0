#include "model/piecewise_newton.h"

#include <Eigen/LU>
#include <cmath>

namespace wt {

bool SolvePiecewiseNewton(const StaticResidual& residual,
                          const LocalNonlinearity::LocalVector& scale, double tolerance,
                          LocalNonlinearity::LocalVector* x_pointer, int max_iterations) {
  using LocalVector = LocalNonlinearity::LocalVector;
  using LocalMatrix = LocalNonlinearity::LocalMatrix;
  LocalVector& x = *x_pointer;
  const auto m = x.size();
  LocalVector r(m), trial_r(m), correction(m), trial(m);
  LocalMatrix jacobian(m, m);
  auto merit = [&scale](const LocalVector& v) { return v.cwiseQuotient(scale).squaredNorm(); };
  constexpr double kArmijo = 1e-4;  // fraction of the decrease a full step promises
  constexpr int kHalvings = 40;
  if (!residual(x, &r, &jacobian)) return false;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    // Converged on the residual, not on the correction: at a kink the Jacobian of one side may
    // keep proposing a correction that the other side's residual does not need.
    if (r.cwiseQuotient(scale).cwiseAbs().maxCoeff() <= tolerance) return true;
    correction = jacobian.partialPivLu().solve(r);
    if (!correction.allFinite()) return false;
    const double current = merit(r);
    double step = 1.0;
    for (int halving = 0; halving <= kHalvings; ++halving, step *= 0.5) {
      trial = x - step * correction;
      if (!residual(trial, &trial_r, nullptr)) continue;
      // At the last halving the step is taken anyway: it leaves a kink the merit cannot see.
      if (merit(trial_r) <= (1.0 - kArmijo * step) * current || halving == kHalvings) break;
    }
    x = trial;
    if (!residual(x, &r, &jacobian)) return false;
  }
  return false;
}

}  // namespace wt
