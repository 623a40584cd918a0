// The track's linear static response on a few local DOFs S (those of the contact and of the
// nonlinear supports): u_S = u_lin + F f_S, for the static solves (model/static_equilibrium.cc,
// model/track_at_rest.cc).
#pragma once

#include <Eigen/Dense>
#include <span>

#include "integration/second_order_system.h"

namespace wt {

// With `wheel` >= 0 the entry of S that is the wheel (not a track DOF): its row and column of F
// and its u_lin are zero.
struct TrackResponse {
  Eigen::VectorXd u_track;                     // the track under `load` alone
  Eigen::MatrixXd responses;                   // K^-1 e_j for each track DOF j of S (column j)
  LocalNonlinearity::LocalMatrix flexibility;  // F
  LocalNonlinearity::LocalVector u_lin;        // u_track on S
};

// `stiffness`' leading block of load.size() DOFs is the track's. Throws SimulationError when
// it is singular.
TrackResponse SolveTrack(const SparseMatrix& stiffness, const Eigen::VectorXd& load,
                         std::span<const int> dofs, int wheel = -1);

}  // namespace wt
