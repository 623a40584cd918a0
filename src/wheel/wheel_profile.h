// Wheel radius as a function of the material polar angle: the exact geometry of a defect
// (fresh chord flat, worn haversine flat, or a user table) and its Fourier series, eq. (6).
//
// Angle convention: theta is the material polar angle of the wheel (rad), measured from the
// defect centre, any real value (the profile is 2*pi periodic). A chord or haversine flat
// occupies |theta| < phi0 around theta = 0; a table may cover any part of the circle.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace wt {

enum class DefectType { kNone, kChordFlat, kHaversineFlat, kTable };

// Case keys wheel.defect.*.
struct WheelDefect {
  DefectType type = DefectType::kNone;
  // m. Chord: chord length L. Haversine: arc length L (key wheel.defect.length).
  double length = 0.1;
  // m. Haversine only (key wheel.defect.depth); the chord depth follows from L and R.
  double depth = 0.0;
  // rad, material angle from the defect centre, strictly increasing, within [-pi, pi)
  // (key wheel.defect.table_angle).
  std::vector<double> table_angle;
  // m, radius deviation, negative = material removed (key wheel.defect.table_deviation).
  std::vector<double> table_deviation;
};

// kExact: closed-form defect geometry. kFourier: the truncated series of eq. (6).
enum class ProfileKind { kExact, kFourier };

class WheelProfile {
 public:
  // Builds the exact defect geometry and its Fourier series of eq. (6) with `harmonics` (NH)
  // terms plus the constant term a_0 (mean radius). nominal_radius R in m (key wheel.radius).
  // Throws InputError("case", key, reason) on bad parameters.
  WheelProfile(double nominal_radius, const WheelDefect& defect, int harmonics);

  double nominal_radius() const { return nominal_radius_; }
  // An upper bound of the radius that Evaluate(kind, ...) can return at any angle (m).
  double max_radius(ProfileKind kind) const;
  int harmonics() const { return harmonics_; }
  DefectType defect_type() const { return defect_type_; }

  // Exact radius (m). Chord: R cos(phi0) / cos(theta) for |theta| < phi0, phi0 = asin(L/2R).
  // Haversine: R - (d/2)(1 + cos(2 pi s / L)) for |s| < L/2, s = R theta. Table: periodic
  // linear interpolation of the deviation, wrapping from the last to the first point.
  double ExactRadius(double theta) const;

  // Direct sum of eq. (6) plus a_0 (m): the slow reference.
  double FourierRadius(double theta) const;

  // Fast evaluation used every time step: radius (m) and d radius / d theta (m/rad).
  // kFourier: cubic Hermite interpolation of the series on a fine uniform periodic grid
  //   (>= 2^16 points, built from the exact series values and derivatives by FFT); the grid
  //   is refined until the Hermite error bound is below 1e-11 m.
  // kExact: the exact geometry; the slope is the analytic derivative. Exactly at a kink:
  //   chord and haversine take the outer (undamaged, slope 0) side at |theta| = phi0; a table
  //   takes the segment [theta_i, theta_i+1) that contains theta.
  void Evaluate(ProfileKind kind, double theta, double* radius, double* slope) const;

  // a_ck, k = 0..NH (index 0 = mean radius a_0), m.
  const Eigen::VectorXd& cosine_coefficients() const { return cosine_coefficients_; }
  // a_sk, k = 0..NH (index 0 unused = 0), m.
  const Eigen::VectorXd& sine_coefficients() const { return sine_coefficients_; }

  // max over theta of (R - ExactRadius(theta)) (m). 0 for kNone; for a table that only adds
  // material this is negative.
  double exact_depth() const { return exact_depth_; }

  // RMS and max |FourierRadius - ExactRadius| (m) over the uniform interpolation grid (the
  // max also includes the defect's kinks, where it is largest): shows what NH does.
  double ReconstructionRmsError() const { return reconstruction_rms_error_; }
  double ReconstructionMaxError() const { return reconstruction_max_error_; }

  // Number of points of the periodic interpolation grid used by Evaluate(kFourier).
  int interpolation_grid_size() const { return static_cast<int>(grid_.size()); }

  // Depth of a chord flat of length L on radius R: R - sqrt(R^2 - L^2/4) (m).
  // Throws InputError (key wheel.defect.length) unless 0 <= L <= 2R.
  static double ChordDepth(double radius, double length);

  // The checks of the constructor (radius, harmonics, a flat the wheel can have, a valid
  // table) without building the series or its grid: cheap, for validating a case. Throws
  // InputError("case", key, reason) as the constructor does.
  static void CheckParameters(double nominal_radius, const WheelDefect& defect, int harmonics);

 private:
  struct GridNode {
    double radius;  // m
    double slope;   // m/rad
  };

  void StoreDefect(const WheelDefect& defect);  // after CheckParameters
  void ComputeCoefficients();
  void BuildInterpolationGrid();
  void ComputeReconstructionErrors();
  // Radius deviation from R (m) and its derivative (m/rad) of the exact geometry.
  void ExactDeviation(double theta, double* deviation, double* slope) const;

  double nominal_radius_;
  int harmonics_;
  DefectType defect_type_ = DefectType::kNone;

  // Chord: phi0 and R cos(phi0). Haversine: half angle L / 2R, depth d, 2 pi R / L.
  double half_angle_ = 0.0;              // rad
  double chord_apothem_ = 0.0;           // m, R cos(phi0)
  double haversine_depth_ = 0.0;         // m
  double haversine_frequency_ = 0.0;     // 1/rad
  std::vector<double> table_angle_;      // rad
  std::vector<double> table_deviation_;  // m

  Eigen::VectorXd cosine_coefficients_;
  Eigen::VectorXd sine_coefficients_;
  std::vector<GridNode> grid_;
  double grid_step_ = 0.0;          // rad
  double inverse_grid_step_ = 0.0;  // 1/rad
  double exact_depth_ = 0.0;
  double reconstruction_rms_error_ = 0.0;
  double reconstruction_max_error_ = 0.0;
};

}  // namespace wt
