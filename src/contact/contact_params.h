// Parameters of the wheel-rail contact (case section [contact]), eqs. (7)-(11).
#pragma once

namespace wt {

enum class ContactModel { kPoint, kDistributed, kMinimumGap };
enum class HertzConstantMode { kFromRadius, kFixed };

struct ContactParams {
  ContactModel model = ContactModel::kDistributed;
  double exponent = 1.5;               // n of eq. (8)
  double restitution = 0.65;           // e of eq. (8)
  double max_penetration_rate = 10.0;  // m/s, delta_dot_max of eq. (8)
  HertzConstantMode hertz_constant_mode = HertzConstantMode::kFromRadius;
  double hertz_constant = 1.0e11;   // N/m^n, used when hertz_constant_mode = fixed
  double zone_half_width = 0.08;    // m, potential contact zone, each side of the wheel centre
  int points = 161;                 // NP, points across the zone (distributed, minimum_gap)
  double newton_tolerance = 1e-13;  // m, on the local displacements
  int max_iterations = 50;
};

}  // namespace wt
