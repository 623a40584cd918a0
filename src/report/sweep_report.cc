// The report of a sweep folder: sweep.json's rows as one column per metric against the swept
// value.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "report/folder_data.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

// A value of each row's summary shown against the swept value.
struct Metric {
  std::string id, label, short_label, unit;
  std::function<double(const Json&)> get;
};

// summary[first][second]..., or NaN when missing or not a number.
double NumberAt(const Json& summary, std::initializer_list<std::string_view> path) {
  const Json* value = &summary;
  for (std::string_view key : path) value = &JsonMember(*value, key);
  return JsonNumberOr(*value, NAN);
}

// The member `key` of the first element of summary[list], or NaN.
double FirstOf(const Json& summary, std::string_view list, std::string_view key) {
  const Json& items = JsonItems(JsonMember(summary, list));
  return items.empty() ? NAN : JsonNumberOr(JsonMember(items[0], key), NAN);
}

double Count(const Json& summary, std::string_view list) {
  return static_cast<double>(JsonItems(JsonMember(summary, list)).size());
}

// The metrics of every sweep, before the per-mass accelerations.
std::vector<Metric> FixedMetrics() {
  return {
      {"peak_contact_force", "Peak contact force", "peak force", "N",
       [](const Json& s) {
         return NumberAt(s, {"peak", "contact_force_N"});
       }},
      {"impact_force_ratio", "Impact force ratio (peak / static)", "peak / static", "-",
       [](const Json& s) {
         return NumberAt(s, {"peak", "impact_force_ratio"});
       }},
      {"peak_time", "Time of the peak force", "peak time", "s",
       [](const Json& s) {
         return NumberAt(s, {"peak", "time_s"});
       }},
      {"first_impact_time", "Time of the first impact", "1st impact time", "s",
       [](const Json& s) { return FirstOf(s, "impacts", "time_s"); }},
      {"first_impact_peak", "Peak force of the first impact", "1st impact force", "N",
       [](const Json& s) { return FirstOf(s, "impacts", "peak_force_N"); }},
      {"impacts", "Number of impacts", "impacts", "-",
       [](const Json& s) { return Count(s, "impacts"); }},
      {"contact_loss_intervals", "Contact-loss intervals", "loss intervals", "-",
       [](const Json& s) { return Count(s, "contact_loss"); }},
      {"contact_loss_total", "Total contact-loss time", "contact loss", "s",
       [](const Json& s) {
         double total = 0;
         for (const Json& l : JsonItems(JsonMember(s, "contact_loss")))
           total +=
               JsonNumberOr(JsonMember(l, "end_s"), 0) - JsonNumberOr(JsonMember(l, "start_s"), 0);
         return total;
       }},
      {"static_wheel_load", "Static wheel load", "static load", "N",
       [](const Json& s) {
         return NumberAt(s, {"static", "wheel_load_N"});
       }},
  };
}

bool RowOk(const Json& row) { return JsonStringOr(JsonMember(row, "status"), "") == "ok"; }

// Masses by decreasing acceleration (bottom up in a vehicle), from the first row that ran.
std::vector<std::string> MassesByAcceleration(const Json& rows) {
  std::vector<std::pair<double, std::string>> masses;
  for (const Json& row : JsonItems(rows)) {
    if (!RowOk(row)) continue;
    const Json& accel = JsonMember(JsonMember(row, "summary"), "accel_g");
    if (accel.is_object())
      for (const auto& [name, value] : accel.items())
        masses.emplace_back(-JsonNumberOr(value, 0), name);
    break;
  }
  std::sort(masses.begin(), masses.end());
  std::vector<std::string> names;
  for (const auto& [negative, name] : masses) names.push_back(name);
  return names;
}

// Each metric's column over the rows (NaN where a row failed).
Json MetricColumns(const std::vector<Metric>& metrics, const Json& rows) {
  Json list = Json::array();
  for (const Metric& m : metrics) {
    std::vector<double> column;
    for (const Json& row : JsonItems(rows))
      column.push_back(RowOk(row) ? m.get(JsonMember(row, "summary")) : NAN);
    Json metric = Json::object();
    metric["id"] = m.id;
    metric["label"] = m.label;
    metric["short"] = m.short_label;
    metric["unit"] = m.unit;
    metric["values"] = NumberArray(column, kExactDigits);
    list.push_back(std::move(metric));
  }
  return list;
}

// The design of a study (sweep.json of a study: keys, kind) and its Sobol indices: per key its
// unit and its value at each row (a number, or the text of a word value such as a solver).
void StudyDesignData(const Json& sweep, const Json& rows, Json* data) {
  Json keys = JsonMember(sweep, "keys");
  if (!keys.is_array() || keys.empty()) keys = Json::array({JsonMember(sweep, "key")});
  Json key_values = Json::array(), key_units = Json::array();
  for (const Json& key : keys) {
    const std::string name = JsonStringOr(key, "");
    key_units.push_back(KeyUnit(name).first);
    Json column = Json::array();
    for (const Json& row : JsonItems(rows)) {
      const Json& text = JsonMember(JsonMember(row, "values"), name);
      if (!text.is_string()) {
        column.push_back(JsonMember(row, "value"));  // a one-key sweep.json of version 0.1
        continue;
      }
      char* end = nullptr;
      const std::string& t = text.get_ref<const std::string&>();
      const double x = std::strtod(t.c_str(), &end);
      if (end && *end == '\0' && !t.empty())
        column.push_back(x);
      else
        column.push_back(t);
    }
    key_values.push_back(std::move(column));
  }
  (*data)["keys"] = std::move(keys);
  (*data)["key_units"] = std::move(key_units);
  (*data)["key_values"] = std::move(key_values);
  (*data)["kind"] = JsonStringOr(JsonMember(sweep, "kind"), "grid");
  (*data)["sensitivity"] = JsonMember(sweep, "sensitivity");
}

}  // namespace

Json SweepData(const fs::path& folder, const ReportOptions& options) {
  const Json sweep = ReadJsonFile(folder / "sweep.json");
  const Json& rows = JsonMember(sweep, "rows");
  Json data = Json::object();
  data["format"] = 1;
  data["header"] = Header(folder, FolderKind::kSweep, folder / "sweep.json", options);
  const std::string key = JsonStringOr(JsonMember(sweep, "key"), "");
  const auto [unit, doc] = KeyUnit(key);
  data["key"] = key;
  data["key_unit"] = unit;
  data["key_doc"] = doc;
  data["case"] = JsonMember(sweep, "case");
  const std::vector<std::string> masses = MassesByAcceleration(rows);
  std::vector<Metric> metrics = FixedMetrics();
  for (const std::string& mass : masses) {
    std::string pretty = mass;
    std::replace(pretty.begin(), pretty.end(), '_', ' ');
    metrics.push_back({"accel_" + mass, "Max |acceleration| of the " + pretty, pretty + " max |a|",
                       "g", [mass](const Json& s) {
                         return NumberAt(s, {"accel_g", mass});
                       }});
  }
  metrics.push_back({"wall_time", "Wall time", "wall time", "s",
                     [](const Json& s) { return NumberAt(s, {"wall_time_s"}); }});
  Json values = Json::array(), status = Json::array(), errors = Json::array();
  for (const Json& row : JsonItems(rows)) {
    values.push_back(JsonMember(row, "value"));
    status.push_back(JsonMember(row, "status"));
    errors.push_back(JsonMember(row, "error"));
  }
  data["values"] = std::move(values);
  data["status"] = std::move(status);
  data["errors"] = std::move(errors);
  data["metrics"] = MetricColumns(metrics, rows);
  data["masses"] = masses;
  StudyDesignData(sweep, rows, &data);
  return data;
}

}  // namespace wt::report
