// The track of eqs. (2)-(5): a finite-element rail on discrete supports (pad, sleeper, a column of
// ballast layers with shear coupling between neighbouring columns) and an optional continuous
// foundation. Displacements are positive downwards.
//
// DOF order, interleaved along the rail to keep the matrices banded: for each rail node, its
// deflection w and rotation theta = dw/dx (unless the end condition removes them), then, where
// the node is at a sleeper, the sleeper and its ballast layers 1..L (top down).
#pragma once

#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "track/beam_element.h"
#include "track/track_params.h"

namespace wt {

using Triplets = std::vector<Eigen::Triplet<double>>;

// The support values of one sleeper after overrides.
SupportParams SupportAt(const TrackParams& track, int sleeper_index /* 0-based */);

class TrackModel {
 public:
  // Keeps its own copies of the parameters.
  TrackModel(const RailParams& rail, const TrackParams& track);

  const RailParams& rail_params() const { return rail_; }
  const TrackParams& track_params() const { return track_; }
  int dof_count() const { return dof_count_; }
  int rail_nodes() const { return rail_nodes_; }
  int elements() const { return rail_nodes_ - 1; }
  int sleepers() const { return sleepers_; }
  int ballast_layers() const { return layers_; }
  double element_length() const { return element_length_; }
  double rail_length() const { return element_length_ * elements(); }
  double node_position(int node) const { return node * element_length_; }
  bool discrete_supports() const { return discrete_supports_; }

  // DOF indices (0-based node/sleeper/layer); -1 where a boundary condition removed it.
  int rail_deflection_dof(int node) const { return rail_dofs_[2 * node]; }
  int rail_rotation_dof(int node) const { return rail_dofs_[2 * node + 1]; }
  int sleeper_dof(int sleeper) const { return support_dofs_[sleeper * (layers_ + 1)]; }
  int ballast_dof(int sleeper, int layer) const {
    return support_dofs_[sleeper * (layers_ + 1) + 1 + layer];
  }
  int sleeper_node(int sleeper) const { return sleeper * elements_per_bay_; }
  std::array<int, 4> element_dofs(int element) const;

  // Element containing x (m, from node 0) and the local coordinate xi in [0, 1].
  // Inline: the contact calls it for every ray in every step.
  void Locate(double x, int* element, double* xi) const {
    const double position = x / element_length_;
    const int e = std::clamp(static_cast<int>(std::floor(position)), 0, elements() - 1);
    *element = e;
    *xi = position - e;
  }

  // Adds the track's mass, damping and stiffness to triplet lists (global DOF = local + offset).
  void Assemble(Triplets* mass, Triplets* damping, Triplets* stiffness) const;
  // Self-weight of rail, sleepers and ballast (N, downwards) into `load`, if enabled.
  void AddSelfWeight(double gravity, Eigen::VectorXd* load) const;

 private:
  RailParams rail_;
  TrackParams track_;
  int rail_nodes_ = 0, sleepers_ = 0, layers_ = 0, elements_per_bay_ = 1, dof_count_ = 0;
  double element_length_ = 0.0;
  bool discrete_supports_ = true;
  std::vector<int> rail_dofs_;     // 2 per node
  std::vector<int> support_dofs_;  // (1 + L) per sleeper
};

}  // namespace wt
