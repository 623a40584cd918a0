// The track alone at rest (no vehicle), for the commands that take it as linear: `receptance`,
// `hammer` and the frequency-domain data of a calibration. With nonlinear supports
// (track/nonlinear_supports.h) the small motions about the rest state are those of a linear
// track whose elements have their tangent there: an open one-sided element (a gap that has not
// closed, s < 0) carries nothing (k = c = 0), a closed one its slope dP/ds and its damper.
// The rest state is the static equilibrium under the track's self-weight
// (track.self_weight = true; otherwise displacements are relative to the settled track and the
// rest state is u = 0): a sleeper over a void hangs from the rail or touches.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "track/track_params.h"

namespace wt {

struct TrackAtRest {
  Eigen::VectorXd displacement;  // m, the rest state of the track's DOFs
  // The linear track of small motions about it: `track` with one override per sleeper that has
  // nonlinear elements (their tangent k and c, laws linear, gaps 0). `track` itself when every
  // element is linear.
  TrackParams linearized;
  std::vector<std::string> open_elements;  // e.g. "sleeper 8 ballast1"
  int nonlinear_elements = 0;
};

// Throws SimulationError when the static equilibrium does not converge.
TrackAtRest SolveTrackAtRest(const RailParams& rail, const TrackParams& track, double gravity);

// The one-line note of a command that uses `rest` ("" when the track has no nonlinear element).
std::string TrackAtRestNote(const TrackAtRest& rest);

}  // namespace wt
