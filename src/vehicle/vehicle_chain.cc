#include "vehicle/vehicle_chain.h"

namespace wt {

VehicleChain::VehicleChain(const VehicleParams& params, int first_dof)
    : params_(params), first_dof_(first_dof) {}

double VehicleChain::total_weight(double gravity) const {
  double total = 0.0;
  for (double m : params_.masses) total += m * gravity;
  return total;
}

void VehicleChain::Assemble(Triplets* mass, Triplets* damping, Triplets* stiffness) const {
  for (int i = 0; i < size(); ++i) mass->emplace_back(dof(i), dof(i), params_.masses[i]);
  for (int i = 0; i + 1 < size(); ++i) {
    const int a = dof(i), b = dof(i + 1);
    for (auto [list, value] :
         {std::pair{stiffness, params_.stiffness[i]}, std::pair{damping, params_.damping[i]}}) {
      list->emplace_back(a, a, value);
      list->emplace_back(b, b, value);
      list->emplace_back(a, b, -value);
      list->emplace_back(b, a, -value);
    }
  }
}

void VehicleChain::AddGravity(double gravity, Eigen::VectorXd* load) const {
  for (int i = 0; i < size(); ++i) (*load)(dof(i)) += params_.masses[i] * gravity;
}

void VehicleChain::StaticDisplacements(double gravity, double contact_displacement,
                                       Eigen::VectorXd* state) const {
  double z = contact_displacement;
  (*state)(dof(0)) = z;
  for (int i = 0; i + 1 < size(); ++i) {
    double weight_above = 0.0;
    for (int j = i + 1; j < size(); ++j) weight_above += params_.masses[j] * gravity;
    z += weight_above / params_.stiffness[i];
    (*state)(dof(i + 1)) = z;
  }
}

}  // namespace wt
