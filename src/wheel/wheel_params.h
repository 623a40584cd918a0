// Parameters of the wheel and its defect (case section [wheel]), in SI units.
#pragma once

#include "wheel/wheel_profile.h"

namespace wt {

struct WheelParams {
  double radius = 0.495;                        // m, R_W0
  double youngs_modulus = 210e9;                // Pa, E_W
  double poisson_ratio = 0.30;                  // -, nu_W
  int harmonics = 201;                          // NH of eq. (6)
  ProfileKind profile = ProfileKind::kFourier;  // geometry used in the contact
  WheelDefect defect;
  double defect_angle = 4.7138;  // rad, defect centre ahead of the contact point at t = 0
};

}  // namespace wt
