#include "report/report.h"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <span>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "base/errors.h"
#include "model/case_io.h"
#include "report/assets.h"
#include "report/csv_table.h"
#include "report/decimate.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

constexpr int kValueDigits = 6;    // displayed values: 6 significant digits
constexpr int kTimeDigits = 7;     // abscissae of whole runs
constexpr int kWindowDigits = 9;   // abscissae of the impact windows (full resolution)
constexpr size_t kMaxWindows = 8;  // impact windows at full resolution
constexpr double kWindowBefore = 4e-3, kWindowAfter = 6e-3;  // s around an impact

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Json ReadJsonFile(const fs::path& path) {
  const std::string text = ReadText(path);
  try {
    return Json::Parse(text);
  } catch (const std::runtime_error& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

std::string FormatUtc(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buffer;
}

std::string ModifiedAt(const fs::path& path) {
  std::error_code ec;
  const auto time = fs::last_write_time(path, ec);
  if (ec) return "";
  return FormatUtc(std::chrono::time_point_cast<std::chrono::system_clock::duration>(
      std::chrono::file_clock::to_sys(time)));
}

// Generator, run folder and timestamps, common to every kind.
Json Header(const fs::path& folder, FolderKind kind, const fs::path& marker,
            const ReportOptions& options) {
  Json header = Json::Object();
  header.Set("kind", KindName(kind));
  std::error_code ec;
  fs::path absolute = fs::absolute(folder, ec).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();
  header.Set("folder", absolute.string());
  header.Set("folder_name", absolute.filename().string());
  header.Set("run_at", ModifiedAt(marker));
  header.Set("generated_at", options.generated_at.empty()
                                 ? FormatUtc(std::chrono::system_clock::now())
                                 : options.generated_at);
  header.Set("wheeltrack_version", WHEELTRACK_VERSION);
  header.Set("uplot_version", std::string(EmbeddedAssets().uplot_version.substr(
                                  0, EmbeddedAssets().uplot_version.find_first_of("\r\n"))));
  header.Set("buckets", options.buckets);
  return header;
}

// ---- case parameters -------------------------------------------------------------------------

Json TomlToJson(const toml::node& node) {
  if (const auto* v = node.as_floating_point()) return Json(v->get());
  if (const auto* v = node.as_integer()) return Json(static_cast<double>(v->get()));
  if (const auto* v = node.as_boolean()) return Json(v->get());
  if (const auto* v = node.as_string()) return Json(v->get());
  if (const auto* a = node.as_array()) {
    Json array = Json::Array();
    for (const toml::node& item : *a) array.push_back(TomlToJson(item));
    return array;
  }
  if (const auto* t = node.as_table()) {
    Json object = Json::Object();
    for (const auto& [key, value] : *t) object.Set(std::string(key.str()), TomlToJson(value));
    return object;
  }
  return Json();
}

std::string Trim(std::string text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '`')) text.erase(text.begin());
  while (!text.empty() && (text.back() == ' ' || text.back() == '`')) text.pop_back();
  return text;
}

// key -> {unit, doc} of the entries of an array of tables, from its reference listing
// ("| `key` | kind | unit | default | range | meaning |").
std::map<std::string, std::pair<std::string, std::string>> SubSchemaUnits(
    const std::string& reference) {
  std::map<std::string, std::pair<std::string, std::string>> units;
  std::istringstream in(reference);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(line.substr(1));
    while (std::getline(row, cell, '|')) cells.push_back(Trim(cell));
    if (cells.size() >= 6) units[cells[0]] = {cells[2], cells[5]};
  }
  return units;
}

// Every key of the case schema with its value in `file` (case.resolved.toml or
// case.fitted.toml), unit and meaning; arrays of tables follow with their entries.
Json CaseParameters(const fs::path& file) {
  Json out = Json::Object();
  out.Set("file", file.filename().string());
  toml::table doc;
  try {
    doc = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string(), "",
                     std::string("cannot read: ") + std::string(e.description()));
  }
  const Schema<Case>& schema = CaseSchema();
  Json fields = Json::Array();
  for (const auto& field : schema.fields()) {
    const toml::node_view<const toml::node> node = std::as_const(doc).at_path(field.key);
    Json entry = Json::Object();
    entry.Set("key", field.key);
    const size_t dot = field.key.rfind('.');
    entry.Set("section", dot == std::string::npos ? std::string() : field.key.substr(0, dot));
    entry.Set("value", node ? TomlToJson(*node.node()) : Json());
    entry.Set("unit", field.unit);
    entry.Set("kind", field.kind);
    entry.Set("doc", field.doc);
    fields.push_back(std::move(entry));
  }
  out.Set("fields", std::move(fields));
  Json arrays = Json::Array();
  for (const auto& table_array : schema.table_arrays()) {
    const auto node = std::as_const(doc).at_path(table_array.key);
    const toml::array* entries = node ? node.as_array() : nullptr;
    if (!entries || entries->empty()) continue;
    const auto units = SubSchemaUnits(table_array.reference());
    Json list = Json::Array();
    for (const toml::node& entry : *entries) {
      const toml::table* table = entry.as_table();
      if (!table) continue;
      Json values = Json::Array();
      for (const auto& [key, value] : *table) {
        const std::string name(key.str());
        const auto found = units.find(name);
        Json item = Json::Object();
        item.Set("key", name);
        item.Set("value", TomlToJson(value));
        item.Set("unit", found == units.end() ? std::string() : found->second.first);
        item.Set("doc", found == units.end() ? std::string() : found->second.second);
        values.push_back(std::move(item));
      }
      list.push_back(std::move(values));
    }
    Json array = Json::Object();
    array.Set("key", table_array.key);
    array.Set("doc", table_array.doc);
    array.Set("entries", std::move(list));
    arrays.push_back(std::move(array));
  }
  out.Set("table_arrays", std::move(arrays));
  return out;
}

// The unit and meaning of a case key ("track.support.ballast_stiffness[0]" is the list's), or of
// a calibration sensor parameter ("s8.offset": s, "s8.gain": -).
std::pair<std::string, std::string> KeyUnit(const std::string& key) {
  const std::string base = key.substr(0, key.find('['));
  if (const auto* field = CaseSchema().Find(base)) return {field->unit, field->doc};
  auto ends_with = [&](const std::string& suffix) {
    return key.size() > suffix.size() &&
           key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".offset"))
    return {"s", "Time offset of the sensor (model time = measured + offset)."};
  if (ends_with(".gain")) return {"-", "Gain of the sensor."};
  return {"", ""};
}

// ---- time histories -------------------------------------------------------------------------

// One file's traces over rows [first, last), min/max decimated; each channel with its exact
// minimum and maximum (and their abscissae) over the same rows.
Json SeriesGroup(const CsvTable& table, size_t first, size_t last, size_t buckets, int x_digits,
                 const std::vector<size_t>& columns) {
  const CsvColumn& xc = table.columns[0];
  const std::span<const double> x(xc.values.data() + first, last - first);
  std::vector<std::span<const double>> ys;
  for (size_t k : columns) ys.emplace_back(table.columns[k].values.data() + first, last - first);
  Decimated d = DecimateMinMax(x, ys, buckets);
  Json group = Json::Object();
  group.Set("file", table.file.filename().string());
  group.Set("rows", last - first);
  group.Set("decimated", d.decimated);
  Json xj = Json::Object();
  xj.Set("name", xc.name);
  xj.Set("unit", xc.unit);
  xj.Set("values", Json::Numbers(std::move(d.x), x_digits));
  group.Set("x", std::move(xj));
  Json channels = Json::Array();
  for (size_t c = 0; c < columns.size(); ++c) {
    const CsvColumn& col = table.columns[columns[c]];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, at_lo = NAN, at_hi = NAN;
    for (size_t i = 0; i < ys[c].size(); ++i) {
      const double v = ys[c][i];
      if (std::isnan(v)) continue;
      if (v < lo) lo = v, at_lo = x[i];
      if (v > hi) hi = v, at_hi = x[i];
    }
    Json ch = Json::Object();
    ch.Set("name", col.name);
    ch.Set("unit", col.unit);
    ch.Set("min", lo);
    ch.Set("max", hi);
    ch.Set("at_min", at_lo);
    ch.Set("at_max", at_hi);
    ch.Set("values", Json::Numbers(std::move(d.y[c]), kValueDigits));
    channels.push_back(std::move(ch));
  }
  group.Set("channels", std::move(channels));
  return group;
}

std::vector<size_t> AllChannels(const CsvTable& table) {
  std::vector<size_t> columns;
  for (size_t k = 1; k < table.columns.size(); ++k) columns.push_back(k);
  return columns;
}

bool IsTimeTable(const CsvTable& table) {
  return table.columns.size() >= 2 && table.columns[0].name == "time" && table.rows >= 1;
}

std::vector<fs::path> CsvFiles(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".csv")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The nearest row of a sorted column to `t`.
size_t NearestRow(const std::vector<double>& x, double t) {
  if (x.empty()) return 0;
  const size_t i = static_cast<size_t>(std::lower_bound(x.begin(), x.end(), t) - x.begin());
  if (i == 0) return 0;
  if (i >= x.size()) return x.size() - 1;
  return (t - x[i - 1] <= x[i] - t) ? i - 1 : i;
}

Json LoadDistribution(const fs::path& file, const Json& summary) {
  const CsvTable table = ReadCsvTable(file);
  Json out = Json::Object();
  out.Set("file", file.filename().string());
  out.Set("rows", table.rows);
  const CsvColumn* position = table.Find("wheel_position");
  std::vector<size_t> q_columns;
  std::vector<double> offsets;
  for (size_t k = 1; k < table.columns.size(); ++k) {
    const std::string& name = table.columns[k].name;
    if (name.rfind("q_at_", 0) != 0) continue;
    // q_at_<offset>mm
    std::string number = name.substr(5);
    if (number.size() > 2 && number.compare(number.size() - 2, 2, "mm") == 0)
      number.resize(number.size() - 2);
    try {
      offsets.push_back(std::stod(number) / 1000);
      q_columns.push_back(k);
    } catch (...) {
    }
  }
  out.Set("offsets", Json::Numbers(offsets, kValueDigits));
  Json snapshots = Json::Array();
  const std::vector<double>& time = table.columns[0].values;
  auto snapshot = [&](const std::string& label, const std::string& kind, size_t row,
                      double event_time) {
    Json s = Json::Object();
    s.Set("label", label);
    s.Set("kind", kind);
    s.Set("time", time[row]);
    s.Set("event_time", event_time);
    s.Set("wheel_position", position ? position->values[row] : NAN);
    std::vector<double> q;
    for (size_t k : q_columns) q.push_back(table.columns[k].values[row]);
    s.Set("q", Json::Numbers(std::move(q), kValueDigits));
    snapshots.push_back(std::move(s));
  };
  if (table.rows > 0) {
    snapshot("static (t = 0)", "static", 0, time[0]);
    int index = 0;
    for (const Json& impact : summary["impacts"].items()) {
      ++index;
      const double t = impact["time_s"].NumberOr(NAN);
      if (!std::isfinite(t)) continue;
      snapshot("impact " + std::to_string(index), "impact", NearestRow(time, t), t);
    }
  }
  out.Set("snapshots", std::move(snapshots));
  return out;
}

Json WheelProfile(const fs::path& file, double nominal) {
  const CsvTable table = ReadCsvTable(file);
  Json out = Json::Object();
  out.Set("file", file.filename().string());
  if (table.columns.size() < 2 || table.rows == 0) return out;
  const CsvColumn* exact = table.Find("exact_radius");
  const CsvColumn* fourier = table.Find("fourier_radius");
  if (!std::isfinite(nominal) && exact)
    nominal = *std::max_element(exact->values.begin(), exact->values.end());
  out.Set("nominal_radius", nominal);
  out.Set("theta", Json::Numbers(table.columns[0].values, kTimeDigits));
  Json channels = Json::Array();
  for (const CsvColumn* c : {exact, fourier}) {
    if (!c) continue;
    std::vector<double> deviation;
    for (double r : c->values) deviation.push_back(r - nominal);
    Json ch = Json::Object();
    ch.Set("name", c->name);
    ch.Set("unit", c->unit);
    ch.Set("min", *std::min_element(c->values.begin(), c->values.end()));
    ch.Set("max", *std::max_element(c->values.begin(), c->values.end()));
    ch.Set("deviation", Json::Numbers(std::move(deviation), kValueDigits));
    channels.push_back(std::move(ch));
  }
  out.Set("channels", std::move(channels));
  // The defect: where the exact radius is below the nominal one.
  if (exact) {
    const std::vector<double>& theta = table.columns[0].values;
    double from = NAN, to = NAN;
    for (size_t i = 0; i < exact->values.size(); ++i) {
      if (exact->values[i] < nominal - 1e-9) {
        if (std::isnan(from)) from = theta[i];
        to = theta[i];
      }
    }
    if (std::isfinite(from)) {
      Json flat = Json::Object();
      flat.Set("from", from);
      flat.Set("to", to);
      out.Set("defect", std::move(flat));
    }
  }
  return out;
}

Json SimulationData(const fs::path& folder, const ReportOptions& options) {
  const Json summary = ReadJsonFile(folder / "summary.json");
  Json data = Json::Object();
  data.Set("format", 1);
  data.Set("header", Header(folder, FolderKind::kSimulation, folder / "summary.json", options));
  data.Set("summary", summary);
  double nominal_radius = NAN;
  if (fs::exists(folder / "case.resolved.toml")) {
    Json parameters = CaseParameters(folder / "case.resolved.toml");
    for (const Json& f : parameters["fields"].items())
      if (f["key"].StringOr("") == "wheel.radius") nominal_radius = f["value"].NumberOr(NAN);
    data.Set("parameters", std::move(parameters));
  }
  // Time histories: every CSV with a time column, but the load distribution.
  Json files = Json::Object();
  std::map<std::string, CsvTable> tables;
  for (const fs::path& file : CsvFiles(folder)) {
    const std::string name = file.filename().string();
    if (name == "load_distribution.csv" || name == "wheel_profile.csv") continue;
    CsvTable table = ReadCsvTable(file);
    if (!IsTimeTable(table)) continue;
    const std::string stem = file.stem().string();
    files.Set(stem,
              SeriesGroup(table, 0, table.rows, options.buckets, kTimeDigits, AllChannels(table)));
    tables.emplace(stem, std::move(table));
  }
  data.Set("files", std::move(files));
  // Around each impact, the contact and the vehicle accelerations at full resolution.
  Json windows = Json::Array();
  int index = 0;
  for (const Json& impact : summary["impacts"].items()) {
    if (static_cast<size_t>(index) >= kMaxWindows) break;
    ++index;
    const double t = impact["time_s"].NumberOr(NAN);
    if (!std::isfinite(t)) continue;
    double from = t - kWindowBefore, to = t + kWindowAfter;
    for (const Json& loss : summary["contact_loss"].items()) {
      const double start = loss["start_s"].NumberOr(NAN), end = loss["end_s"].NumberOr(NAN);
      if (end <= t && end >= from && start - 1e-3 < from) from = start - 1e-3;
    }
    Json window = Json::Object();
    window.Set("index", index);
    window.Set("time", t);
    window.Set("peak_force_N", impact["peak_force_N"]);
    window.Set("from", from);
    window.Set("to", to);
    Json groups = Json::Object();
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
      groups.Set(stem, SeriesGroup(table, first, last, options.buckets, kWindowDigits, columns));
    }
    window.Set("files", std::move(groups));
    windows.push_back(std::move(window));
  }
  data.Set("windows", std::move(windows));
  if (fs::exists(folder / "load_distribution.csv"))
    data.Set("load_distribution", LoadDistribution(folder / "load_distribution.csv", summary));
  if (fs::exists(folder / "wheel_profile.csv"))
    data.Set("wheel_profile", WheelProfile(folder / "wheel_profile.csv", nominal_radius));
  return data;
}

// ---- sweep ----------------------------------------------------------------------------------

Json SweepData(const fs::path& folder, const ReportOptions& options) {
  const Json sweep = ReadJsonFile(folder / "sweep.json");
  Json data = Json::Object();
  data.Set("format", 1);
  data.Set("header", Header(folder, FolderKind::kSweep, folder / "sweep.json", options));
  const std::string key = sweep["key"].StringOr("");
  const auto [unit, doc] = KeyUnit(key);
  data.Set("key", key);
  data.Set("key_unit", unit);
  data.Set("key_doc", doc);
  data.Set("case", sweep["case"]);
  // Masses by decreasing acceleration (bottom up in a vehicle), from the first row that ran.
  std::vector<std::pair<double, std::string>> masses;
  for (const Json& row : sweep["rows"].items()) {
    if (row["status"].StringOr("") != "ok") continue;
    for (const auto& [name, value] : row["summary"]["accel_g"].members())
      masses.emplace_back(-value.NumberOr(0), name);
    break;
  }
  std::sort(masses.begin(), masses.end());
  struct Metric {
    std::string id, label, short_label, unit;
    std::function<double(const Json&)> get;
  };
  std::vector<Metric> metrics = {
      {"peak_contact_force", "Peak contact force", "peak force", "N",
       [](const Json& s) { return s["peak"]["contact_force_N"].NumberOr(NAN); }},
      {"impact_force_ratio", "Impact force ratio (peak / static)", "peak / static", "-",
       [](const Json& s) { return s["peak"]["impact_force_ratio"].NumberOr(NAN); }},
      {"peak_time", "Time of the peak force", "peak time", "s",
       [](const Json& s) { return s["peak"]["time_s"].NumberOr(NAN); }},
      {"first_impact_time", "Time of the first impact", "1st impact time", "s",
       [](const Json& s) {
         return s["impacts"].items().empty() ? NAN
                                             : s["impacts"].items()[0]["time_s"].NumberOr(NAN);
       }},
      {"first_impact_peak", "Peak force of the first impact", "1st impact force", "N",
       [](const Json& s) {
         return s["impacts"].items().empty()
                    ? NAN
                    : s["impacts"].items()[0]["peak_force_N"].NumberOr(NAN);
       }},
      {"impacts", "Number of impacts", "impacts", "-",
       [](const Json& s) { return static_cast<double>(s["impacts"].items().size()); }},
      {"contact_loss_intervals", "Contact-loss intervals", "loss intervals", "-",
       [](const Json& s) { return static_cast<double>(s["contact_loss"].items().size()); }},
      {"contact_loss_total", "Total contact-loss time", "contact loss", "s",
       [](const Json& s) {
         double total = 0;
         for (const Json& l : s["contact_loss"].items())
           total += l["end_s"].NumberOr(0) - l["start_s"].NumberOr(0);
         return total;
       }},
      {"static_wheel_load", "Static wheel load", "static load", "N",
       [](const Json& s) { return s["static"]["wheel_load_N"].NumberOr(NAN); }},
  };
  for (const auto& [negative, name] : masses) {
    const std::string mass = name;
    std::string pretty = mass;
    std::replace(pretty.begin(), pretty.end(), '_', ' ');
    metrics.push_back({"accel_" + mass, "Max |acceleration| of the " + pretty, pretty + " max |a|",
                       "g", [mass](const Json& s) { return s["accel_g"][mass].NumberOr(NAN); }});
  }
  metrics.push_back({"wall_time", "Wall time", "wall time", "s",
                     [](const Json& s) { return s["wall_time_s"].NumberOr(NAN); }});
  Json values = Json::Array(), status = Json::Array(), errors = Json::Array();
  for (const Json& row : sweep["rows"].items()) {
    values.push_back(row["value"]);
    status.push_back(row["status"]);
    errors.push_back(row["error"]);
  }
  data.Set("values", std::move(values));
  data.Set("status", std::move(status));
  data.Set("errors", std::move(errors));
  Json metric_list = Json::Array();
  for (const Metric& m : metrics) {
    std::vector<double> column;
    for (const Json& row : sweep["rows"].items())
      column.push_back(row["status"].StringOr("") == "ok" ? m.get(row["summary"]) : NAN);
    Json metric = Json::Object();
    metric.Set("id", m.id);
    metric.Set("label", m.label);
    metric.Set("short", m.short_label);
    metric.Set("unit", m.unit);
    metric.Set("values", Json::Numbers(std::move(column), 0));  // exact
    metric_list.push_back(std::move(metric));
  }
  data.Set("metrics", std::move(metric_list));
  Json mass_names = Json::Array();
  for (const auto& [negative, name] : masses) mass_names.push_back(name);
  data.Set("masses", std::move(mass_names));
  return data;
}

// ---- calibration ----------------------------------------------------------------------------

Json CalibrationData(const fs::path& folder, const ReportOptions& options) {
  Json result = ReadJsonFile(folder / "calibration.json");
  Json data = Json::Object();
  data.Set("format", 1);
  data.Set("header",
           Header(folder, FolderKind::kCalibration, folder / "calibration.json", options));
  // Units of the parameters.
  Json parameters = Json::Array();
  for (const Json& p : result["parameters"].items()) {
    Json q = p;
    const auto [unit, doc] = KeyUnit(p["name"].StringOr(""));
    q.Set("unit", unit);
    q.Set("doc", doc);
    parameters.push_back(std::move(q));
  }
  result.Set("parameters", std::move(parameters));
  data.Set("result", std::move(result));
  // The evaluation log: every cost, and the rows that failed in full.
  if (fs::exists(folder / "evaluations.csv")) {
    const CsvTable table = ReadCsvTable(folder / "evaluations.csv", true);
    Json evaluations = Json::Object();
    evaluations.Set("file", "evaluations.csv");
    evaluations.Set("rows", table.rows);
    Json header = Json::Array();
    for (const CsvColumn& c : table.columns) header.push_back(c.header);
    evaluations.Set("columns", std::move(header));
    size_t status_column = table.columns.size(), cost_column = status_column,
           index_column = status_column, purpose_column = status_column;
    for (size_t k = 0; k < table.columns.size(); ++k) {
      if (table.columns[k].name == "status") status_column = k;
      if (table.columns[k].name == "cost") cost_column = k;
      if (table.columns[k].name == "index") index_column = k;
      if (table.columns[k].name == "purpose") purpose_column = k;
    }
    Json failed = Json::Array(), purposes = Json::Array();
    std::vector<double> index, cost;
    for (size_t r = 0; r < table.rows; ++r) {
      const std::vector<std::string>& row = table.text[r];
      const bool ok = status_column < row.size() && row[status_column] == "ok";
      if (!ok) {
        Json cells = Json::Array();
        for (const std::string& cell : row) cells.push_back(cell);
        failed.push_back(std::move(cells));
      }
      index.push_back(index_column < row.size() ? table.columns[index_column].values[r]
                                                : static_cast<double>(r));
      cost.push_back(ok && cost_column < row.size() ? table.columns[cost_column].values[r] : NAN);
      purposes.push_back(purpose_column < row.size() ? row[purpose_column] : std::string());
    }
    evaluations.Set("failed", std::move(failed));
    evaluations.Set("index", Json::Numbers(std::move(index), 9));
    evaluations.Set("cost", Json::Numbers(std::move(cost), kValueDigits));
    evaluations.Set("purpose", std::move(purposes));
    data.Set("evaluations", std::move(evaluations));
  }
  // Measured and simulated traces with the residuals.
  Json fitted = Json::Array();
  for (const fs::path& file : CsvFiles(folder)) {
    const std::string name = file.filename().string();
    if (name.rfind("fitted_", 0) != 0) continue;
    const CsvTable table = ReadCsvTable(file);
    if (!IsTimeTable(table)) continue;
    Json trace =
        SeriesGroup(table, 0, table.rows, options.buckets, kWindowDigits, AllChannels(table));
    trace.Set("column", file.stem().string().substr(7));
    fitted.push_back(std::move(trace));
  }
  data.Set("fitted", std::move(fitted));
  if (fs::exists(folder / "case.fitted.toml"))
    data.Set("parameters", CaseParameters(folder / "case.fitted.toml"));
  return data;
}

void ReplaceAll(std::string* text, const std::string& from, const std::string& to) {
  for (size_t at = text->find(from); at != std::string::npos; at = text->find(from, at + to.size()))
    text->replace(at, from.size(), to);
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace

FolderKind DetectFolderKind(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(folder.string(), "",
                     "not a folder (give a simulate, sweep or calibrate folder)");
  if (fs::exists(folder / "summary.json", ec)) return FolderKind::kSimulation;
  if (fs::exists(folder / "sweep.json", ec)) return FolderKind::kSweep;
  if (fs::exists(folder / "calibration.json", ec)) return FolderKind::kCalibration;
  throw InputError(folder.string(), "",
                   "not a wheeltrack run folder: it has no summary.json (simulate), sweep.json "
                   "(sweep) or calibration.json (calibrate)");
}

std::string KindName(FolderKind kind) {
  switch (kind) {
    case FolderKind::kSimulation:
      return "simulation";
    case FolderKind::kSweep:
      return "sweep";
    case FolderKind::kCalibration:
      return "calibration";
  }
  return "?";
}

Json BuildReportData(const fs::path& folder, const ReportOptions& options) {
  ReportOptions checked = options;
  if (checked.buckets < 1) checked.buckets = 1;
  switch (DetectFolderKind(folder)) {
    case FolderKind::kSimulation:
      return SimulationData(folder, checked);
    case FolderKind::kSweep:
      return SweepData(folder, checked);
    case FolderKind::kCalibration:
      return CalibrationData(folder, checked);
  }
  throw std::logic_error("unknown folder kind");
}

std::string RenderReportHtml(const Json& data) {
  const Assets& assets = EmbeddedAssets();
  const Json& header = data["header"];
  std::string name = header["folder_name"].StringOr("run");
  if (const Json* summary = data.Find("summary")) name = (*summary)["case"].StringOr(name);
  if (const Json* result = data.Find("result")) name = (*result)["name"].StringOr(name);
  const std::string title = name + " - wheeltrack " + header["kind"].StringOr("") + " report";

  // uPlot without its banner comment (it names a web address), with its licence as a comment.
  std::string_view uplot = assets.uplot_js;
  if (uplot.substr(0, 3) == "/*!") {
    const size_t end = uplot.find("*/");
    uplot.remove_prefix(end == std::string_view::npos ? 0 : end + 2);
    while (!uplot.empty() && (uplot.front() == '\n' || uplot.front() == '\r'))
      uplot.remove_prefix(1);
  }
  std::string license(assets.uplot_license);
  ReplaceAll(&license, "*/", "* /");
  std::string uplot_script = "/* uPlot " + std::string(header["uplot_version"].StringOr("")) +
                             " (npm package uplot), MIT License:\n" + license + "\n*/\n";
  uplot_script += uplot;

  std::string blob;
  data.DumpTo(&blob);
  const std::map<std::string, std::string_view> parts = {
      {"TITLE", {}},  {"UPLOT_CSS", assets.uplot_css}, {"REPORT_CSS", assets.report_css},
      {"DATA", blob}, {"UPLOT_JS", uplot_script},      {"REPORT_JS", assets.report_js},
  };
  const std::string escaped_title = EscapeHtml(title);
  // One pass over the template: "{{NAME}}" is replaced; inserted text is never rescanned.
  std::string html;
  html.reserve(assets.template_html.size() + blob.size() + uplot_script.size() + 65536);
  const std::string_view t = assets.template_html;
  size_t at = 0;
  while (at < t.size()) {
    const size_t open = t.find("{{", at);
    if (open == std::string_view::npos) {
      html.append(t.substr(at));
      break;
    }
    const size_t close = t.find("}}", open + 2);
    const std::string key(
        t.substr(open + 2, close == std::string_view::npos ? 0 : close - open - 2));
    const auto found = parts.find(key);
    html.append(t.substr(at, open - at));
    if (close == std::string_view::npos || found == parts.end()) {
      html.append("{{");
      at = open + 2;
      continue;
    }
    if (key == "TITLE")
      html.append(escaped_title);
    else
      html.append(found->second);
    at = close + 2;
  }
  return html;
}

fs::path WriteReport(const fs::path& folder, const fs::path& out, const ReportOptions& options) {
  const fs::path target = out.empty() ? folder / "report.html" : out;
  const std::string html = RenderReportHtml(BuildReportData(folder, options));
  const fs::path partial = target.string() + ".partial-" + std::to_string(getpid());
  {
    std::ofstream file(partial, std::ios::binary);
    file << html;
    file.close();
    if (!file) {
      std::error_code ec;
      fs::remove(partial, ec);
      throw InputError(target.string(), "", "cannot write the report");
    }
  }
  std::error_code ec;
  fs::rename(partial, target, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw InputError(target.string(), "", "cannot write the report: " + ec.message());
  }
  return target;
}

Json ExtractReportData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const size_t start = html.find(open);
  if (start == std::string::npos) throw std::runtime_error("the page has no report data");
  const size_t end = html.find("</script>", start + open.size());
  if (end == std::string::npos) throw std::runtime_error("the report data is not closed");
  return Json::Parse(std::string_view(html).substr(start + open.size(), end - start - open.size()));
}

}  // namespace wt::report
