#include "contact/hertz_law.h"

#include <numbers>

namespace wt {

double HertzConstant(double rail_modulus, double rail_poisson, double wheel_modulus,
                     double wheel_poisson, double radius) {
  const double inverse_modulus = (1 - rail_poisson * rail_poisson) / rail_modulus +
                                 (1 - wheel_poisson * wheel_poisson) / wheel_modulus;
  return 4.0 / 3.0 / inverse_modulus * std::sqrt(radius);
}

double BedIntegral(double m) {
  return std::sqrt(std::numbers::pi) * std::tgamma(m + 1) / std::tgamma(m + 1.5);
}

}  // namespace wt
