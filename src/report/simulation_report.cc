// The report of a simulate folder: summary.json, the case, every time history, the impact
// windows at full resolution, the load distribution q(x) and the wheel profile.
#include <algorithm>
#include <cmath>
#include <map>

#include "report/decimate.h"
#include "report/folder_data.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxWindows = 8;                            // impact windows at full resolution
constexpr double kWindowBefore = 4e-3, kWindowAfter = 6e-3;  // s around an impact
constexpr double kLossMargin = 1e-3;  // s before a contact loss that ends the impact

// The nearest row of a sorted column to `t`.
size_t NearestRow(const std::vector<double>& x, double t) {
  if (x.empty()) return 0;
  const size_t i = static_cast<size_t>(std::lower_bound(x.begin(), x.end(), t) - x.begin());
  if (i == 0) return 0;
  if (i >= x.size()) return x.size() - 1;
  return (t - x[i - 1] <= x[i] - t) ? i - 1 : i;
}

// The q columns ("q_at_<offset>mm") of the load distribution and their offsets in m.
void LoadColumns(const CsvTable& table, std::vector<size_t>* q_columns,
                 std::vector<double>* offsets) {
  for (size_t k = 1; k < table.columns.size(); ++k) {
    const std::string& name = table.columns[k].name;
    if (name.rfind("q_at_", 0) != 0) continue;
    std::string number = name.substr(5);
    if (number.size() > 2 && number.compare(number.size() - 2, 2, "mm") == 0)
      number.resize(number.size() - 2);
    try {
      offsets->push_back(std::stod(number) / 1000);
      q_columns->push_back(k);
    } catch (...) {
    }
  }
}

// q(x) at t = 0 and at the row nearest each impact.
Json LoadDistribution(const CsvTable& table, const std::string& label, const Json& summary) {
  Json out = Json::object();
  out["file"] = label;
  out["rows"] = table.rows;
  const CsvColumn* position = table.Find("wheel_position");
  std::vector<size_t> q_columns;
  std::vector<double> offsets;
  LoadColumns(table, &q_columns, &offsets);
  out["offsets"] = NumberArray(offsets, kValueDigits);
  Json snapshots = Json::array();
  const std::vector<double>& time = table.columns[0].values;
  auto snapshot = [&](const std::string& label, const std::string& kind, size_t row,
                      double event_time) {
    Json s = Json::object();
    s["label"] = label;
    s["kind"] = kind;
    s["time"] = time[row];
    s["event_time"] = event_time;
    s["wheel_position"] = position ? position->values[row] : NAN;
    std::vector<double> q;
    for (size_t k : q_columns) q.push_back(table.columns[k].values[row]);
    s["q"] = NumberArray(q, kValueDigits);
    snapshots.push_back(std::move(s));
  };
  if (table.rows > 0) {
    snapshot("static (t = 0)", "static", 0, time[0]);
    int index = 0;
    for (const Json& impact : JsonItems(JsonMember(summary, "impacts"))) {
      ++index;
      const double t = JsonNumberOr(JsonMember(impact, "time_s"), NAN);
      if (!std::isfinite(t)) continue;
      snapshot("impact " + std::to_string(index), "impact", NearestRow(time, t), t);
    }
  }
  out["snapshots"] = std::move(snapshots);
  return out;
}

// The defect: where the exact radius is below the nominal one (null when nowhere).
Json Defect(const std::vector<double>& theta, const std::vector<double>& exact, double nominal) {
  double from = NAN, to = NAN;
  for (size_t i = 0; i < exact.size(); ++i) {
    if (exact[i] < nominal - 1e-9) {
      if (std::isnan(from)) from = theta[i];
      to = theta[i];
    }
  }
  if (!std::isfinite(from)) return nullptr;
  Json flat = Json::object();
  flat["from"] = from;
  flat["to"] = to;
  return flat;
}

// The exact and Fourier radii as deviations from the nominal radius, and the defect.
Json WheelProfile(const fs::path& file, double nominal) {
  const CsvTable table = ReadCsvTable(file);
  Json out = Json::object();
  out["file"] = file.filename().string();
  if (table.columns.size() < 2 || table.rows == 0) return out;
  const CsvColumn* exact = table.Find("exact_radius");
  const CsvColumn* fourier = table.Find("fourier_radius");
  if (!std::isfinite(nominal) && exact)
    nominal = *std::max_element(exact->values.begin(), exact->values.end());
  out["nominal_radius"] = nominal;
  out["theta"] = NumberArray(table.columns[0].values, kTimeDigits);
  Json channels = Json::array();
  for (const CsvColumn* c : {exact, fourier}) {
    if (!c) continue;
    std::vector<double> deviation;
    for (double r : c->values) deviation.push_back(r - nominal);
    Json ch = Json::object();
    ch["name"] = c->name;
    ch["unit"] = c->unit;
    ch["min"] = *std::min_element(c->values.begin(), c->values.end());
    ch["max"] = *std::max_element(c->values.begin(), c->values.end());
    ch["deviation"] = NumberArray(deviation, kValueDigits);
    channels.push_back(std::move(ch));
  }
  out["channels"] = std::move(channels);
  if (exact) {
    Json defect = Defect(table.columns[0].values, exact->values, nominal);
    if (!defect.is_null()) out["defect"] = std::move(defect);
  }
  return out;
}

// Around one impact, the contact and the vehicle accelerations at full resolution.
Json ImpactWindow(const Json& summary, const Json& impact, int index,
                  const std::map<std::string, CsvTable>& tables, const ReportOptions& options) {
  const double t = JsonNumberOr(JsonMember(impact, "time_s"), NAN);
  double from = t - kWindowBefore, to = t + kWindowAfter;
  for (const Json& loss : JsonItems(JsonMember(summary, "contact_loss"))) {
    const double start = JsonNumberOr(JsonMember(loss, "start_s"), NAN);
    const double end = JsonNumberOr(JsonMember(loss, "end_s"), NAN);
    if (end <= t && end >= from && start - kLossMargin < from) from = start - kLossMargin;
  }
  Json window = Json::object();
  window["index"] = index;
  window["time"] = t;
  window["peak_force_N"] = JsonMember(impact, "peak_force_N");
  window["from"] = from;
  window["to"] = to;
  Json groups = Json::object();
  for (const auto& [stem, columns_of] :
       std::vector<std::pair<std::string, std::string>>{{"contact", ""}, {"vehicle", "_accel"}}) {
    const auto found = tables.find(stem);
    if (found == tables.end()) continue;
    const CsvTable& table = found->second;
    std::vector<size_t> columns;
    for (size_t k = 1; k < table.columns.size(); ++k) {
      const std::string& name = table.columns[k].name;
      if (columns_of.empty() ||
          (name.size() > columns_of.size() &&
           name.compare(name.size() - columns_of.size(), columns_of.size(), columns_of) == 0))
        columns.push_back(k);
    }
    size_t first, last;
    IndexRange(table.columns[0].values, from, to, &first, &last);
    if (last - first < 2) continue;
    groups[stem] = SeriesGroup(table, first, last, options.buckets, kWindowDigits, columns);
  }
  window["files"] = std::move(groups);
  return window;
}

}  // namespace

Json SimulationData(const fs::path& folder, const ReportOptions& options) {
  const Json summary = ReadJsonFile(folder / "summary.json");
  Json data = Json::object();
  data["format"] = 1;
  data["header"] = Header(folder, FolderKind::kSimulation, folder / "summary.json", options);
  data["summary"] = summary;
  double nominal_radius = NAN;
  if (fs::exists(folder / "case.resolved.toml")) {
    Json parameters = CaseParameters(folder / "case.resolved.toml");
    for (const Json& f : parameters["fields"])
      if (JsonStringOr(JsonMember(f, "key"), "") == "wheel.radius")
        nominal_radius = JsonNumberOr(JsonMember(f, "value"), NAN);
    data["parameters"] = std::move(parameters);
  }
  // Time histories: every CSV with a time column but the load distribution (or channels.h5's
  // groups, in a folder without the channel CSVs).
  ChannelTables channels = ReadChannelTables(folder);
  Json files = Json::object();
  const std::map<std::string, CsvTable>& tables = channels.time_tables;
  for (const auto& [stem, table] : tables) {
    files[stem] =
        SeriesGroup(table, 0, table.rows, options.buckets, kTimeDigits, AllChannels(table));
    files[stem]["file"] = channels.labels[stem];
  }
  data["files"] = std::move(files);
  Json windows = Json::array();
  int index = 0;
  for (const Json& impact : JsonItems(JsonMember(summary, "impacts"))) {
    if (static_cast<size_t>(index) >= kMaxWindows) break;
    ++index;
    if (!std::isfinite(JsonNumberOr(JsonMember(impact, "time_s"), NAN))) continue;
    windows.push_back(ImpactWindow(summary, impact, index, tables, options));
  }
  data["windows"] = std::move(windows);
  if (channels.load_distribution)
    data["load_distribution"] =
        LoadDistribution(*channels.load_distribution, channels.load_distribution_label, summary);
  if (fs::exists(folder / "wheel_profile.csv"))
    data["wheel_profile"] = WheelProfile(folder / "wheel_profile.csv", nominal_radius);
  return data;
}

}  // namespace wt::report
