#include "track/track_model.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"

namespace wt {

SupportParams SupportAt(const TrackParams& track, int sleeper_index) {
  SupportParams s = track.support;
  for (const SupportOverride& o : track.overrides) {
    if (std::find(o.sleepers.begin(), o.sleepers.end(), sleeper_index + 1) == o.sleepers.end())
      continue;
    if (o.pad_stiffness) s.pad_stiffness = *o.pad_stiffness;
    if (o.pad_damping) s.pad_damping = *o.pad_damping;
    if (o.sleeper_mass) s.sleeper_mass = *o.sleeper_mass;
    if (o.ballast_mass) s.ballast_mass = *o.ballast_mass;
    if (o.ballast_stiffness) s.ballast_stiffness = *o.ballast_stiffness;
    if (o.ballast_damping) s.ballast_damping = *o.ballast_damping;
    if (o.shear_stiffness) s.shear_stiffness = *o.shear_stiffness;
    if (o.shear_damping) s.shear_damping = *o.shear_damping;
    if (o.pad_gap) s.pad_gap = *o.pad_gap;
    if (o.pad_law) s.pad_law = *o.pad_law;
    if (o.pad_knee) s.pad_knee = *o.pad_knee;
    if (o.pad_stiffness_beyond_knee) s.pad_stiffness_beyond_knee = *o.pad_stiffness_beyond_knee;
    if (o.pad_table_compression) s.pad_table_compression = *o.pad_table_compression;
    if (o.pad_table_force) s.pad_table_force = *o.pad_table_force;
    if (o.ballast_gap) s.ballast_gap = *o.ballast_gap;
    if (o.ballast_law) s.ballast_law = *o.ballast_law;
  }
  return s;
}

TrackModel::TrackModel(const RailParams& rail, const TrackParams& track)
    : rail_(rail), track_(track) {
  const TrackParams& t = track_;
  sleepers_ = t.discrete_supports ? t.sleepers : 0;
  layers_ = static_cast<int>(t.support.ballast_mass.size());
  elements_per_bay_ = t.elements_per_bay;
  rail_nodes_ = (t.sleepers - 1) * t.elements_per_bay + 1;
  element_length_ = t.sleeper_spacing / t.elements_per_bay;
  discrete_supports_ = t.discrete_supports;

  rail_dofs_.assign(2 * rail_nodes_, -1);
  support_dofs_.assign(std::max(sleepers_, 0) * (layers_ + 1), -1);
  const RailEnd end = rail_.end_condition;
  int next = 0;
  for (int node = 0; node < rail_nodes_; ++node) {
    const bool is_end = node == 0 || node == rail_nodes_ - 1;
    if (!(is_end && end != RailEnd::kFree)) rail_dofs_[2 * node] = next++;
    if (!(is_end && end == RailEnd::kClamped)) rail_dofs_[2 * node + 1] = next++;
    if (sleepers_ > 0 && node % elements_per_bay_ == 0) {
      const int s = node / elements_per_bay_;
      for (int j = 0; j <= layers_; ++j) support_dofs_[s * (layers_ + 1) + j] = next++;
    }
  }
  dof_count_ = next;
}

std::array<int, 4> TrackModel::element_dofs(int element) const {
  return {rail_dofs_[2 * element], rail_dofs_[2 * element + 1], rail_dofs_[2 * element + 2],
          rail_dofs_[2 * element + 3]};
}

namespace {

// Adds a 2-DOF spring (or damper) of value `value` between DOFs a and b (-1 = ground).
void AddLink(Triplets* list, int a, int b, double value) {
  if (value == 0.0) return;
  if (a >= 0) list->emplace_back(a, a, value);
  if (b >= 0) list->emplace_back(b, b, value);
  if (a >= 0 && b >= 0) {
    list->emplace_back(a, b, -value);
    list->emplace_back(b, a, -value);
  }
}

void AddElement(Triplets* list, const std::array<int, 4>& dofs, const Eigen::Matrix4d& m) {
  for (int i = 0; i < 4; ++i) {
    if (dofs[i] < 0) continue;
    for (int j = 0; j < 4; ++j)
      if (dofs[j] >= 0 && m(i, j) != 0.0) list->emplace_back(dofs[i], dofs[j], m(i, j));
  }
}

}  // namespace

void TrackModel::Assemble(Triplets* mass, Triplets* damping, Triplets* stiffness) const {
  const RailParams& r = rail_;
  const double le = element_length_;
  const Eigen::Matrix4d k_e = BendingStiffness(r.youngs_modulus * r.second_moment, le) +
                              GeometricStiffness(r.axial_force, le) +
                              ConsistentMatrix(r.foundation_stiffness, le);
  const Eigen::Matrix4d m_e = ConsistentMatrix(r.mass_per_length, le);
  const Eigen::Matrix4d c_e = ConsistentMatrix(r.foundation_damping, le);
  for (int e = 0; e < elements(); ++e) {
    const auto dofs = element_dofs(e);
    AddElement(stiffness, dofs, k_e);
    AddElement(mass, dofs, m_e);
    if (r.foundation_damping != 0.0) AddElement(damping, dofs, c_e);
  }
  for (int s = 0; s < sleepers_; ++s) {
    const SupportParams p = SupportAt(track_, s);
    const int rail = rail_deflection_dof(sleeper_node(s));
    const int sleeper = sleeper_dof(s);
    mass->emplace_back(sleeper, sleeper, p.sleeper_mass);
    AddLink(stiffness, rail, sleeper, p.pad_stiffness);
    AddLink(damping, rail, sleeper, p.pad_damping);
    for (int j = 0; j < layers_; ++j) {
      const int above = j == 0 ? sleeper : ballast_dof(s, j - 1);
      const int layer = ballast_dof(s, j);
      mass->emplace_back(layer, layer, p.ballast_mass[j]);
      AddLink(stiffness, above, layer, p.ballast_stiffness[j]);
      AddLink(damping, above, layer, p.ballast_damping[j]);
      if (s + 1 < sleepers_) {  // shear coupling to the same layer of the next column
        const int neighbour = ballast_dof(s + 1, j);
        AddLink(stiffness, layer, neighbour, p.shear_stiffness[j]);
        AddLink(damping, layer, neighbour, p.shear_damping[j]);
      }
    }
    AddLink(stiffness, ballast_dof(s, layers_ - 1), -1, p.ballast_stiffness[layers_]);
    AddLink(damping, ballast_dof(s, layers_ - 1), -1, p.ballast_damping[layers_]);
  }
}

void TrackModel::AddSelfWeight(double gravity, Eigen::VectorXd* load) const {
  if (!track_.self_weight) return;
  const double le = element_length_;
  const double w = rail_.mass_per_length * gravity;
  // Consistent load of a uniform weight: [1/2, l/12, 1/2, -l/12] * w * l.
  for (int e = 0; e < elements(); ++e) {
    const auto dofs = element_dofs(e);
    const double f[4] = {w * le / 2, w * le * le / 12, w * le / 2, -w * le * le / 12};
    for (int i = 0; i < 4; ++i)
      if (dofs[i] >= 0) (*load)(dofs[i]) += f[i];
  }
  for (int s = 0; s < sleepers_; ++s) {
    const SupportParams p = SupportAt(track_, s);
    (*load)(sleeper_dof(s)) += p.sleeper_mass * gravity;
    for (int j = 0; j < layers_; ++j) (*load)(ballast_dof(s, j)) += p.ballast_mass[j] * gravity;
  }
}

}  // namespace wt
