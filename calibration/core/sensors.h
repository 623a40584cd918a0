// The sensor model shared by calibration and `wheeltrack synth`: the model output a channel
// measures (a channel of the output layout, model/output_layout.h), recorded at every step
// and low-pass filtered (anti-alias) before resampling.
#pragma once

#include <string>
#include <vector>

#include "core/spec.h"
#include "model/case.h"
#include "model/output_layout.h"
#include "model/simulation.h"

namespace wt::calib {

struct SensorRequest {
  ChannelMap map;
  double cutoff_hz = 0.0;  // anti-alias low-pass (Hz)
};

struct SensorSeries {
  RunSummary summary;
  std::vector<double> time;                  // s, every step
  std::vector<std::vector<double>> channel;  // filtered model output, one per request (SI)
};

// Simulates `c` recording exactly the requested outputs. Throws like Simulation::Run.
SensorSeries SimulateSensors(const Case& c, const std::vector<SensorRequest>& requests);

// The two halves of SimulateSensors. The run's request: each measured channel once, at every
// step, nothing else.
OutputRequest SensorOutputRequest(const std::vector<SensorRequest>& requests);
// The sensors' series from a run that recorded their channels at every step (in any order,
// among any others): found by id, low-passed at each request's cutoff.
SensorSeries SensorSeriesFrom(SimulationResult result, const std::vector<SensorRequest>& requests,
                              double time_step);

// The output-layout id of the channel a sensor measures, e.g. "rail_accel:node=71".
std::string SensorChannelId(const ChannelMap& map);
// The sensor a layout channel is, for `column` (synth's --channel NAME=ID). Throws InputError
// for a channel that is no sensor output.
ChannelMap SensorMapOf(const std::string& column, const ChannelInfo& channel);

std::string UnitOf(OutputKind kind);  // "m/s^2", "m" or "N"
std::string OutputName(OutputKind kind);

}  // namespace wt::calib
