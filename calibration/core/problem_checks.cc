// The checks of CalibrationProblem's construction that concern one channel of a trace: its
// mapping to a model output (against the base case) and its time window.
#include <algorithm>

#include "base/errors.h"
#include "base/format.h"
#include "core/problem.h"

namespace wt::calib {
namespace {

std::string ExactCheckNumber(double x) { return FormatShortest(x); }

}  // namespace

void CalibrationProblem::CheckMapping(const ChannelMap& map) const {
  if (map.output == OutputKind::kMassAccel || map.output == OutputKind::kMassDisplacement) {
    const auto& names = base_case_.vehicle.names;
    if (std::find(names.begin(), names.end(), map.mass) == names.end())
      throw InputError(spec_.source, "trace.channel.mass",
                       "no vehicle mass named '" + map.mass + "'");
  }
  if ((map.output == OutputKind::kRailAccel || map.output == OutputKind::kRailDisplacement) &&
      map.node == 0 && map.position < 0)
    throw InputError(spec_.source, "trace.channel." + map.column,
                     "a rail output needs a node or a position");
  const TrackParams& track = base_case_.track;
  const bool sleeper_output =
      map.output == OutputKind::kSleeperDisplacement || map.output == OutputKind::kSleeperAccel;
  if (sleeper_output && (map.sleeper < 1 || map.sleeper > track.sleepers))
    throw InputError(spec_.source, "trace.channel.sleeper",
                     map.column + ": no sleeper " + std::to_string(map.sleeper) +
                         " (the track has sleepers 1 to " + std::to_string(track.sleepers) + ")");
  if (map.output != OutputKind::kRailAccel && map.output != OutputKind::kRailDisplacement) return;
  const int rail_nodes = (track.sleepers - 1) * track.elements_per_bay + 1;
  const double rail_length = (track.sleepers - 1) * track.sleeper_spacing;
  if (map.node > rail_nodes)
    throw InputError(spec_.source, "trace.channel.node",
                     map.column + ": node " + std::to_string(map.node) +
                         " is beyond the rail, which has nodes 1 to " + std::to_string(rail_nodes));
  if (map.node == 0 && map.position > rail_length)
    throw InputError(spec_.source, "trace.channel.position",
                     map.column + ": position " + ExactCheckNumber(map.position) +
                         " m is beyond the rail, which spans 0 to " +
                         ExactCheckNumber(rail_length) + " m");
}

void CalibrationProblem::CheckWindow(const Trace& trace, const ChannelMap& map) const {
  // Model time = measured time + offset; the offset may take any value within its bounds.
  const double duration = base_case_.simulation.duration;
  const double first = trace.time.front(), last = trace.time.back();
  const double lo = map.offset.fit ? map.offset.lower : map.offset.initial;
  const double hi = map.offset.fit ? map.offset.upper : map.offset.initial;
  auto covered = [&](double offset) {
    return std::max(0.0, std::min(last + offset, duration) - std::max(first + offset, 0.0));
  };
  // The covered length is piecewise linear in the offset: its maximum is at a bound or where
  // a trace end meets a window end.
  double best = 0.0;
  for (double offset : {lo, hi, std::clamp(-first, lo, hi), std::clamp(duration - last, lo, hi)})
    best = std::max(best, covered(offset));
  const std::string times = "the trace's times " + ExactCheckNumber(first) + " to " +
                            ExactCheckNumber(last) + " s with the offset in [" +
                            ExactCheckNumber(lo) + ", " + ExactCheckNumber(hi) + "] s";
  const std::string advice =
      " (model time = measured time + offset): set the channel's offset to about " +
      ExactCheckNumber(0.0 - first) + " s, or shift the time column to start at 0";
  if (last + hi < 0.0 || first + lo > duration || best <= 0.0)
    throw InputError(trace.file, map.column,
                     times + " lie entirely outside the simulated window [0, " +
                         ExactCheckNumber(duration) + "] s" + advice);
  const double fraction = best / duration;
  if (fraction < spec_.min_window_coverage)
    throw InputError(trace.file, map.column,
                     times + " cover at most " + FormatSignificant(100 * fraction, 3) +
                         " % of the simulated window [0, " + ExactCheckNumber(duration) +
                         "] s, below min_window_coverage = " +
                         FormatSignificant(100 * spec_.min_window_coverage, 3) + " %" + advice);
}

}  // namespace wt::calib
