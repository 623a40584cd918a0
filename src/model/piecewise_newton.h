// Newton's method for the static equations of the local nonlinearities with nonlinear supports
// (model/static_equilibrium.cc, model/track_at_rest.cc). The supports' laws are piecewise
// linear at rest, and plain Newton may cycle between the states on either side of a kink, so
// each step is backtracked (halved) until the scaled residual's norm, sum (r_i / scale_i)^2,
// decreases by the Armijo fraction; a trial point the caller refuses (the wheel off the rail)
// is halved too. It converges when the residual is within `tolerance` of each scale (r is a
// displacement error for the track's rows: J = I - F df/du is near the identity), so that a
// damped iteration that stalls off the root is never taken for an equilibrium.
#pragma once

#include <functional>

#include "integration/second_order_system.h"

namespace wt {

// r(x) (and its Jacobian when j is not null) at x; false when x is not admissible.
using StaticResidual =
    std::function<bool(const LocalNonlinearity::LocalVector& x, LocalNonlinearity::LocalVector* r,
                       LocalNonlinearity::LocalMatrix* j)>;

// Solves r(x) = 0 from *x; returns false when it did not converge in `max_iterations`.
bool SolvePiecewiseNewton(const StaticResidual& residual,
                          const LocalNonlinearity::LocalVector& scale, double tolerance,
                          LocalNonlinearity::LocalVector* x, int max_iterations = 200);

}  // namespace wt
