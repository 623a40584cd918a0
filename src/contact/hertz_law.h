// The contact law of eq. (8): F = k delta^n D(delta_dot) H(delta), with
// D = 1 + 3/4 (1 - e^2) delta_dot / delta_dot_max, clamped at 0 so that the force never pulls.
#pragma once

#include <cmath>

namespace wt {

// k = 4/3 E* sqrt(R), 1/E* = (1 - nu_R^2)/E_R + (1 - nu_W^2)/E_W (eq. 8); `radius` is R of
// 1/R = 1/R_R + 1/R_W.
double HertzConstant(double rail_modulus, double rail_poisson, double wheel_modulus,
                     double wheel_poisson, double radius);

// Integral of (1 - t^2)^m over [-1, 1] = sqrt(pi) Gamma(m+1) / Gamma(m+3/2) (4/3 for m = 1).
double BedIntegral(double m);

struct ContactLaw {
  double exponent = 1.5;       // n
  double damping_slope = 0.0;  // 3/4 (1 - e^2) / delta_dot_max (s/m)

  // Returns k delta^p D(rate) for delta > 0, else 0; with derivatives by delta and rate.
  // `power` is n for a point contact and n - 1/2 for the distributed bed.
  double Force(double stiffness, double power, double delta, double rate, double* d_delta,
               double* d_rate) const {
    if (delta <= 0.0) {
      *d_delta = 0.0;
      *d_rate = 0.0;
      return 0.0;
    }
    double factor = 1.0 + damping_slope * rate, d_factor = damping_slope;
    if (factor <= 0.0) {
      factor = 0.0;
      d_factor = 0.0;
    }
    // The common powers without std::pow (n = 3/2: the bed's 1, the point's 3/2).
    const double elastic = stiffness * (power == 1.0   ? delta
                                        : power == 1.5 ? delta * std::sqrt(delta)
                                        : power == 0.5 ? std::sqrt(delta)
                                                       : std::pow(delta, power));
    *d_delta = power * elastic / delta * factor;
    *d_rate = elastic * d_factor;
    return elastic * factor;
  }
};

}  // namespace wt
