// Parameters of the vehicle's mass chain (case section [vehicle]), in SI units.
#pragma once

#include <string>
#include <vector>

namespace wt {

enum class ContactDamperMode { kContact, kNone };

struct VehicleParams {
  std::vector<std::string> names = {"contact_mass", "wheelset", "bogie", "car_body"};
  std::vector<double> masses = {110.0, 640.0, 700.0, 8743.0};  // kg, m_bg1..m_bg4 (bottom up)
  std::vector<double> stiffness = {56e6, 6.5e6, 2.55e6};       // N/m, k_bg12, k_bg23, k_bg34
  std::vector<double> damping = {50e3, 100e3, 10e3};           // N s/m, C_bg2, C_bg3, C_bg4
  double contact_damping = 44.2e3;                             // N s/m, C_bg1
  ContactDamperMode contact_damper = ContactDamperMode::kContact;
  double speed_kmh = 60.0;         // km/h, V
  double start_position = 1.6305;  // m, wheel centre x at t = 0 (node 31)
};

}  // namespace wt
