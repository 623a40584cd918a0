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
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--range", text, "expected KEY=FROM:TO:STEP");
  *key = text.substr(0, eq);
  double parts[3];
  size_t start = eq + 1;
  for (int i = 0; i < 3; ++i) {
    size_t colon = text.find(':', start);
    if (i < 2 && colon == std::string::npos)
      throw InputError("--range", text, "expected KEY=FROM:TO:STEP");
    if (i == 2) colon = text.size();
    const std::string token = text.substr(start, colon - start);
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), parts[i]);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(parts[i]))
      throw InputError("--range", text, "'" + token + "' is not a number");
    start = colon + 1;
  }
  const double from = parts[0], to = parts[1], step = parts[2];
  if (step == 0 || (to - from) / step < 0)
    throw InputError("--range", text, "STEP must be non-zero and go from FROM towards TO");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 100000) throw InputError("--range", text, "more than 100000 values");
  std::vector<double> values;
  for (int i = 0; i < static_cast<int>(count); ++i) {
    // Rounded to 12 significant digits: 0.1 + 2 * 0.1 is 0.3, not 0.30000000000000004.
    values.push_back(RoundToSignificant(from + i * step, 12));
  }
  return values;
}

namespace {

// Result figures: 9 significant digits.
std::string Format(double x) { return FormatSignificant(x, kCsvDigits); }

// A sweep value exactly as parsed back (shortest round-trip text).
std::string ValueText(double x) { return FormatShortest(x); }

// The sweep key must name a case key (or an entry of [[track.sleeper_override]]).
void RequireKnownKey(const std::string& key) {
  const std::string base = key.substr(0, key.find('['));
  const Schema<Case>& schema = CaseSchema();
  if (schema.Find(base) || schema.IsTableArray(base)) return;
  std::vector<std::string> keys;
  for (const auto& field : schema.fields()) keys.push_back(field.key);
  const std::string hint = ClosestKey(base, keys);
  throw InputError("--range", key,
                   "unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
}

// One value of a sweep: its case (when the value gives a valid one) and its outcome.
struct SweepRow {
  double value = 0.0;
  std::optional<Case> input;
  bool ok = false;
  bool not_run = false;  // the sweep was interrupted before or during this value's run
  std::string error;
  RunSummary summary;
};

const char* StatusOf(const SweepRow& r) { return r.ok ? "ok" : r.not_run ? "not run" : "failed"; }

// Every value's case, read and validated up front (cheap): a value that cannot run is a failed
// row, and a sweep where no value can run (a bad --set, say) fails at once.
std::vector<SweepRow> SweepCases(const SweepOptions& options, const std::string& key,
                                 const std::vector<double>& values) {
  const toml::table base = ReadTomlFile(options.case_file);
  auto make_case = [&](double value) {
    std::vector<std::string> overrides = options.overrides;
    overrides.push_back(key + "=" + ValueText(value));
    try {
      return CaseFromToml(base, options.case_file, overrides);
    } catch (const InputError& e) {
      // A problem with the swept value itself is the range's, not a --set's.
      const bool swept = e.where() == key || e.where().rfind(key + "[", 0) == 0 ||
                         e.where().rfind(key + ".", 0) == 0;
      if (e.source() == "--set" && swept) throw InputError("--range", e.where(), e.reason());
      throw;
    }
  };
  std::vector<SweepRow> rows(values.size());
  std::optional<InputError> first_error;
  size_t valid = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    rows[i].value = values[i];
    try {
      rows[i].input = make_case(values[i]);
      ++valid;
    } catch (const InputError& e) {
      rows[i].error = e.what();
      if (!first_error) first_error = e;
    }
  }
  if (valid == 0) throw *first_error;
  return rows;
}

// The threads a sweep of `rows` values runs on (--threads, 0 = every core).
int SweepThreads(int requested, size_t rows) {
  int threads = requested;
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min<int>(threads, static_cast<int>(rows)));
}

// The memory guard of a sweep: `threads` runs at once, each holding its case's histories.
void CheckSweepMemory(const std::vector<SweepRow>& rows, int threads) {
  double per_run = 0;
  for (const SweepRow& r : rows)
    if (r.input) per_run = std::max(per_run, EstimateMemoryBytes(*r.input));
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  const double physical = pages > 0 && page_size > 0 ? static_cast<double>(pages) * page_size : 0;
  const double limit = physical > 0 ? std::min(8e9, 0.75 * physical) : 8e9;
  if (per_run * threads <= limit) return;
  throw InputError("--threads", std::to_string(threads),
                   "the sweep would need about " + Gigabytes(per_run * threads) + " of memory (" +
                       std::to_string(threads) + " concurrent runs of " + Gigabytes(per_run) +
                       "; limit " + Gigabytes(limit) + "); pass fewer --threads or a smaller case");
}

// Runs the rows with a case on `threads` threads, logging each outcome.
void RunSweepRows(const std::string& key, int threads, std::vector<SweepRow>* rows) {
  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  auto worker = [&]() {
    for (size_t i = next++; i < rows->size(); i = next++) {
      SweepRow& row = (*rows)[i];
      if (!row.input) {
        // Failed its validation: keeps that error.
      } else if (InterruptRequested()) {
        row.not_run = true;
        row.error = "not run: the sweep was interrupted";
      } else {
        try {
          Simulation simulation(*row.input);
          row.summary = simulation.Run().summary;
          row.ok = true;
        } catch (const Interrupted&) {
          row.not_run = true;
          row.error = "not run: the sweep was interrupted during this value's run";
        } catch (const std::exception& e) {
          row.error = e.what();
        }
      }
      std::lock_guard<std::mutex> lock(log_mutex);
      std::cerr << "sweep: " << key << " = " << ValueText(row.value) << ": "
                << (row.ok        ? "ok"
                    : row.not_run ? row.error
                                  : "failed: " + row.error)
                << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
}

// sweep.csv: one row per value, the summary's figures or the error.
std::string SweepCsv(const std::string& key, const std::vector<std::string>& mass_names,
                     const std::vector<SweepRow>& rows) {
  std::string csv = key +
                    ",status,peak_contact_force_N,peak_time_s,impact_force_ratio,"
                    "static_wheel_load_N,impacts,first_impact_time_s,first_impact_peak_N,"
                    "contact_loss_intervals,contact_loss_total_s";
  for (const std::string& n : mass_names) csv += "," + n + "_accel_g";
  csv += ",wall_time_s,error\n";
  // One field after a comma (appended in place: GCC 12 warns falsely on "," + string&&).
  auto field = [&csv](const std::string& text) {
    csv += ',';
    csv += text;
  };
  for (const SweepRow& r : rows) {
    csv += ValueText(r.value) + "," + StatusOf(r);
    if (r.ok) {
      const RunSummary& s = r.summary;
      double loss = 0.0;
      for (const auto& l : s.contact_loss) loss += l.end_s - l.start_s;
      const double first_time = s.impacts.empty() ? NAN : s.impacts[0].time_s;
      const double first_peak = s.impacts.empty() ? NAN : s.impacts[0].peak_force_N;
      for (double x : {s.peak_force, s.peak_time, s.peak_force / s.static_state.wheel_load,
                       s.static_state.wheel_load, static_cast<double>(s.impacts.size()), first_time,
                       first_peak, static_cast<double>(s.contact_loss.size()), loss})
        field(std::isfinite(x) ? Format(x) : std::string());
      for (const MassPeak& m : s.accelerations) field(Format(m.max_abs_accel / 9.81));
      field(Format(s.wall_time));
      csv += ",\n";
    } else {
      for (int k = 0; k < 9 + static_cast<int>(mass_names.size()) + 1; ++k) csv += ",";
      field(CsvSafeField(r.error, ",\n"));
      csv += '\n';
    }
  }
  return csv;
}

// sweep.json: the key, the case file and per value its status and summary (or error).
nlohmann::json SweepJson(const std::string& key, const std::string& case_file,
                         const std::vector<SweepRow>& rows) {
  nlohmann::json json_rows = nlohmann::json::array();
  for (const SweepRow& r : rows) {
    nlohmann::json json = {{"value", r.value}, {"status", StatusOf(r)}};
    if (r.ok)
      json["summary"] = SummaryJson(*r.input, r.summary);
    else
      json["error"] = r.error;
    json_rows.push_back(std::move(json));
  }
  bool interrupted = false;
  for (const SweepRow& r : rows) interrupted = interrupted || r.not_run;
  return {{"key", key},
          {"case", case_file},
          {"interrupted", interrupted},
          {"rows", std::move(json_rows)}};
}

}  // namespace

int RunSweep(const SweepOptions& options) {
  std::string key;
  const std::vector<double> values = ParseRange(options.range, &key);
  RequireKnownKey(key);
  std::vector<SweepRow> rows = SweepCases(options, key, values);
  const Case* first = nullptr;
  for (const SweepRow& r : rows)
    if (!first && r.input) first = &*r.input;
  const fs::path out =
      options.out.empty() ? fs::path("runs") / (first->name + "-sweep") : fs::path(options.out);
  const int threads = SweepThreads(options.threads, rows.size());
  CheckSweepMemory(rows, threads);
  StagedDirectory staged(out, {options.overwrite, options.force_delete, "sweep"});
  RunSweepRows(key, threads, &rows);
  WriteText(staged.path() / "sweep.csv", SweepCsv(key, first->vehicle.names, rows));
  WriteText(staged.path() / "sweep.json", ToJson(SweepJson(key, options.case_file, rows)));
  staged.Commit();
  size_t failed = 0, not_run = 0;
  for (const SweepRow& r : rows) {
    failed += !r.ok && !r.not_run;
    not_run += r.not_run;
  }
  std::cout << "sweep of " << key << ": " << values.size() << " values, " << failed << " failed, "
            << threads << " threads\nresults: " << staged.target().string()
            << "/ (sweep.csv, sweep.json)\n";
  // docs/user-guide.md, "Exit codes": an interrupted sweep keeps the values that finished and
  // marks the others "not run" (sweep.json: interrupted = true).
  if (not_run > 0 || InterruptRequested()) {
    std::cerr << "wheeltrack: interrupted; " << values.size() - not_run << " of " << values.size()
              << " values finished, kept in " << staged.target().string()
              << "/ (the others are marked 'not run')\n";
    return 130;
  }
  return failed == values.size() ? 4 : 0;
}

}  // namespace wt
