#include "wheel/wheel_profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/format.h"

namespace wt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxHarmonics = 5000;
// Largest chord half-angle phi0 (rad): a flat may cover at most a quarter of the circumference.
constexpr double kMaxFlatHalfAngle = 0.25 * std::numbers::pi;
// Interpolation grid: 2^16 .. 2^20 points, refined until the cubic Hermite error bound
// h^4/384 * max|R''''| is below this (m), well under the 1e-9 m the contact needs.
constexpr int kMinGridLog2 = 16;
constexpr int kMaxGridLog2 = 20;
constexpr double kHermiteErrorTarget = 1e-11;
// Gauss-Legendre panels: 16 points per panel and at most this (harmonic * panel width), so
// e^{i k theta} on a panel is integrated to ~1e-17 relative (error ~ (k w / 2)^32 / 32!).
constexpr int kGaussPoints = 16;
constexpr int kMinPanels = 4;
constexpr double kMaxPhasePerPanel = 4.0;
// The rotation recurrence e^{i(k+1)t} = e^{ikt} e^{it} is re-seeded every this many steps.
constexpr int kPhaseReseedInterval = 128;

using Complex = std::complex<double>;

// As a stream prints it (%g, 6 digits).
std::string FormatProfileNumber(double value) { return FormatSignificant(value, 6); }

// theta reduced to [-pi, pi).
double WrapAngle(double theta) {
  double wrapped = theta - kTwoPi * std::floor((theta + kPi) / kTwoPi);
  if (wrapped >= kPi) wrapped -= kTwoPi;
  if (wrapped < -kPi) wrapped = -kPi;
  return wrapped;
}

struct GaussRule {
  std::array<double, kGaussPoints> node;    // on [-1, 1]
  std::array<double, kGaussPoints> weight;  // sum = 2
};

// Gauss-Legendre nodes and weights by Newton iteration on P_n.
const GaussRule& GaussLegendreRule() {
  static const GaussRule rule = [] {
    GaussRule result;
    const int n = kGaussPoints;
    for (int i = 0; i < n; ++i) {
      double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double derivative = 0.0;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p_previous = 1.0, p = x;  // P_0, P_1
        for (int k = 2; k <= n; ++k) {
          const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_previous) / k;
          p_previous = p;
          p = p_next;
        }
        derivative = n * (x * p - p_previous) / (x * x - 1.0);
        const double step = p / derivative;
        x -= step;
        if (std::abs(step) < 1e-16) break;
      }
      result.node[i] = x;
      result.weight[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
    }
    return result;
  }();
  return rule;
}

// Adds, for k = 0..NH, the integral over [a, b] of deviation(theta) e^{i k theta} to (*sums)[k].
// The deviation must be smooth on [a, b] (kinks only at the ends); max_frequency (1/rad) is
// the highest angular frequency to resolve (NH plus the deviation's own).
template <typename Deviation>
void AddSmoothSegmentIntegrals(double a, double b, double max_frequency, const Deviation& deviation,
                               std::vector<Complex>* sums) {
  const GaussRule& rule = GaussLegendreRule();
  const int panels = std::max(
      kMinPanels, static_cast<int>(std::ceil((b - a) * max_frequency / kMaxPhasePerPanel)));
  const double width = (b - a) / panels;
  const int harmonics = static_cast<int>(sums->size()) - 1;
  for (int panel = 0; panel < panels; ++panel) {
    const double centre = a + (panel + 0.5) * width;
    for (int g = 0; g < kGaussPoints; ++g) {
      const double theta = centre + 0.5 * width * rule.node[g];
      const double weighted = 0.5 * width * rule.weight[g] * deviation(theta);
      const Complex rotation = std::polar(1.0, theta);
      Complex phase = 1.0;
      for (int k = 0; k <= harmonics; ++k) {
        if (k % kPhaseReseedInterval == 0) phase = std::polar(1.0, k * theta);
        (*sums)[k] += weighted * phase;
        phase *= rotation;
      }
    }
  }
}

// Adds, for k = 0..NH, the exact integral over [a, b] of the linear function from value_a to
// value_b times e^{i k theta}. With m the midpoint, h = b - a, x = k h / 2, mean f and slope s:
// e^{ikm} [f h sinc(x) + i s (h^2/2) (sin x - x cos x) / x^2].
void AddLinearSegmentIntegrals(double a, double b, double value_a, double value_b,
                               std::vector<Complex>* sums) {
  const double h = b - a;
  const double midpoint = 0.5 * (a + b);
  const double mean = 0.5 * (value_a + value_b);
  const double slope = (value_b - value_a) / h;
  const int harmonics = static_cast<int>(sums->size()) - 1;
  const Complex midpoint_rotation = std::polar(1.0, midpoint);
  const Complex half_width_rotation = std::polar(1.0, 0.5 * h);
  Complex midpoint_phase = 1.0, half_width_phase = 1.0;
  (*sums)[0] += mean * h;
  for (int k = 1; k <= harmonics; ++k) {
    if (k % kPhaseReseedInterval == 0) {
      midpoint_phase = std::polar(1.0, k * midpoint);
      half_width_phase = std::polar(1.0, k * 0.5 * h);
    } else {
      midpoint_phase *= midpoint_rotation;
      half_width_phase *= half_width_rotation;
    }
    const double x = 0.5 * k * h;
    double sinc, odd_moment;  // sin(x)/x and (sin x - x cos x)/x^2
    if (x < 0.1) {            // Taylor series (no cancellation), truncation < 1e-17 relative
      const double x2 = x * x;
      sinc = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)));
      odd_moment =
          x / 3.0 * (1.0 - x2 / 10.0 * (1.0 - x2 / 28.0 * (1.0 - x2 / 54.0 * (1.0 - x2 / 88.0))));
    } else {
      const double sin_x = half_width_phase.imag(), cos_x = half_width_phase.real();
      sinc = sin_x / x;
      odd_moment = (sin_x - x * cos_x) / (x * x);
    }
    (*sums)[k] += midpoint_phase * Complex(mean * h * sinc, 0.5 * slope * h * h * odd_moment);
  }
}

// In-place unnormalised inverse DFT, a_j <- sum_k a_k e^{+2 pi i j k / n}; n a power of two.
void InverseFft(std::vector<Complex>* data) {
  std::vector<Complex>& a = *data;
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit-reversal permutation
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  std::vector<Complex> twiddle(n / 2);  // each computed directly, no accumulated error
  for (std::size_t k = 0; k < n / 2; ++k) twiddle[k] = std::polar(1.0, kTwoPi * k / n);
  for (std::size_t length = 2; length <= n; length <<= 1) {
    const std::size_t half = length / 2, stride = n / length;
    for (std::size_t start = 0; start < n; start += length) {
      for (std::size_t j = 0; j < half; ++j) {
        const Complex even = a[start + j];
        const Complex odd = a[start + j + half] * twiddle[j * stride];
        a[start + j] = even + odd;
        a[start + j + half] = even - odd;
      }
    }
  }
}

}  // namespace

WheelProfile::WheelProfile(double nominal_radius, const WheelDefect& defect, int harmonics)
    : nominal_radius_(nominal_radius), harmonics_(harmonics) {
  CheckParameters(nominal_radius, defect, harmonics);
  StoreDefect(defect);
  ComputeCoefficients();
  BuildInterpolationGrid();
  ComputeReconstructionErrors();
}

double WheelProfile::ChordDepth(double radius, double length) {
  if (!(radius > 0.0 && length >= 0.0 && length <= 2.0 * radius)) {
    throw InputError("case", "wheel.defect.length",
                     "chord length " + FormatProfileNumber(length) + " m must lie in [0, " +
                         FormatProfileNumber(2.0 * radius) + "] m (the wheel diameter)");
  }
  // R - sqrt(R^2 - L^2/4), written without cancellation.
  const double half = 0.5 * length;
  return half * half / (radius + std::sqrt((radius - half) * (radius + half)));
}

namespace {

void CheckChordFlat(double radius, const WheelDefect& defect) {
  const double length = defect.length;
  if (!(std::isfinite(length) && length > 0.0)) {
    throw InputError("case", "wheel.defect.length",
                     "flat length must be positive, got " + FormatProfileNumber(length) + " m");
  }
  if (length >= 2.0 * radius) {
    throw InputError("case", "wheel.defect.length",
                     "flat length " + FormatProfileNumber(length) +
                         " m exceeds the wheel diameter " + FormatProfileNumber(2.0 * radius) +
                         " m");
  }
  const double length_limit = 2.0 * radius * std::sin(kMaxFlatHalfAngle);
  if (length > length_limit) {
    throw InputError("case", "wheel.defect.length",
                     "impossible flat: length " + FormatProfileNumber(length) +
                         " m exceeds the limit " + FormatProfileNumber(length_limit) +
                         " m (2 R sin(pi/4): a chord flat may cover at most a quarter of "
                         "the circumference)");
  }
}

void CheckHaversineFlat(double radius, const WheelDefect& defect) {
  const double length = defect.length, depth = defect.depth;
  const double length_limit = 0.5 * kPi * radius;
  if (!(std::isfinite(length) && length > 0.0)) {
    throw InputError("case", "wheel.defect.length",
                     "flat length must be positive, got " + FormatProfileNumber(length) + " m");
  }
  if (length >= length_limit) {
    throw InputError("case", "wheel.defect.length",
                     "impossible flat: arc length " + FormatProfileNumber(length) +
                         " m is not below the limit " + FormatProfileNumber(length_limit) +
                         " m (pi R / 2, a quarter of the circumference)");
  }
  if (!(std::isfinite(depth) && depth > 0.0)) {
    throw InputError("case", "wheel.defect.depth",
                     "flat depth must be positive, got " + FormatProfileNumber(depth) + " m");
  }
  if (depth >= 0.1 * radius) {
    throw InputError("case", "wheel.defect.depth",
                     "flat depth " + FormatProfileNumber(depth) +
                         " m is not below R/10 = " + FormatProfileNumber(0.1 * radius) + " m");
  }
}

void CheckDefectTable(double radius, const WheelDefect& defect) {
  const std::vector<double>& angle = defect.table_angle;
  const std::vector<double>& deviation = defect.table_deviation;
  if (angle.size() < 2) {
    throw InputError("case", "wheel.defect.table_angle",
                     "a defect table needs at least 2 points, got " + std::to_string(angle.size()));
  }
  if (deviation.size() != angle.size()) {
    throw InputError("case", "wheel.defect.table_deviation",
                     "has " + std::to_string(deviation.size()) +
                         " values but wheel.defect.table_angle has " +
                         std::to_string(angle.size()));
  }
  for (std::size_t i = 0; i < angle.size(); ++i) {
    if (!(std::isfinite(angle[i]) && angle[i] >= -kPi && angle[i] < kPi)) {
      throw InputError("case", "wheel.defect.table_angle",
                       "angle[" + std::to_string(i) + "] = " + FormatProfileNumber(angle[i]) +
                           " rad is outside [-pi, pi)");
    }
    if (i > 0 && !(angle[i] > angle[i - 1])) {
      throw InputError("case", "wheel.defect.table_angle",
                       "angles must be strictly increasing, but angle[" + std::to_string(i) +
                           "] = " + FormatProfileNumber(angle[i]) + " rad follows " +
                           FormatProfileNumber(angle[i - 1]) + " rad");
    }
    if (!(std::isfinite(deviation[i]) && std::abs(deviation[i]) < 0.1 * radius)) {
      throw InputError(
          "case", "wheel.defect.table_deviation",
          "deviation[" + std::to_string(i) + "] = " + FormatProfileNumber(deviation[i]) +
              " m must be finite with magnitude below R/10 = " + FormatProfileNumber(0.1 * radius) +
              " m");
    }
  }
}

}  // namespace

void WheelProfile::CheckParameters(double nominal_radius, const WheelDefect& defect,
                                   int harmonics) {
  if (!(std::isfinite(nominal_radius) && nominal_radius > 0.0)) {
    throw InputError("case", "wheel.radius",
                     "wheel radius must be positive and finite, got " +
                         FormatProfileNumber(nominal_radius) + " m");
  }
  if (harmonics < 1 || harmonics > kMaxHarmonics) {
    throw InputError("case", "wheel.harmonics",
                     "number of harmonics must be in 1.." + std::to_string(kMaxHarmonics) +
                         ", got " + std::to_string(harmonics));
  }
  switch (defect.type) {
    case DefectType::kNone:
      return;
    case DefectType::kChordFlat:
      CheckChordFlat(nominal_radius, defect);
      return;
    case DefectType::kHaversineFlat:
      CheckHaversineFlat(nominal_radius, defect);
      return;
    case DefectType::kTable:
      CheckDefectTable(nominal_radius, defect);
      return;
  }
  throw InputError("case", "wheel.defect.type", "unknown defect type");
}

void WheelProfile::StoreDefect(const WheelDefect& defect) {
  const double radius = nominal_radius_;
  defect_type_ = defect.type;
  switch (defect.type) {
    case DefectType::kNone:
      exact_depth_ = 0.0;
      return;
    case DefectType::kChordFlat:
      half_angle_ = std::asin(defect.length / (2.0 * radius));      // phi0
      chord_apothem_ = radius - ChordDepth(radius, defect.length);  // R cos(phi0)
      exact_depth_ = ChordDepth(radius, defect.length);
      return;
    case DefectType::kHaversineFlat:
      half_angle_ = defect.length / (2.0 * radius);
      haversine_depth_ = defect.depth;
      haversine_frequency_ = kTwoPi * radius / defect.length;
      exact_depth_ = defect.depth;
      return;
    case DefectType::kTable:
      table_angle_ = defect.table_angle;
      table_deviation_ = defect.table_deviation;
      // The interpolation is piecewise linear, so its extremes are at the points.
      exact_depth_ =
          -*std::min_element(defect.table_deviation.begin(), defect.table_deviation.end());
      return;
  }
}

void WheelProfile::ExactDeviation(double theta, double* deviation, double* slope) const {
  const double t = WrapAngle(theta);
  *deviation = 0.0;
  *slope = 0.0;
  switch (defect_type_) {
    case DefectType::kNone:
      return;
    case DefectType::kChordFlat:
      if (std::abs(t) < half_angle_) {  // R cos(phi0) / cos(theta) on the flat
        const double cosine = std::cos(t);
        *deviation = chord_apothem_ / cosine - nominal_radius_;
        *slope = chord_apothem_ * std::sin(t) / (cosine * cosine);
      }
      return;
    case DefectType::kHaversineFlat:
      if (std::abs(t) < half_angle_) {  // -(d/2)(1 + cos(2 pi s / L)), s = R theta
        const double phase = haversine_frequency_ * t;
        *deviation = -0.5 * haversine_depth_ * (1.0 + std::cos(phase));
        *slope = 0.5 * haversine_depth_ * haversine_frequency_ * std::sin(phase);
      }
      return;
    case DefectType::kTable: {
      const double first = table_angle_.front(), last = table_angle_.back();
      const double shifted = t < first ? t + kTwoPi : t;  // in [first, first + 2 pi)
      double a, b, value_a, value_b;
      if (shifted >= last) {  // wrap segment from the last point to the first one
        a = last;
        b = first + kTwoPi;
        value_a = table_deviation_.back();
        value_b = table_deviation_.front();
      } else {
        const std::size_t i = std::upper_bound(table_angle_.begin(), table_angle_.end(), shifted) -
                              table_angle_.begin() - 1;
        a = table_angle_[i];
        b = table_angle_[i + 1];
        value_a = table_deviation_[i];
        value_b = table_deviation_[i + 1];
      }
      *slope = (value_b - value_a) / (b - a);
      *deviation = value_a + *slope * (shifted - a);
      return;
    }
  }
}

void WheelProfile::ComputeCoefficients() {
  const double radius = nominal_radius_;
  // sums[k] = integral over one period of deviation(theta) e^{i k theta}.
  std::vector<Complex> sums(harmonics_ + 1, 0.0);
  switch (defect_type_) {
    case DefectType::kNone:
      break;
    case DefectType::kChordFlat:
      AddSmoothSegmentIntegrals(
          -half_angle_, half_angle_, harmonics_,
          [&](double theta) { return chord_apothem_ / std::cos(theta) - radius; }, &sums);
      break;
    case DefectType::kHaversineFlat:
      AddSmoothSegmentIntegrals(
          -half_angle_, half_angle_, harmonics_ + haversine_frequency_,
          [&](double theta) {
            return -0.5 * haversine_depth_ * (1.0 + std::cos(haversine_frequency_ * theta));
          },
          &sums);
      break;
    case DefectType::kTable:
      for (std::size_t i = 0; i + 1 < table_angle_.size(); ++i) {
        AddLinearSegmentIntegrals(table_angle_[i], table_angle_[i + 1], table_deviation_[i],
                                  table_deviation_[i + 1], &sums);
      }
      AddLinearSegmentIntegrals(table_angle_.back(), table_angle_.front() + kTwoPi,
                                table_deviation_.back(), table_deviation_.front(), &sums);
      break;
  }
  // Eq. (6): a_ck = (1/pi) int R cos(k theta), a_sk = (1/pi) int R sin(k theta); a_0 = mean.
  cosine_coefficients_.setZero(harmonics_ + 1);
  sine_coefficients_.setZero(harmonics_ + 1);
  cosine_coefficients_(0) = radius + sums[0].real() / kTwoPi;
  for (int k = 1; k <= harmonics_; ++k) {
    cosine_coefficients_(k) = sums[k].real() / kPi;
    sine_coefficients_(k) = sums[k].imag() / kPi;
  }
}

void WheelProfile::BuildInterpolationGrid() {
  // Cubic Hermite error <= h^4/384 max|R''''|, and max|R''''| <= sum k^4 |c_k|.
  double fourth_derivative_bound = 0.0;
  for (int k = 1; k <= harmonics_; ++k) {
    const double k2 = static_cast<double>(k) * k;
    fourth_derivative_bound += k2 * k2 * std::hypot(cosine_coefficients_(k), sine_coefficients_(k));
  }
  int grid_log2 = kMinGridLog2;
  while (grid_log2 < kMaxGridLog2 &&
         std::pow(kTwoPi / (1 << grid_log2), 4) / 384.0 * fourth_derivative_bound >
             kHermiteErrorTarget) {
    ++grid_log2;
  }
  const int size = 1 << grid_log2;
  // Spectrum of R + i R': with R = sum_{|k|<=NH} C_k e^{ik theta}, C_{+-k} = (a_ck -+ i a_sk)/2
  // and R' = sum i k C_k e^{ik theta}, both real, so R + i R' = sum (1 - k) C_k e^{ik theta}.
  std::vector<Complex> spectrum(size, 0.0);
  spectrum[0] = cosine_coefficients_(0);
  for (int k = 1; k <= harmonics_; ++k) {
    const Complex c_k = 0.5 * Complex(cosine_coefficients_(k), -sine_coefficients_(k));
    spectrum[k] = (1.0 - k) * c_k;
    spectrum[size - k] = (1.0 + k) * std::conj(c_k);
  }
  InverseFft(&spectrum);
  grid_.resize(size);
  for (int j = 0; j < size; ++j) grid_[j] = {spectrum[j].real(), spectrum[j].imag()};
  grid_step_ = kTwoPi / size;
  inverse_grid_step_ = size / kTwoPi;
}

void WheelProfile::ComputeReconstructionErrors() {
  double sum_of_squares = 0.0, max_error = 0.0;
  const int size = static_cast<int>(grid_.size());
  for (int j = 0; j < size; ++j) {
    const double error = grid_[j].radius - ExactRadius(j * grid_step_);
    sum_of_squares += error * error;
    max_error = std::max(max_error, std::abs(error));
  }
  // The largest errors sit at the kinks, which need not be grid points: check them too
  // (through the interpolant, whose error is < 1e-11 m).
  std::vector<double> kinks;
  if (defect_type_ == DefectType::kChordFlat || defect_type_ == DefectType::kHaversineFlat) {
    kinks = {-half_angle_, half_angle_};
  } else if (defect_type_ == DefectType::kTable) {
    kinks = table_angle_;
  }
  for (double kink : kinks) {
    double radius, slope;
    Evaluate(ProfileKind::kFourier, kink, &radius, &slope);
    max_error = std::max(max_error, std::abs(radius - ExactRadius(kink)));
  }
  reconstruction_rms_error_ = std::sqrt(sum_of_squares / size);
  reconstruction_max_error_ = max_error;
}

double WheelProfile::ExactRadius(double theta) const {
  double deviation, slope;
  ExactDeviation(theta, &deviation, &slope);
  return nominal_radius_ + deviation;
}

double WheelProfile::FourierRadius(double theta) const {
  const double t = WrapAngle(theta);
  double sum = 0.0;
  for (int k = harmonics_; k >= 1; --k) {  // eq. (6), smallest terms first
    sum += cosine_coefficients_(k) * std::cos(k * t) + sine_coefficients_(k) * std::sin(k * t);
  }
  return cosine_coefficients_(0) + sum;
}

double WheelProfile::max_radius(ProfileKind kind) const {
  // A defect only removes material from the exact wheel.
  if (kind == ProfileKind::kExact) return nominal_radius_;
  // Cubic Hermite on a cell: |H| <= 1 for the values, 4/27 for the slopes.
  double bound = 0.0;
  for (size_t i = 0; i < grid_.size(); ++i) {
    const GridNode& a = grid_[i];
    const GridNode& b = grid_[(i + 1) % grid_.size()];
    bound = std::max(bound, std::max(a.radius, b.radius) +
                                4.0 / 27.0 * grid_step_ * (std::abs(a.slope) + std::abs(b.slope)));
  }
  return bound;
}

void WheelProfile::Evaluate(ProfileKind kind, double theta, double* radius, double* slope) const {
  if (kind == ProfileKind::kExact) {
    ExactDeviation(theta, radius, slope);
    *radius += nominal_radius_;
    return;
  }
  // Cubic Hermite on the periodic grid; the size is a power of two, so & wraps the index.
  const double position = theta * inverse_grid_step_;
  const double cell = std::floor(position);
  const double t = position - cell;
  const std::int64_t mask = static_cast<std::int64_t>(grid_.size()) - 1;
  const std::int64_t left = static_cast<std::int64_t>(cell) & mask;
  const GridNode& p0 = grid_[left];
  const GridNode& p1 = grid_[(left + 1) & mask];
  const double t2 = t * t, t3 = t2 * t;
  const double m0 = grid_step_ * p0.slope, m1 = grid_step_ * p1.slope;
  *radius = (2.0 * t3 - 3.0 * t2 + 1.0) * p0.radius + (t3 - 2.0 * t2 + t) * m0 +
            (3.0 * t2 - 2.0 * t3) * p1.radius + (t3 - t2) * m1;
  *slope = ((6.0 * t2 - 6.0 * t) * (p0.radius - p1.radius) + (3.0 * t2 - 4.0 * t + 1.0) * m0 +
            (3.0 * t2 - 2.0 * t) * m1) *
           inverse_grid_step_;
}

}  // namespace wt
