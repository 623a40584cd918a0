// The report of a hammer folder: summary.json (inputs, processing, solver, record tail), the
// records of hammer.csv (whole record min/max decimated, and the pulse window at full
// resolution) and the H1 receptance of frf.csv with the force spectrum's level.
#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "report/folder_data.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

// The pulse window: from t = 0 over this many pulse durations, and at least kMinPulseWindow.
constexpr double kPulseWindowInPulses = 4.0;
constexpr double kMinPulseWindow = 5e-3;  // s

// The column `<id>.<part>` of frf.csv.
const CsvColumn& HammerFrfColumn(const CsvTable& table, const std::string& id,
                                 const std::string& part) {
  const CsvColumn* column = table.Find(id + "." + part);
  if (!column)
    throw InputError(table.file.string(), id + "." + part,
                     "no such column (summary.json lists the response " + id + ")");
  return *column;
}

Json Records(const fs::path& file, const Json& summary, const ReportOptions& options) {
  const CsvTable table = ReadCsvTable(file);
  if (!IsTimeTable(table) || !table.Find("force"))
    throw InputError(file.string(), "header", "expected time [s],force [N],...");
  Json records = Json::object();
  records["whole"] =
      SeriesGroup(table, 0, table.rows, options.buckets, kTimeDigits, AllChannels(table));
  const double pulse_s = JsonNumberOr(JsonMember(JsonMember(summary, "inputs"), "pulse_s"), NAN);
  const double end =
      std::max(kPulseWindowInPulses * (std::isfinite(pulse_s) ? pulse_s : 0.0), kMinPulseWindow);
  const std::vector<double>& time = table.columns[0].values;
  const auto last = static_cast<size_t>(
      std::upper_bound(time.begin(), time.end(), time.front() + end) - time.begin());
  records["pulse_window"] = SeriesGroup(table, 0, std::max<size_t>(last, 1), options.buckets,
                                        kWindowDigits, AllChannels(table));
  records["pulse_window"]["to"] = time.front() + end;
  return records;
}

}  // namespace

Json HammerData(const fs::path& folder, const ReportOptions& options) {
  const Json summary = ReadJsonFile(folder / "summary.json");
  Json data = Json::object();
  data["format"] = 1;
  data["header"] = Header(folder, FolderKind::kHammer, folder / "summary.json", options);
  data["summary"] = summary;
  if (fs::exists(folder / "case.resolved.toml"))
    data["parameters"] = CaseParameters(folder / "case.resolved.toml");
  if (fs::exists(folder / "hammer.csv"))
    data["records"] = Records(folder / "hammer.csv", summary, options);

  const CsvTable frf = ReadCsvTable(folder / "frf.csv");
  if (frf.columns.empty() || frf.columns[0].name != "frequency")
    throw InputError((folder / "frf.csv").string(), "header",
                     "the first column must be frequency [Hz]");
  Json responses = Json::array();
  for (const Json& id : JsonItems(JsonMember(JsonMember(summary, "inputs"), "respond"))) {
    const std::string name = JsonStringOr(id, "");
    const CsvColumn& magnitude = HammerFrfColumn(frf, name, "magnitude");
    Json response = Json::object();
    response["id"] = name;
    response["unit"] = magnitude.unit;
    response["magnitude"] = NumberArray(magnitude.values, kValueDigits);
    response["phase_deg"] = NumberArray(HammerFrfColumn(frf, name, "phase").values, kValueDigits);
    responses.push_back(std::move(response));
  }
  data["frequency_hz"] = NumberArray(frf.columns[0].values, kValueDigits);
  data["responses"] = std::move(responses);
  if (const CsvColumn* level = frf.Find("force.level"))
    data["force_level_db"] = NumberArray(level->values, kValueDigits);
  return data;
}

}  // namespace wt::report
