#include "core/sensors.h"

#include <algorithm>

#include "base/errors.h"
#include "post/filters.h"

namespace wt::calib {

std::string UnitOf(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRailAccel:
    case OutputKind::kSleeperAccel:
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
    case OutputKind::kSleeperAccel:
      return "sleeper_accel";
    case OutputKind::kMassAccel:
      return "mass_accel";
    case OutputKind::kMassDisplacement:
      return "mass_displacement";
    case OutputKind::kContactForce:
      return "contact_force";
  }
  return "?";
}

std::string SensorChannelId(const ChannelMap& m) {
  switch (m.output) {
    case OutputKind::kRailAccel:
      return RailChannelId(ChannelQuantity::kRailAccel, m.node, m.position);
    case OutputKind::kRailDisplacement:
      return RailChannelId(ChannelQuantity::kRailDisplacement, m.node, m.position);
    case OutputKind::kSleeperDisplacement:
    case OutputKind::kSleeperAccel:
      return OutputName(m.output) + ":sleeper=" + std::to_string(m.sleeper);
    case OutputKind::kMassAccel:
    case OutputKind::kMassDisplacement:
      return OutputName(m.output) + ":" + m.mass;
    case OutputKind::kContactForce:
      return "contact_force";
  }
  WT_CHECK(false, "a sensor output without its channel");
}

ChannelMap SensorMapOf(const std::string& column, const ChannelInfo& channel) {
  ChannelMap m;
  m.column = column;
  switch (channel.quantity) {
    case ChannelQuantity::kRailAccel:
    case ChannelQuantity::kRailDisplacement:
      if (channel.lowpass_hz > 0) break;
      m.output = channel.quantity == ChannelQuantity::kRailAccel ? OutputKind::kRailAccel
                                                                 : OutputKind::kRailDisplacement;
      m.node = channel.node;
      if (channel.node == 0) m.position = channel.position;
      return m;
    case ChannelQuantity::kSleeperDisplacement:
    case ChannelQuantity::kSleeperAccel:
      m.output = channel.quantity == ChannelQuantity::kSleeperAccel
                     ? OutputKind::kSleeperAccel
                     : OutputKind::kSleeperDisplacement;
      m.sleeper = channel.sleeper;
      return m;
    case ChannelQuantity::kMassAccel:
    case ChannelQuantity::kMassDisplacement:
      m.output = channel.quantity == ChannelQuantity::kMassAccel ? OutputKind::kMassAccel
                                                                 : OutputKind::kMassDisplacement;
      m.mass = channel.mass;
      return m;
    case ChannelQuantity::kContactForce:
      m.output = OutputKind::kContactForce;
      return m;
    default:
      break;
  }
  throw InputError(
      "--channel", channel.id,
      "not a sensor output (rail_accel, rail_displacement, sleeper_displacement, sleeper_accel, "
      "mass_accel, mass_displacement or contact_force, unfiltered)");
}

OutputRequest SensorOutputRequest(const std::vector<SensorRequest>& requests) {
  OutputRequest request;
  request.every = 1;
  request.load_distribution_every = 0;
  for (const SensorRequest& r : requests) {
    std::string id = SensorChannelId(r.map);
    if (std::find(request.channels.begin(), request.channels.end(), id) == request.channels.end())
      request.channels.push_back(std::move(id));
  }
  return request;
}

SensorSeries SensorSeriesFrom(SimulationResult result, const std::vector<SensorRequest>& requests,
                              double time_step) {
  SensorSeries out;
  out.summary = std::move(result.summary);
  out.time = std::move(result.time);
  const double rate = 1.0 / time_step;
  for (const SensorRequest& r : requests)
    out.channel.push_back(LowPassZeroPhase(result.Find(SensorChannelId(r.map)).values, rate,
                                           r.cutoff_hz, 4, "trace.channel.lowpass_hz"));
  return out;
}

SensorSeries SimulateSensors(const Case& c, const std::vector<SensorRequest>& requests) {
  Simulation simulation(c);
  return SensorSeriesFrom(simulation.Run(SensorOutputRequest(requests)), requests,
                          c.simulation.time_step);
}

}  // namespace wt::calib
