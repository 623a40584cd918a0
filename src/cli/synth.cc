#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/calibrate.h"
#include "core/sensors.h"
#include "io/run_folder.h"
#include "model/case_io.h"
#include "model/output_layout.h"
#include "post/filters.h"

namespace wt::calib {
namespace fs = std::filesystem;

namespace {

// NAME=CHANNEL, CHANNEL a sensor's id in the output layout (model/output_layout.h):
// rail_accel:node=71, rail_accel:x=3.8, sleeper_displacement:sleeper=8, mass_accel:contact_mass,
// contact_force.
ChannelMap ParseChannel(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--channel", text, "expected NAME=OUTPUT[:LOCATION]");
  try {
    return SensorMapOf(text.substr(0, eq), ParseChannelId(text.substr(eq + 1)));
  } catch (const InputError& e) {
    throw InputError("--channel", text, e.reason());  // the option and the whole argument
  }
}

}  // namespace

int RunSynthCommand(const SynthOptions& options) {
  const Case c = LoadCase(options.case_file, options.overrides);
  if (options.channels.empty()) throw InputError("--channel", "", "give at least one channel");
  if (!(options.rate_hz > 0) || options.rate_hz >= 0.5 / c.simulation.time_step)
    throw InputError("--rate", std::to_string(options.rate_hz),
                     "must be > 0 and below the model's Nyquist frequency");
  if (options.out.empty()) throw InputError("--out", "", "give the output CSV file");
  if (fs::exists(options.out) && !options.overwrite)
    throw InputError(options.out, "--out", "the file exists; pass --overwrite");
  std::vector<SensorRequest> requests;
  for (const std::string& text : options.channels)
    requests.push_back({ParseChannel(text), 0.4 * options.rate_hz});
  const SensorSeries series = SimulateSensors(c, requests);
  // Measured time t_k = k / rate, where the model time t_k + offset lies in the run.
  std::vector<double> time, shifted;
  for (long k = 0;; ++k) {
    const double t = k / options.rate_hz;
    if (t + options.offset_s > c.simulation.duration) break;
    if (t + options.offset_s < 0) continue;
    time.push_back(t);
    shifted.push_back(t + options.offset_s);
  }
  std::mt19937 random(options.seed);
  std::vector<Channel> channels;
  for (size_t k = 0; k < requests.size(); ++k) {
    std::vector<double> values = ResampleLinear(series.time, series.channel[k], shifted);
    double rms = 0;
    for (double v : values) rms += v * v;
    rms = std::sqrt(rms / values.size());
    const double sd = options.noise + options.noise_fraction * rms;
    std::normal_distribution<double> noise(0.0, sd > 0 ? sd : 1.0);
    if (sd > 0)
      for (double& v : values) v += noise(random);
    channels.push_back({requests[k].map.column, UnitOf(requests[k].map.output), values});
    std::cerr << "synth: " << requests[k].map.column << ": rms " << rms << " "
              << channels.back().unit << ", noise sd " << sd << "\n";
  }
  const fs::path target = fs::absolute(options.out);
  WriteCsvAtomically(target, time, channels);
  std::cout << "synthetic trace: " << target.string() << " (" << time.size() << " rows, "
            << channels.size() << " channels)\n";
  return 0;
}

}  // namespace wt::calib
