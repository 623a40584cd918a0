#include "model/track_response.h"

#include <Eigen/SparseCholesky>

#include "base/errors.h"

namespace wt {

TrackResponse SolveTrack(const SparseMatrix& stiffness, const Eigen::VectorXd& load,
                         std::span<const int> dofs, int wheel) {
  using LocalMatrix = LocalNonlinearity::LocalMatrix;
  const int nt = static_cast<int>(load.size());
  const int m = static_cast<int>(dofs.size());
  SparseMatrix k_track = stiffness.topLeftCorner(nt, nt);
  Eigen::SimplicialLDLT<SparseMatrix> factor(k_track);
  if (factor.info() != Eigen::Success)
    throw SimulationError("the track stiffness matrix is singular: the track is not supported");
  TrackResponse r;
  r.u_track = factor.solve(load);
  // Responses of the track to unit loads on the local rail DOFs.
  r.responses = Eigen::MatrixXd::Zero(nt, m);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(nt);
  for (int j = 0; j < m; ++j) {
    if (j == wheel) continue;
    unit(dofs[j]) = 1.0;
    r.responses.col(j) = factor.solve(unit);
    unit(dofs[j]) = 0.0;
  }
  r.flexibility = LocalMatrix::Zero(m, m);
  r.u_lin.resize(m);
  for (int i = 0; i < m; ++i) {
    r.u_lin(i) = i == wheel ? 0.0 : r.u_track(dofs[i]);
    if (i == wheel) continue;
    for (int j = 0; j < m; ++j)
      if (j != wheel) r.flexibility(i, j) = r.responses(dofs[i], j);
  }
  return r;
}

}  // namespace wt
