// Simulation::SolveStatic: the track alone under its self-weight and the wheel load; the
// vehicle chain follows from equilibrium (each spring carries the weight above it). The
// contact and the nonlinear supports (a sleeper over a void settles until it touches or hangs
// from the rail) are solved by their own Newton iteration, not LocalNewton: its unknowns are
// their DOFs and the wheel's position, whose equation is the balance of the contact force with
// the vehicle's weight (no wheel row in the flexibility), and its steps are line-searched to
// keep the wheel on the rail.
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "integration/local_nonlinearity_set.h"
#include "model/piecewise_newton.h"
#include "model/simulation.h"
#include "model/track_response.h"

namespace wt {

namespace {

using LocalVector = LocalNonlinearity::LocalVector;
using LocalMatrix = LocalNonlinearity::LocalMatrix;

// The equilibrium of the local nonlinearities `local` (the contact first, then the nonlinear
// supports when `with_supports`): u on S with the track at u_lin + F f(u) and the contact force
// on the wheel balancing `weight`. Starts from `u`; returns the force on S at the solution.
// The contact alone: Newton's method with the steps halved while the wheel would lift off (the
// linear track's path, unchanged). With supports, whose laws have kinks:
// SolvePiecewiseNewton (backtracking on the residual, model/piecewise_newton.h).
LocalVector SolveLocal(LocalNonlinearity* local, int wheel, bool with_supports,
                       const TrackResponse& track, double weight, double hertz_penetration,
                       LocalVector* u_pointer) {
  LocalVector& u = *u_pointer;
  const int m = static_cast<int>(u.size());
  const LocalVector v = LocalVector::Zero(m);
  LocalVector force(m), residual(m), correction(m);
  LocalMatrix dforce_du(m, m), jacobian(m, m);
  auto evaluate_residual = [&](const LocalVector& x, LocalVector* r, LocalMatrix* j) {
    local->Evaluate(x, v, &force, j ? &dforce_du : nullptr, nullptr);
    *r = x - track.u_lin - track.flexibility * force;
    (*r)(wheel) = (force(wheel) + weight) / weight;  // force on the wheel balances its weight
    if (j) {
      *j = LocalMatrix::Identity(m, m) - track.flexibility * dforce_du;
      j->row(wheel) = dforce_du.row(wheel) / weight;
    }
    return force(wheel) < 0.0;  // the wheel is on the rail
  };
  const double tolerance = 1e-15 + 1e-12 * hertz_penetration;  // m
  bool converged = false;
  if (with_supports) {
    LocalVector scale = LocalVector::Constant(m, hertz_penetration);
    scale(wheel) = 1.0;  // the wheel's row is the relative force balance
    converged = SolvePiecewiseNewton(evaluate_residual, scale, tolerance / hertz_penetration, &u);
  }
  for (int iteration = 0; iteration < 200 && !converged && !with_supports; ++iteration) {
    evaluate_residual(u, &residual, &jacobian);
    correction = jacobian.partialPivLu().solve(residual);
    if (!correction.allFinite()) break;
    // Keep the wheel in contact: halve a step that would lift it off entirely.
    double step = 1.0;
    LocalVector trial = u - correction;
    for (int halving = 0; halving < 30; ++halving) {
      local->Evaluate(trial, v, &force, nullptr, nullptr);
      if (force(wheel) < 0.0) break;
      step *= 0.5;
      trial = u - step * correction;
    }
    u = trial;
    converged = (step * correction).cwiseAbs().maxCoeff() <= tolerance;
  }
  evaluate_residual(u, &residual, nullptr);
  if (!converged || std::abs(residual(wheel)) > 1e-9)
    throw SimulationError("the static equilibrium of the wheel on the rail did not converge");
  return force;
}

// The start of SolveLocal on `dofs` (the contact's first): the track deflected by the wheel
// load at the wheel centre, the wheel pressed in by 1.5 times the Hertz penetration at the
// deepest ray.
LocalVector StaticInitialGuess(WheelRailContact* contact, std::span<const int> dofs,
                               const TrackModel& track_model, const TrackResponse& track,
                               double weight, double hertz_penetration) {
  const int m = static_cast<int>(dofs.size());
  const int wheel = contact->wheel_local_index();
  LocalVector u = track.u_lin;
  const double x = contact->wheel_position(0.0);
  // Wheel load at the element of the wheel centre, lumped by the shape functions.
  int element;
  double xi;
  track_model.Locate(x, &element, &xi);
  const HermiteShape shape = EvaluateHermite(xi, track_model.element_length());
  const auto element_dofs = track_model.element_dofs(element);
  for (int i = 0; i < m; ++i) {
    if (i == wheel) continue;
    for (int e = 0; e < 4; ++e) {
      if (element_dofs[e] < 0) continue;
      for (int j = 0; j < m; ++j)
        if (dofs[j] == element_dofs[e]) u(i) += track.flexibility(i, j) * weight * shape.value[e];
    }
  }
  const int mc = static_cast<int>(contact->dofs().size());  // the contact's entries lead S
  LocalVector uc = u.head(mc), vc = LocalVector::Zero(mc), force(mc);
  uc(wheel) = -1.0;  // far above the rail: all gaps negative
  contact->Evaluate(uc, vc, &force, nullptr, nullptr);
  // Largest penetration at u(wheel) = -1 gives the offset to the deepest ray.
  contact->AcceptStep();
  const double gap_at_minus_one = contact->accepted().penetration;
  u(wheel) = -1.0 + (1.5 * hertz_penetration - gap_at_minus_one);
  return u;
}

}  // namespace

StaticState Simulation::SolveStatic() {
  const int nt = track_->dof_count();
  const double gravity = case_.simulation.gravity;
  const double weight = vehicle_->total_weight(gravity);
  const Eigen::VectorXd track_load = system_.constant_load.head(nt);
  contact_->set_static(true);
  // The contact, then the nonlinear supports (the contact's DOFs lead S).
  LocalNonlinearity* const members[2] = {contact_.get(), supports_.get()};
  LocalNonlinearitySet local(members);
  local.BeginStep(0.0);
  const auto dofs = local.dofs();
  const int m = static_cast<int>(dofs.size());
  const int wheel = contact_->wheel_local_index();
  const TrackResponse track = SolveTrack(system_.stiffness, track_load, dofs, wheel);

  const double hertz_penetration =
      std::pow(weight / contact_->hertz_constant(), 1.0 / case_.contact.exponent);
  LocalVector u =
      StaticInitialGuess(contact_.get(), dofs, *track_, track, weight, hertz_penetration);
  const LocalVector force =
      SolveLocal(&local, wheel, supports_ != nullptr, track, weight, hertz_penetration, &u);
  local.AcceptStep();
  contact_->set_static(false);

  StaticState s;
  s.displacement = Eigen::VectorXd::Zero(system_.size());
  s.displacement.head(nt) = track.u_track;
  for (int j = 0; j < m; ++j)
    if (j != wheel) s.displacement.head(nt) += force(j) * track.responses.col(j);
  vehicle_->StaticDisplacements(gravity, u(wheel), &s.displacement);
  s.wheel_load = contact_->accepted().force;
  s.penetration = contact_->accepted().penetration;
  s.contact_displacement = u(wheel);
  s.rail_deflection = RailDeflection(s.displacement, contact_->wheel_position(0.0));
  return s;
}

}  // namespace wt
