// The case: every input of a simulation. Each physics folder owns its parameter struct and
// its schema section (e.g. track/track_params.h, track/track_schema.h); the case aggregates
// them with the run's own settings (simulation, output), declared in model/case_schema.cc.
#pragma once

#include <string>
#include <vector>

#include "contact/contact_params.h"
#include "integration/integration_params.h"
#include "track/track_params.h"
#include "vehicle/vehicle_params.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_params.h"

namespace wt {

struct SimulationParams {
  double duration = 0.4;    // s
  double time_step = 5e-6;  // s
  double gravity = 9.81;    // m/s^2
};

// The files the channels go to (docs/user-guide.md, "The run folder").
enum class OutputFormat {
  kCsv,         // the channel CSVs
  kCsvAndHdf5,  // the channel CSVs and channels.h5
  kHdf5,        // channels.h5 instead of the channel CSVs
};

struct OutputParams {
  std::vector<int> rail_nodes = {31, 41, 51, 61, 71};  // 1-based node numbers
  std::vector<double> rail_positions;                  // m, extra rail points
  std::vector<int> sleepers = {4, 5, 6, 7, 8};         // 1-based, sleeper + ballast outputs
  int every = 1;                                       // write every n-th step
  double rail_accel_lowpass_hz = 5000;                 // Hz, 0 = off
  int load_distribution_every = 40;                    // steps between q(x) snapshots
  OutputFormat format = OutputFormat::kCsv;
};

struct Case {
  int format_version = 1;
  std::string name = "case";
  RailParams rail;
  TrackParams track;
  VehicleParams vehicle;
  WheelParams wheel;
  IrregularityParams irregularity;
  ContactParams contact;
  IntegrationParams integration;
  SimulationParams simulation;
  OutputParams output;
};

}  // namespace wt
