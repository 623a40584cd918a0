// The calibrate and synth commands (cli/calibrate.cc, cli/synth.cc).
#pragma once

#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/run_folder.h"  // Channel

namespace wt {
struct Case;
}

namespace wt::calib {

struct CalibrateOptions {
  std::string spec_file;
  // Instead of spec_file: a spec as a tree (the Python module's dict), named spec_file in
  // messages ("<dict>"), its relative paths resolved against the current directory.
  const toml::table* spec_tree = nullptr;
  std::vector<std::string> overrides;  // --set on the spec
  std::string out;
  bool overwrite = false;
  bool force_delete = false;  // --force-delete: replace any --out folder
  bool write_folder = true;   // false: only the outcome (the Python module without out=)
};

// A calibration's outcome as values: what calibration.json and evaluations.csv hold, at full
// precision.
struct CalibrationOutcome {
  nlohmann::json result;                     // calibration.json's content
  std::vector<std::string> parameter_names;  // in the spec's order, as evaluations.csv's columns
  // One row per evaluation, in the order of evaluations.csv: the physical parameter values,
  // the cost (NaN when the simulation failed), the purpose ("residual", "jacobian") and status.
  std::vector<std::vector<double>> evaluation_values;
  std::vector<double> evaluation_cost, evaluation_wall_s;
  std::vector<std::string> evaluation_purpose, evaluation_status;
  std::string report;  // the lines `calibrate` prints on stdout
  std::string folder;  // the folder written (empty with write_folder = false)
  int exit_code = 0;   // calibrate's: 0, 4 (not converged), 5 (does not describe the data), 130
};

// Runs the spec and, with write_folder, writes its folder (staged). Prints only the optimiser's
// progress lines on stderr. Throws InputError for a bad spec. Under mpirun the Jacobian's model
// columns go over the ranks; a rank other than the coordinator serves them and returns an empty
// outcome (exit code 0, no folder, no report).
CalibrationOutcome Calibrate(const CalibrateOptions& options);
// Calibrate(), then the report on stdout; returns the exit code.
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
  // A synthetic FRF instead of a trace (--frf-excite given): receptances between the excitation
  // and each response point at `points` frequencies from from_hz to to_hz (log-spaced), with
  // multiplicative log-normal magnitude noise of sd noise_fraction and additive phase noise.
  std::string frf_excite;
  std::vector<std::string> frf_respond;
  double from_hz = 20.0, to_hz = 3000.0;
  int points = 200;
  double phase_noise_deg = 0.0;
  // With frf_excite: the track decay rate in the one-third-octave bands from from_hz to to_hz
  // instead (band_centre [Hz], decay_rate [dB/m]), Gaussian noise of sd `noise` (dB/m).
  bool decay_rate = false;
};
int RunSynthCommand(const SynthOptions& options);

// A synthetic trace (not an FRF): the channels' names, units and noisy values at `time`.
struct SynthTrace {
  std::vector<double> time;           // s, measured time
  std::vector<Channel> channels;      // the NAMEs of options.channels, in their order
  std::vector<double> rms, noise_sd;  // per channel, before the noise; the noise's sd
};
// The trace RunSynthCommand writes, as values (options.out is neither needed nor checked).
// Throws InputError like CheckSynthOptions.
SynthTrace MakeSynthTrace(const SynthOptions& options, const Case& c);
// --out names a file that may be written (not a folder; existing only with overwrite).
void CheckSynthOut(const SynthOptions& options);

// Limits of synth's options (docs/reliability.md, "Input checks"): the offset lies below the
// duration (the trace overlaps the window) and above -kSynthMaxLeadSeconds, and the trace's
// last time stays below kSynthTimeResolutionLimit / rate, where the 9 significant digits of
// the CSV still resolve a hundredth of the sample period (78 s at 25.6 kHz); the trace has at
// least 2 and at most TraceCsvOptions::max_rows samples (so that `calibrate` reads it back).
inline constexpr double kSynthMaxLeadSeconds = 3600.0;
inline constexpr double kSynthTimeResolutionLimit = 2e6;  // 0.01 / 5e-9 (9 digits, rounded)

// Checks every option of `synth` against the loaded case `c` before any simulation: the
// rate, noise, offset and sample count, each channel's NAME (a CSV header name: no comma,
// quote, bracket or control character, not "time", unique) and its output and location in
// the model. Throws a one-line InputError naming the option. Returns the number of samples
// the trace will have.
long CheckSynthOptions(const SynthOptions& options, const Case& c);

}  // namespace wt::calib
