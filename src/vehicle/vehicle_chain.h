// The vehicle: a vertical chain of masses (paper: 4) joined by spring-dampers, under gravity.
// Mass 0 is the contact mass m_bg1 (bottom); displacements positive downwards.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "track/track_model.h"
#include "vehicle/vehicle_params.h"

namespace wt {

class VehicleChain {
 public:
  VehicleChain(const VehicleParams& params, int first_dof);

  int size() const { return static_cast<int>(params_.masses.size()); }
  int dof(int mass) const { return first_dof_ + mass; }
  int contact_dof() const { return first_dof_; }
  const std::string& name(int mass) const { return params_.names[mass]; }
  double mass(int i) const { return params_.masses[i]; }
  double total_weight(double gravity) const;  // N

  void Assemble(Triplets* mass, Triplets* damping, Triplets* stiffness) const;
  void AddGravity(double gravity, Eigen::VectorXd* load) const;
  // Static displacements of every mass when the contact mass sits at `contact_displacement` and
  // the rail carries the whole weight: each spring is compressed by the weight above it.
  void StaticDisplacements(double gravity, double contact_displacement,
                           Eigen::VectorXd* state) const;

 private:
  VehicleParams params_;
  int first_dof_;
};

}  // namespace wt
