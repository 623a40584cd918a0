// Agreement of a run with a reference run of the same case (issue 3's acceptance measure): for
// each channel, the larger of the relative deviation of the peak |x| and the RMS of the
// difference relative to the RMS of the reference; for each family, the worst channel. Filtered
// channels skip kFilterEdge at each end of the record.
#pragma once

#include <string>
#include <vector>

#include "model/simulation.h"

namespace wt {

// s, excluded at each end of low-pass filtered channels (the filter's edge transients).
constexpr double kFilterEdge = 0.005;

struct ChannelDeviation {
  std::string name;
  double peak = 0.0;      // -, | max|x| - max|x_ref| | / max|x_ref|
  double rms_diff = 0.0;  // -, rms(x - x_ref) / rms(x_ref)
  double worst() const { return peak > rms_diff ? peak : rms_diff; }
};

struct SolverDeviation {
  double contact_force = 0.0;    // contact.csv contact_force
  double penetration = 0.0;      // contact.csv penetration
  double vehicle_accel = 0.0;    // vehicle.csv *_accel, worst mass
  double rail_accel_lp5k = 0.0;  // rail.csv *_accel_lp5000Hz, worst probe
  std::vector<ChannelDeviation> channels;
};

// Throws SimulationError if the runs do not have the same channels and times, or if the rail
// accelerations are not low-passed at 5 kHz (output.rail_accel_lowpass_hz = 5000).
SolverDeviation CompareRuns(const SimulationResult& reference, const SimulationResult& run);

}  // namespace wt
