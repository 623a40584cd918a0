// The parts of a report's data document common to every folder kind (report.h): reading the
// folder's JSON and CSV files, the header, the case parameters with their units, and the
// min/max-decimated time histories. The kinds themselves are in simulation_report.cc,
// sweep_report.cc and calibration_report.cc.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/json.h"
#include "report/csv_table.h"
#include "report/report.h"

namespace wt::report {

inline constexpr int kValueDigits = 6;   // displayed values: 6 significant digits
inline constexpr int kTimeDigits = 7;    // abscissae of whole runs
inline constexpr int kWindowDigits = 9;  // abscissae of the impact windows (full resolution)
inline constexpr int kExactDigits = 0;   // no rounding (the shortest text that reads back)

// The data document of each folder kind.
Json SimulationData(const std::filesystem::path& folder, const ReportOptions& options);
Json SweepData(const std::filesystem::path& folder, const ReportOptions& options);
Json CalibrationData(const std::filesystem::path& folder, const ReportOptions& options);
Json ReceptanceData(const std::filesystem::path& folder, const ReportOptions& options);
Json HammerData(const std::filesystem::path& folder, const ReportOptions& options);

// Throws InputError naming the file when it cannot be read or is not JSON.
Json ReadJsonFile(const std::filesystem::path& path);

// An array of `values` rounded to `digits` significant digits (kExactDigits: unrounded);
// non-finite values are written as null.
Json NumberArray(const std::vector<double>& values, int digits);

// Generator, run folder and timestamps, common to every kind; `marker` is the file whose
// modification time is the run's.
Json Header(const std::filesystem::path& folder, FolderKind kind,
            const std::filesystem::path& marker, const ReportOptions& options);

// Every key of the case schema with its value in `file` (case.resolved.toml or
// case.fitted.toml), unit and meaning; arrays of tables follow with their entries.
Json CaseParameters(const std::filesystem::path& file);

// The unit and meaning of a case key ("track.support.ballast_stiffness[0]" is the list's), or
// of a calibration sensor parameter ("s8.offset": s, "s8.gain": -).
std::pair<std::string, std::string> KeyUnit(const std::string& key);

// One file's traces over rows [first, last), min/max decimated; each channel with its exact
// minimum and maximum (and their abscissae) over the same rows.
Json SeriesGroup(const CsvTable& table, size_t first, size_t last, size_t buckets, int x_digits,
                 const std::vector<size_t>& columns);

// Every column but the first (the abscissa).
std::vector<size_t> AllChannels(const CsvTable& table);
// A table of at least one row whose first column is "time".
bool IsTimeTable(const CsvTable& table);
// The folder's .csv files, sorted by name.
std::vector<std::filesystem::path> CsvFiles(const std::filesystem::path& folder);

// The channels of a simulate folder: its channel CSVs, or, in a folder written with
// output.format = "hdf5" (channels.h5 and none of rail.csv, track.csv, vehicle.csv,
// contact.csv), the groups of channels.h5 as tables of the same columns.
struct ChannelTables {
  std::map<std::string, CsvTable> time_tables;  // by stem ("rail"), load_distribution aside
  std::map<std::string, std::string> labels;    // by stem: "rail.csv" or "channels.h5 /rail"
  std::optional<CsvTable> load_distribution;
  std::string load_distribution_label;
};
ChannelTables ReadChannelTables(const std::filesystem::path& folder);

}  // namespace wt::report
