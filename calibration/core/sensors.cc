#include "core/sensors.h"

#include <algorithm>

#include "base/errors.h"
#include "post/filters.h"

namespace wt::calib {

std::string UnitOf(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRailAccel:
    case OutputKind::kMassAccel:
      return "m/s^2";
    case OutputKind::kContactForce:
      return "N";
    default:
      return "m";
  }
}

std::string OutputName(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRailAccel:
      return "rail_accel";
    case OutputKind::kRailDisplacement:
      return "rail_displacement";
    case OutputKind::kSleeperDisplacement:
      return "sleeper_displacement";
    case OutputKind::kMassAccel:
      return "mass_accel";
    case OutputKind::kMassDisplacement:
      return "mass_displacement";
    case OutputKind::kContactForce:
      return "contact_force";
  }
  return "?";
}

SensorSeries SimulateSensors(Case c, const std::vector<SensorRequest>& requests) {
  c.output.every = 1;
  c.output.rail_accel_lowpass_hz = 0;
  c.output.load_distribution_every = 1000000;
  c.output.rail_nodes.clear();
  c.output.rail_positions.clear();
  c.output.sleepers.clear();
  struct Where {
    std::string file;
    int index;
    bool position;  // index counts among the rail positions
  };
  std::vector<Where> where;
  const int layers = static_cast<int>(c.track.support.ballast_mass.size());
  for (const SensorRequest& r : requests) {
    const ChannelMap& m = r.map;
    switch (m.output) {
      case OutputKind::kRailAccel:
      case OutputKind::kRailDisplacement: {
        const int component = m.output == OutputKind::kRailAccel ? 2 : 0;
        if (m.node > 0) {
          c.output.rail_nodes.push_back(m.node);
          where.push_back({"rail.csv",
                           component + 3 * static_cast<int>(c.output.rail_nodes.size() - 1),
                           false});
        } else {
          c.output.rail_positions.push_back(m.position);
          where.push_back({"rail.csv",
                           component + 3 * static_cast<int>(c.output.rail_positions.size() - 1),
                           true});
        }
        break;
      }
      case OutputKind::kSleeperDisplacement:
        c.output.sleepers.push_back(m.sleeper);
        where.push_back(
            {"track.csv", (1 + layers) * static_cast<int>(c.output.sleepers.size() - 1), false});
        break;
      case OutputKind::kMassAccel:
      case OutputKind::kMassDisplacement: {
        const auto& names = c.vehicle.names;
        const auto it = std::find(names.begin(), names.end(), m.mass);
        if (it == names.end())
          throw InputError("channel", m.column, "no vehicle mass named '" + m.mass + "'");
        const int mass = static_cast<int>(it - names.begin());
        where.push_back(
            {"vehicle.csv", 1 + 2 * mass + (m.output == OutputKind::kMassAccel ? 1 : 0), false});
        break;
      }
      case OutputKind::kContactForce:
        where.push_back({"contact.csv", 0, false});
        break;
    }
  }
  Simulation simulation(c);
  SimulationResult result = simulation.Run();
  SensorSeries out;
  out.summary = result.summary;
  out.time = result.time;
  const int node_channels = 3 * static_cast<int>(c.output.rail_nodes.size());
  const double rate = 1.0 / c.simulation.time_step;
  for (size_t k = 0; k < requests.size(); ++k) {
    const int index = where[k].position ? node_channels + where[k].index : where[k].index;
    const ChannelGroup* group = nullptr;
    for (const ChannelGroup& g : result.groups)
      if (g.file == where[k].file) group = &g;
    WT_CHECK(group && index < static_cast<int>(group->channels.size()), "sensor channel lookup");
    out.channel.push_back(LowPassZeroPhase(group->channels[index].values, rate,
                                           requests[k].cutoff_hz, 4, "trace.channel.lowpass_hz"));
  }
  return out;
}

}  // namespace wt::calib
