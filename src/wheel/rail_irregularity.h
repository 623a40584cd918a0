// Vertical rail-top irregularity Delta Z_R(x) of eqs. (7)-(8): none, a harmonic, or a table
// interpolated by a natural cubic spline. Heights are up positive (m), x along the rail (m).
#pragma once

#include <vector>

namespace wt {

enum class IrregularityType { kNone, kHarmonic, kTable };

// Case keys irregularity.*.
struct IrregularityParams {
  IrregularityType type = IrregularityType::kNone;
  // m, irregularity.amplitude (harmonic): dz = amplitude * sin(2 pi x / wavelength + phase).
  double amplitude = 0.0;
  double wavelength = 1.0;  // m, irregularity.wavelength (> 0)
  double phase = 0.0;       // rad, irregularity.phase
  // m, irregularity.table_x: strictly increasing, at least 3 points.
  std::vector<double> table_x;
  // m, irregularity.table_dz: height of the rail top above nominal, up positive.
  std::vector<double> table_dz;
};

struct IrregularitySample {
  double height;     // m, dz
  double slope;      // -, d dz / dx
  double curvature;  // 1/m, d2 dz / dx2
};

class RailIrregularity {
 public:
  // Throws InputError("case", "irregularity.<key>", reason) on bad parameters.
  explicit RailIrregularity(const IrregularityParams& params);

  // Height, slope and second derivative at x (m). kNone: all zero. kTable: natural cubic
  // spline through the points for table_x.front() <= x <= table_x.back(); outside that range
  // the end value is held, with zero slope and curvature (so the slope jumps there unless the
  // spline's end slope happens to be zero: give the table flat ends).
  IrregularitySample Evaluate(double x) const;

  // 1 / R_R of eq. (8) (1/m): signed curvature of the rail top, positive where the rail top
  // is convex (a crest): -dz'' / (1 + dz'^2)^(3/2). 0 for a straight rail.
  double InverseRadius(double x) const;

  // True only for IrregularityType::kNone (a zero-amplitude harmonic is not "none").
  bool is_none() const { return type_ == IrregularityType::kNone; }

 private:
  IrregularityType type_;
  double amplitude_ = 0.0;                    // m
  double wavenumber_ = 0.0;                   // rad/m, 2 pi / wavelength
  double phase_ = 0.0;                        // rad
  std::vector<double> x_;                     // m
  std::vector<double> dz_;                    // m
  std::vector<double> dz_second_derivative_;  // 1/m, spline moments, 0 at both ends
};

}  // namespace wt
