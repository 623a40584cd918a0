#include "model/track_at_rest.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "model/piecewise_newton.h"
#include "model/track_response.h"
#include "track/nonlinear_supports.h"
#include "track/track_model.h"

namespace wt {

namespace {

using LocalVector = LocalNonlinearity::LocalVector;
using LocalMatrix = LocalNonlinearity::LocalMatrix;

// u_S = u_lin + F f(u_S) on the supports' DOFs (F = K^-1 there), by SolvePiecewiseNewton.
Eigen::VectorXd SolveRest(const TrackModel& model, NonlinearSupports* supports,
                          const Eigen::VectorXd& load) {
  const int n = model.dof_count();
  Triplets m, c, k;
  model.Assemble(&m, &c, &k);
  SparseMatrix stiffness(n, n);
  stiffness.setFromTriplets(k.begin(), k.end());
  const std::span<const int> dofs = supports->dofs();
  const auto size = static_cast<Eigen::Index>(dofs.size());
  const TrackResponse track = SolveTrack(stiffness, load, dofs);
  const LocalMatrix& flexibility = track.flexibility;
  const LocalVector& u_lin = track.u_lin;
  LocalMatrix dforce_du(size, size);
  LocalVector x(size), v = LocalVector::Zero(size), force(size);
  x = u_lin;
  auto evaluate_residual = [&](const LocalVector& y, LocalVector* r, LocalMatrix* j) {
    supports->Evaluate(y, v, &force, j ? &dforce_du : nullptr, nullptr);
    *r = y - u_lin - flexibility * force;
    if (j) *j = LocalMatrix::Identity(size, size) - flexibility * dforce_du;
    return true;
  };
  // Scaled by the largest of the displacements and the gaps (m); 1e-12 of it.
  double reach = u_lin.cwiseAbs().maxCoeff();
  for (const SupportElement& e : supports->elements()) reach = std::max(reach, e.law.gap);
  const LocalVector scale = LocalVector::Constant(size, std::max(reach, 1e-9));
  if (!SolvePiecewiseNewton(evaluate_residual, scale, 1e-12, &x))
    throw SimulationError(
        "the track's static equilibrium with its nonlinear supports did not "
        "converge");
  supports->Evaluate(x, v, &force, nullptr, nullptr);
  supports->AcceptStep();
  Eigen::VectorXd u = track.u_track;
  for (Eigen::Index j = 0; j < size; ++j) u += force(j) * track.responses.col(j);
  return u;
}

}  // namespace

TrackAtRest SolveTrackAtRest(const RailParams& rail, const TrackParams& track, double gravity) {
  TrackAtRest rest;
  rest.linearized = track;
  if (!NonlinearSupports::Any(track)) return rest;
  const TrackModel model(rail, track);
  NonlinearSupports supports(model);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  model.AddSelfWeight(gravity, &load);
  rest.displacement = SolveRest(model, &supports, load);
  rest.nonlinear_elements = static_cast<int>(supports.elements().size());

  // One override per sleeper with nonlinear elements, after the case's (later entries win).
  const int layers = model.ballast_layers();
  const auto& elements = supports.elements();
  for (size_t first = 0; first < elements.size();) {
    const int sleeper = elements[first].sleeper;
    const SupportParams p = SupportAt(track, sleeper);
    SupportOverride o;
    o.sleepers = {sleeper + 1};
    o.pad_gap = 0.0;
    o.pad_law = SupportLawKind::kLinear;
    o.pad_stiffness = p.pad_stiffness;
    o.pad_damping = p.pad_damping;
    o.ballast_stiffness = p.ballast_stiffness;
    o.ballast_damping = p.ballast_damping;
    o.ballast_gap = std::vector<double>(layers + 1, 0.0);
    o.ballast_law = std::vector<SupportLawKind>(layers + 1, SupportLawKind::kLinear);
    size_t i = first;
    for (; i < elements.size() && elements[i].sleeper == sleeper; ++i) {
      const SupportElement& e = elements[i];
      const double s = supports.accepted()[i].compression - e.law.gap;
      const bool open = e.law.one_sided() && s < 0.0;
      double slope = 0.0;
      if (!open) e.law.Spring(s, &slope);
      const double k = open ? 0.0 : slope, c = open ? 0.0 : e.law.damping;
      if (open)
        rest.open_elements.push_back("sleeper " + std::to_string(sleeper + 1) + " " + e.name);
      if (e.layer < 0) {
        o.pad_stiffness = k;
        o.pad_damping = c;
      } else {
        (*o.ballast_stiffness)[e.layer] = k;
        (*o.ballast_damping)[e.layer] = c;
      }
    }
    rest.linearized.overrides.push_back(std::move(o));
    first = i;
  }
  return rest;
}

std::string TrackAtRestNote(const TrackAtRest& rest) {
  if (rest.nonlinear_elements == 0) return "";
  std::string open;
  for (size_t i = 0; i < rest.open_elements.size() && i < 4; ++i)
    open += (i ? ", " : "") + rest.open_elements[i];
  if (rest.open_elements.size() > 4)
    open += " and " + std::to_string(rest.open_elements.size() - 4) + " more";
  return "note: the track's nonlinear supports (" + std::to_string(rest.nonlinear_elements) +
         (rest.nonlinear_elements == 1 ? " element" : " elements") +
         ") enter at their tangent about the track at rest: " +
         (rest.open_elements.empty()
              ? std::string("none is open")
              : std::to_string(rest.open_elements.size()) + " open (" + open + ") carry nothing") +
         "; the response of small motions (a gap that closes under the load is not seen)";
}

}  // namespace wt
