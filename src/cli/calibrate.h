// The calibrate and synth commands (cli/calibrate.cc, cli/synth.cc).
#pragma once

#include <string>
#include <vector>

namespace wt::calib {

struct CalibrateOptions {
  std::string spec_file;
  std::vector<std::string> overrides;  // --set on the spec
  std::string out;
  bool overwrite = false;
  bool force_delete = false;  // --force-delete: replace any --out folder
};
int RunCalibrateCommand(const CalibrateOptions& options);

struct SynthOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::vector<std::string> channels;  // NAME=OUTPUT[:LOCATION], e.g. s8=rail_accel:node=71
  double rate_hz = 25600;
  double noise = 0.0;           // absolute noise sd (channel unit)
  double noise_fraction = 0.0;  // noise sd as a fraction of the channel's RMS
  double offset_s = 0.0;        // measured time = model time - offset
  unsigned seed = 1;
  std::string out;  // CSV file
  bool overwrite = false;
};
int RunSynthCommand(const SynthOptions& options);

}  // namespace wt::calib
