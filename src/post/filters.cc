#include "post/filters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "base/errors.h"
#include "base/format.h"

namespace wt {
namespace {

constexpr int kMaxOrder = 8;
constexpr int kMaxSections = kMaxOrder / 2;
// The odd padding is long enough for the start-up transient of the least damped pole pair
// (decay rate sin(pi / (2 n)) 2 pi fc, 1/s) to decay by exp(-kPadDecayNepers) (see filters.h).
constexpr double kPadDecayNepers = 20.0;

// One second-order low-pass section H(s) = 1 / (s^2 + damping s + 1) (s normalised to the
// cutoff), discretised by the bilinear transform with pre-warping, g = tan(pi fc / fs). It runs
// as a trapezoidal state-variable filter (A. Simper, "Linear trapezoidal integrated SVF",
// Cytomic 2013): the same transfer function as the direct-form biquad
// g^2 (1 + z^-1)^2 / ((1 + d g + g^2) + 2 (g^2 - 1) z^-1 + (1 - d g + g^2) z^-2),
// but with no cancellation at low fc / fs and a DC gain of exactly 1 in floating point.
struct Section {
  double damping;  // d = 2 sin((2 k - 1) pi / (2 n)), the analog pole pair's 2 zeta
  double gain1;    // 1 / (1 + g (g + d))
  double gain2;    // g gain1
  double gain3;    // g gain2
};

struct Cascade {
  double g = 0.0;  // tan(pi fc / fs)
  std::array<Section, kMaxSections> sections;
  int count = 0;
};

std::string FormatHz(double value) { return FormatSignificant(value, 6) + " Hz"; }

void ValidateDesign(double sample_rate_hz, double cutoff_hz, int order, const std::string& key) {
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    throw InputError("case", key, "sample rate " + FormatHz(sample_rate_hz) + " must be positive");
  }
  if (!(cutoff_hz > 0.0)) {
    throw InputError("case", key, "cutoff " + FormatHz(cutoff_hz) + " must be positive");
  }
  const double nyquist_hz = 0.5 * sample_rate_hz;
  if (!(cutoff_hz < nyquist_hz)) {
    throw InputError("case", key,
                     "cutoff " + FormatHz(cutoff_hz) + " is not below the Nyquist frequency " +
                         FormatHz(nyquist_hz));
  }
  if (order < 2 || order > kMaxOrder || order % 2 != 0) {
    throw InputError("case", key,
                     "filter order " + std::to_string(order) + " must be even, from 2 to 8");
  }
}

// Butterworth low-pass of even `order`: order/2 sections with the prototype's pole pairs.
Cascade DesignButterworth(double sample_rate_hz, double cutoff_hz, int order) {
  Cascade cascade;
  cascade.g = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  const double g = cascade.g;
  cascade.count = order / 2;
  for (int index = 0; index < cascade.count; ++index) {
    Section& section = cascade.sections[index];
    section.damping = 2.0 * std::sin((2 * index + 1) * std::numbers::pi / (2.0 * order));
    section.gain1 = 1.0 / (1.0 + g * (g + section.damping));
    section.gain2 = g * section.gain1;
    section.gain3 = g * section.gain2;
  }
  return cascade;
}

// Runs the cascade in place over `data` (backwards when `reverse`). Each section starts in its
// steady state for a constant input equal to the first sample it processes (band state 0,
// low-pass state = input), so a constant passes bit for bit.
void FilterInPlace(const Cascade& cascade, std::span<double> data, bool reverse) {
  if (data.empty()) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(data.size());
  const std::ptrdiff_t first = reverse ? n - 1 : 0;
  const std::ptrdiff_t step = reverse ? -1 : 1;
  for (int s = 0; s < cascade.count; ++s) {
    const Section& section = cascade.sections[s];
    double band_state = 0.0;         // ic1eq: trapezoidal integrator state of the band output
    double low_state = data[first];  // ic2eq: same, low-pass output
    for (std::ptrdiff_t i = first, done = 0; done < n; i += step, ++done) {
      const double v3 = data[i] - low_state;
      const double band = section.gain1 * band_state + section.gain2 * v3;
      const double low = low_state + section.gain2 * band_state + section.gain3 * v3;
      band_state = 2.0 * band - band_state;
      low_state = 2.0 * low - low_state;
      data[i] = low;
    }
  }
}

}  // namespace

std::vector<double> LowPassZeroPhase(std::span<const double> signal, double sample_rate_hz,
                                     double cutoff_hz, int order, const std::string& key) {
  ValidateDesign(sample_rate_hz, cutoff_hz, order, key);
  const std::size_t n = signal.size();
  if (n <= 1) return std::vector<double>(signal.begin(), signal.end());

  const Cascade cascade = DesignButterworth(sample_rate_hz, cutoff_hz, order);
  const double slowest_decay_per_s =
      std::sin(std::numbers::pi / (2.0 * order)) * 2.0 * std::numbers::pi * cutoff_hz;
  const double settle_samples = std::ceil(kPadDecayNepers / slowest_decay_per_s * sample_rate_hz);
  const std::size_t wanted_pad = static_cast<std::size_t>(
      std::max(3.0 * (order + 1), std::min(settle_samples, static_cast<double>(n))));
  const std::size_t pad = std::min(wanted_pad, n - 1);

  // Odd extension: x[-k] = 2 x[0] - x[k], x[n-1+k] = 2 x[n-1] - x[n-1-k].
  std::vector<double> padded(n + 2 * pad);
  const double front = signal.front();
  const double back = signal.back();
  for (std::size_t k = 1; k <= pad; ++k) {
    padded[pad - k] = 2.0 * front - signal[k];
    padded[pad + n - 1 + k] = 2.0 * back - signal[n - 1 - k];
  }
  std::copy(signal.begin(), signal.end(), padded.begin() + static_cast<std::ptrdiff_t>(pad));

  FilterInPlace(cascade, padded, /*reverse=*/false);
  FilterInPlace(cascade, padded, /*reverse=*/true);

  const auto begin = padded.begin() + static_cast<std::ptrdiff_t>(pad);
  return std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(n));
}

double ButterworthMagnitude(double f_hz, double sample_rate_hz, double cutoff_hz, int order) {
  ValidateDesign(sample_rate_hz, cutoff_hz, order, "cutoff");
  const Cascade cascade = DesignButterworth(sample_rate_hz, cutoff_hz, order);
  // On the unit circle z = exp(j w), (1 - z^-1) / (1 + z^-1) = j tan(w / 2), so each section's
  // H(z) above equals g^2 / (g^2 - t^2 + j d g t) with t = tan(pi f / fs).
  const double t = std::tan(std::numbers::pi * f_hz / sample_rate_hz);
  const double g = cascade.g;
  double magnitude = 1.0;
  for (int s = 0; s < cascade.count; ++s) {
    const double real = g * g - t * t;
    const double imaginary = cascade.sections[s].damping * g * t;
    magnitude *= g * g / std::hypot(real, imaginary);
  }
  return magnitude;
}

std::vector<double> ResampleLinear(std::span<const double> time, std::span<const double> value,
                                   std::span<const double> query_time) {
  WT_CHECK(time.size() == value.size(), "ResampleLinear: time and value lengths differ");
  std::vector<double> result(query_time.size());
  if (query_time.empty()) return result;
  WT_CHECK(!time.empty(), "ResampleLinear: empty record");
  WT_CHECK(std::adjacent_find(time.begin(), time.end(), std::greater_equal<double>()) == time.end(),
           "ResampleLinear: time must be strictly increasing");

  for (std::size_t q = 0; q < query_time.size(); ++q) {
    const double t = query_time[q];
    if (!(t > time.front())) {
      result[q] = value.front();
    } else if (!(t < time.back())) {
      result[q] = value.back();
    } else {
      // time[right - 1] < t <= time[right]: the bracketing interval.
      const std::size_t right =
          static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t) - time.begin());
      const std::size_t left = right - 1;
      const double weight = (t - time[left]) / (time[right] - time[left]);
      result[q] = value[left] + weight * (value[right] - value[left]);
    }
  }
  return result;
}

}  // namespace wt
