#include "core/alignment.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "post/filters.h"

namespace wt::calib {
namespace {

// Grid points beyond this are thinned (the step widened): a 40 ms range at 10 us is 4001.
// The work (grid points x measured samples) is capped too, at a few seconds of one core.
constexpr int kMaxGridPoints = 20001;
constexpr double kMaxGridWork = 4e8;

// Pearson correlation of a and b (same length); NaN when either is constant.
double Correlation(std::span<const double> a, std::span<const double> b) {
  const size_t n = a.size();
  double mean_a = 0, mean_b = 0;
  for (size_t i = 0; i < n; ++i) {
    mean_a += a[i];
    mean_b += b[i];
  }
  mean_a /= static_cast<double>(n);
  mean_b /= static_cast<double>(n);
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < n; ++i) {
    const double da = a[i] - mean_a, db = b[i] - mean_b;
    ab += da * db;
    aa += da * da;
    bb += db * db;
  }
  if (!(aa > 0) || !(bb > 0)) return NAN;
  return ab / std::sqrt(aa * bb);
}

}  // namespace

std::vector<double> EnergyEnvelope(std::span<const double> signal, double sample_rate_hz,
                                   double envelope_hz) {
  const size_t n = signal.size();
  std::vector<double> energy(n, 0.0);
  if (n < 3) return energy;
  // Least-squares line over the sample index.
  const double mid = 0.5 * static_cast<double>(n - 1);
  double mean = 0, slope_num = 0, slope_den = 0;
  for (size_t i = 0; i < n; ++i) mean += signal[i];
  mean /= static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double di = static_cast<double>(i) - mid;
    slope_num += di * (signal[i] - mean);
    slope_den += di * di;
  }
  const double slope = slope_num / slope_den;
  for (size_t i = 0; i < n; ++i) {
    const double d = signal[i] - mean - slope * (static_cast<double>(i) - mid);
    energy[i] = d * d;
  }
  const double cutoff = std::min(envelope_hz, 0.45 * sample_rate_hz);
  return LowPassZeroPhase(energy, sample_rate_hz, cutoff, 4, "envelope_hz");
}

EnvelopeAlignment AlignEnvelopes(std::span<const double> model_time,
                                 std::span<const double> model_envelope,
                                 std::span<const double> measured_time,
                                 std::span<const double> measured_envelope, double lower,
                                 double upper, double step) {
  WT_CHECK(lower <= upper && step > 0 && model_time.size() == model_envelope.size() &&
               measured_time.size() == measured_envelope.size() && !measured_time.empty(),
           "AlignEnvelopes: bad arguments");
  EnvelopeAlignment best;
  best.offset = std::clamp(0.0, lower, upper);
  const double range = upper - lower;
  // Clamped in double first: range / step may exceed any int.
  int points = range > 0 ? static_cast<int>(std::min(std::ceil(range / step) + 1.0,
                                                     static_cast<double>(kMaxGridPoints)))
                         : 1;
  const double work_cap = kMaxGridWork / static_cast<double>(measured_time.size());
  points = std::max(3, std::min({points, kMaxGridPoints, static_cast<int>(work_cap)}));
  if (!(range > 0)) points = 1;
  const double spacing = points > 1 ? range / (points - 1) : 0.0;
  std::vector<double> shifted(measured_time.size());
  auto score = [&](double offset) {
    for (size_t i = 0; i < shifted.size(); ++i) shifted[i] = measured_time[i] + offset;
    const std::vector<double> model = ResampleLinear(model_time, model_envelope, shifted);
    return Correlation(measured_envelope, model);
  };
  std::vector<double> scores(points);
  int arg = -1;
  for (int k = 0; k < points; ++k) {
    scores[k] = score(lower + k * spacing);
    if (std::isfinite(scores[k]) && (arg < 0 || scores[k] > scores[arg])) arg = k;
  }
  best.candidates = points;
  if (arg < 0) return best;
  best.offset = lower + arg * spacing;
  best.correlation = scores[arg];
  // Parabola through the best grid point and its neighbours.
  if (arg > 0 && arg + 1 < points && std::isfinite(scores[arg - 1]) &&
      std::isfinite(scores[arg + 1])) {
    const double curvature = scores[arg - 1] - 2 * scores[arg] + scores[arg + 1];
    if (curvature < 0) {
      const double shift = 0.5 * (scores[arg - 1] - scores[arg + 1]) / curvature;
      const double refined = std::clamp(best.offset + shift * spacing, lower, upper);
      const double refined_score = score(refined);
      if (refined_score >= best.correlation) {
        best.offset = refined;
        best.correlation = refined_score;
      }
    }
  }
  return best;
}

}  // namespace wt::calib
