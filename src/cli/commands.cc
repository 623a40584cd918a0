#include "cli/commands.h"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "model/simulation.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// Above this estimated output a run says how much it will write (stderr, one line).
constexpr double kOutputWarningBytes = 200e6;
// Average bytes of one CSV number: 9 significant digits, sign, point, exponent, separator.
constexpr double kBytesPerCsvNumber = 15.0;
// Bytes of one number of channels.h5 before compression (float64): the estimate's upper bound.
constexpr double kBytesPerHdf5Number = 8.0;

std::string Gigabytes(double bytes) {
  std::ostringstream text;
  text.precision(3);
  text << bytes / 1e9 << " GB";
  return text.str();
}

// The channel files of a run folder (the CSVs, channels.h5 or both, by output.format): rows
// (every output.every-th step) and columns, from the case's output settings
// (model/run_output.cc writes them).
struct OutputEstimate {
  double rows = 0, columns = 0, bytes = 0;
  std::string what;  // "CSV", "HDF5 (before compression)", "CSV and HDF5 (...)"
};

OutputEstimate EstimateOutput(const Case& c) {
  const double steps = std::ceil(c.simulation.duration / c.simulation.time_step);
  const double layers = static_cast<double>(c.track.support.ballast_mass.size());
  OutputEstimate e;
  e.rows = std::floor(steps / std::max(1, c.output.every)) + 1;
  e.columns = 3.0 * (c.output.rail_nodes.size() + c.output.rail_positions.size()) +
              (c.track.discrete_supports ? c.output.sleepers.size() * (1 + layers) : 0.0) +
              2.0 * c.vehicle.masses.size() + 1 + 6 + 4;  // + contact.csv, the time columns
  const double snapshots = steps / std::max(1, c.output.load_distribution_every);
  const double numbers = e.rows * e.columns + snapshots * (c.contact.points + 2);
  const bool csv = c.output.format != OutputFormat::kHdf5;
  const bool hdf5 = c.output.format != OutputFormat::kCsv;
  e.bytes = numbers * ((csv ? kBytesPerCsvNumber : 0.0) + (hdf5 ? kBytesPerHdf5Number : 0.0));
  e.what = csv && hdf5 ? "CSV and HDF5 (HDF5 before compression)"
           : hdf5      ? "HDF5 (before compression)"
                       : "CSV";
  return e;
}

// Refuses a run above --max-output-gb, warns above kOutputWarningBytes.
void CheckOutputSize(const Case& c, const SimulateOptions& options) {
  const OutputEstimate e = EstimateOutput(c);
  std::ostringstream figures;
  figures.precision(10);
  figures << "about " << Gigabytes(e.bytes) << " of " << e.what << " (" << e.rows << " rows x "
          << e.columns << " columns)";
  if (e.bytes > options.max_output_gb * 1e9)
    throw InputError(options.case_file, "--max-output-gb",
                     "the run would write " + figures.str() + ", above the limit of " +
                         Gigabytes(options.max_output_gb * 1e9) +
                         "; raise output.every, shorten simulation.duration, list fewer "
                         "output.rail_nodes, set output.format = \"hdf5\", or raise "
                         "--max-output-gb");
  if (e.bytes > kOutputWarningBytes)
    std::cerr << "wheeltrack: warning: the run will write " << figures.str() << "\n";
}

// The files of the run folder, for the last line of simulate.
std::string RunFolderFiles(const Case& c) {
  const std::string csvs = "rail.csv, track.csv, vehicle.csv, contact.csv, load_distribution.csv, ";
  switch (c.output.format) {
    case OutputFormat::kCsv:
      return "summary.json, " + csvs + "wheel_profile.csv, case.resolved.toml";
    case OutputFormat::kCsvAndHdf5:
      return "summary.json, " + csvs + "channels.h5, wheel_profile.csv, case.resolved.toml";
    case OutputFormat::kHdf5:
      return "summary.json, channels.h5, wheel_profile.csv, case.resolved.toml";
  }
  return "";
}

// Refuses to start when the file system of `folder` has less free space than `bytes`.
void CheckFreeSpace(const fs::path& folder, double bytes, const std::string& shown) {
  std::error_code ec;
  const fs::space_info space = fs::space(folder, ec);
  if (ec || static_cast<double>(space.available) >= 1.05 * bytes) return;
  throw InputError(shown, "--out",
                   "the run would write about " + Gigabytes(bytes) + " but only " +
                       Gigabytes(static_cast<double>(space.available)) +
                       " is free there; the run is not started");
}

}  // namespace

int RunSimulate(const SimulateOptions& options) {
  const Case c = LoadCase(options.case_file, options.overrides);
  const fs::path out = options.out.empty() ? fs::path("runs") / c.name : fs::path(options.out);
  CheckOutputSize(c, options);
  StagedDirectory staged(out, {options.overwrite, options.force_delete, "simulate"});
  CheckFreeSpace(staged.path(), EstimateOutput(c).bytes, out.string());
  Simulation simulation(c);
  const SimulationResult result = simulation.Run();
  WriteRunFolder(staged.path(), c, simulation, result);
  ThrowIfInterrupted();  // a signal while the files were written: nothing is kept
  staged.Commit();
  if (!options.quiet) {
    std::cout << BriefReport(c, result.summary);
    std::cout << "results: " << staged.target().string() << "/ (" << RunFolderFiles(c) << ")\n";
  }
  return 0;
}

std::vector<double> ParseRange(const std::string& text, std::string* key) {
  return ParseRangeValues(text, "--range", key);
}

}  // namespace wt
