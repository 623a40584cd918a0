#include "model/solver_comparison.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"

namespace wt {

namespace {

ChannelDeviation Compare(const Channel& reference, const Channel& run, size_t skip) {
  ChannelDeviation d;
  d.name = reference.name;
  double peak_ref = 0.0, peak = 0.0, sum_ref = 0.0, sum_diff = 0.0;
  const size_t n = reference.values.size();
  if (2 * skip >= n) skip = 0;
  for (size_t i = skip; i + skip < n; ++i) {
    const double x = reference.values[i], y = run.values[i];
    peak_ref = std::max(peak_ref, std::abs(x));
    peak = std::max(peak, std::abs(y));
    sum_ref += x * x;
    sum_diff += (y - x) * (y - x);
  }
  if (!std::isfinite(peak) || !std::isfinite(sum_diff)) {
    d.peak = d.rms_diff = INFINITY;
    return d;
  }
  d.peak = peak_ref > 0 ? std::abs(peak - peak_ref) / peak_ref : (peak > 0 ? INFINITY : 0.0);
  d.rms_diff = sum_ref > 0 ? std::sqrt(sum_diff / sum_ref) : (sum_diff > 0 ? INFINITY : 0.0);
  return d;
}

}  // namespace

SolverDeviation CompareRuns(const SimulationResult& reference, const SimulationResult& run) {
  if (reference.time.size() != run.time.size())
    throw SimulationError("the runs to compare have different outputs");
  // The zero-phase filter's edge transients: the direct solution carries an undamped
  // Nyquist-rate oscillation of its highest modes (Newmark has no numerical damping), which the
  // filter removes everywhere but within a few milliseconds of the ends of the record.
  size_t edge = 0;
  if (reference.time.size() > 1) {
    const double sample = reference.time[1] - reference.time[0];
    edge = static_cast<size_t>(std::ceil(kFilterEdge / sample));
  }
  SolverDeviation result;
  bool have_lowpass = false;
  if (reference.layout.channels().size() != run.layout.channels().size())
    throw SimulationError("the runs to compare have different outputs");
  for (const ChannelInfo& c : reference.layout.channels()) {
    const ChannelInfo* other = run.layout.TryFind(c.id);
    if (!other) throw SimulationError("the runs to compare have different outputs");
    const Channel& a = reference.groups[c.group].channels[c.column];
    const Channel& b = run.groups[other->group].channels[other->column];
    const ChannelDeviation d = Compare(a, b, c.lowpass_hz > 0 ? edge : 0);
    result.channels.push_back(d);
    if (c.quantity == ChannelQuantity::kContactForce) {
      result.contact_force = d.worst();
    } else if (c.quantity == ChannelQuantity::kPenetration) {
      result.penetration = d.worst();
    } else if (c.quantity == ChannelQuantity::kMassAccel) {
      result.vehicle_accel = std::max(result.vehicle_accel, d.worst());
    } else if (c.quantity == ChannelQuantity::kRailAccel && c.lowpass_hz == 5000.0) {
      result.rail_accel_lp5k = std::max(result.rail_accel_lp5k, d.worst());
      have_lowpass = true;
    }
  }
  if (!have_lowpass)
    throw SimulationError(
        "no rail acceleration low-passed at 5 kHz to compare (output.rail_nodes and "
        "output.rail_accel_lowpass_hz = 5000)");
  return result;
}

}  // namespace wt
