// Writing a run folder: atomically (a temporary folder renamed when complete), CSV time
// histories with "name [unit]" headers, summary.json and case.resolved.toml.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "model/case.h"
#include "model/simulation.h"

namespace wt {

// A folder that appears at `target` only when Commit() succeeds; otherwise it is removed.
class StagedDirectory {
 public:
  // Throws InputError if the parent is not writable or `target` exists (unless overwrite).
  StagedDirectory(const std::filesystem::path& target, bool overwrite);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  void Commit();

 private:
  std::filesystem::path target_, staging_;
  bool overwrite_ = false, committed_ = false;
};

// Fixed-precision (9 significant digits) formatting for CSV and JSON numbers.
void AppendNumber(std::string* out, double value);

// One row per sample: the first column (`first_column`, e.g. "time [s]"), then each channel as
// "name [unit]". Throws InputError when the file cannot be written.
void WriteCsv(const std::filesystem::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column = "time [s]");
void WriteText(const std::filesystem::path& path, const std::string& text);

toml::table SummaryTable(const Case& c, const RunSummary& summary);
std::string ToJson(const toml::table& table);

// Everything of one simulation: summary.json, case.resolved.toml, the channel CSVs,
// load_distribution.csv (distributed contact) and wheel_profile.csv.
void WriteRunFolder(const std::filesystem::path& folder, const Case& c, const Simulation& sim,
                    const SimulationResult& result);

// A short human-readable summary for the terminal.
std::string BriefReport(const Case& c, const RunSummary& summary);

}  // namespace wt
