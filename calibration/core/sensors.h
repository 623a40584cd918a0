// The sensor model shared by calibration and `wheeltrack synth`: the model output a channel
// measures, recorded at every step and low-pass filtered (anti-alias) before resampling.
#pragma once

#include <string>
#include <vector>

#include "core/spec.h"
#include "model/case.h"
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
SensorSeries SimulateSensors(Case c, const std::vector<SensorRequest>& requests);

std::string UnitOf(OutputKind kind);  // "m/s^2", "m" or "N"
std::string OutputName(OutputKind kind);

}  // namespace wt::calib
