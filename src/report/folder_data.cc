#include "report/folder_data.h"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <span>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "io/channels_hdf5.h"
#include "model/case_io.h"
#include "report/assets.h"
#include "report/decimate.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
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

// Every field of the case schema with its value in `doc`.
Json CaseFields(const toml::table& doc) {
  Json fields = Json::array();
  for (const auto& field : CaseSchema().fields()) {
    const toml::node_view<const toml::node> node = doc.at_path(field.key);
    Json entry = Json::object();
    entry["key"] = field.key;
    const size_t dot = field.key.rfind('.');
    entry["section"] = dot == std::string::npos ? std::string() : field.key.substr(0, dot);
    entry["value"] = node ? TomlToJson(*node.node()) : Json();
    entry["unit"] = field.unit;
    entry["kind"] = field.kind;
    entry["doc"] = field.doc;
    fields.push_back(std::move(entry));
  }
  return fields;
}

// The entries of the case's arrays of tables, each value with its unit and meaning.
Json CaseTableArrays(const toml::table& doc) {
  Json arrays = Json::array();
  for (const auto& table_array : CaseSchema().table_arrays()) {
    const auto node = doc.at_path(table_array.key);
    const toml::array* entries = node ? node.as_array() : nullptr;
    if (!entries || entries->empty()) continue;
    const auto units = SubSchemaUnits(table_array.reference());
    Json list = Json::array();
    for (const toml::node& entry : *entries) {
      const toml::table* table = entry.as_table();
      if (!table) continue;
      Json values = Json::array();
      for (const auto& [key, value] : *table) {
        const std::string name(key.str());
        const auto found = units.find(name);
        Json item = Json::object();
        item["key"] = name;
        item["value"] = TomlToJson(value);
        item["unit"] = found == units.end() ? std::string() : found->second.first;
        item["doc"] = found == units.end() ? std::string() : found->second.second;
        values.push_back(std::move(item));
      }
      list.push_back(std::move(values));
    }
    Json array = Json::object();
    array["key"] = table_array.key;
    array["doc"] = table_array.doc;
    array["entries"] = std::move(list);
    arrays.push_back(std::move(array));
  }
  return arrays;
}

}  // namespace

Json ReadJsonFile(const fs::path& path) {
  std::string text = ReadText(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

Json NumberArray(const std::vector<double>& values, int digits) {
  Json array = Json::array();
  for (double value : values) array.push_back(value == 0 ? 0.0 : RoundToSignificant(value, digits));
  return array;
}

Json Header(const fs::path& folder, FolderKind kind, const fs::path& marker,
            const ReportOptions& options) {
  Json header = Json::object();
  header["kind"] = KindName(kind);
  std::error_code ec;
  fs::path absolute = fs::absolute(folder, ec).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();
  header["folder"] = absolute.string();
  header["folder_name"] = absolute.filename().string();
  header["run_at"] = ModifiedAt(marker);
  header["generated_at"] = options.generated_at.empty()
                               ? FormatUtc(std::chrono::system_clock::now())
                               : options.generated_at;
  header["wheeltrack_version"] = WHEELTRACK_VERSION;
  const std::string_view version = EmbeddedAssets().uplot_version;
  header["uplot_version"] = std::string(version.substr(0, version.find_first_of("\r\n")));
  header["buckets"] = options.buckets;
  return header;
}

Json CaseParameters(const fs::path& file) {
  Json out = Json::object();
  out["file"] = file.filename().string();
  toml::table doc;
  try {
    doc = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string(), "",
                     std::string("cannot read: ") + std::string(e.description()));
  }
  out["fields"] = CaseFields(doc);
  out["table_arrays"] = CaseTableArrays(doc);
  return out;
}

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

Json SeriesGroup(const CsvTable& table, size_t first, size_t last, size_t buckets, int x_digits,
                 const std::vector<size_t>& columns) {
  const CsvColumn& xc = table.columns[0];
  const std::span<const double> x(xc.values.data() + first, last - first);
  std::vector<std::span<const double>> ys;
  for (size_t k : columns) ys.emplace_back(table.columns[k].values.data() + first, last - first);
  const Decimated d = DecimateMinMax(x, ys, buckets);
  Json group = Json::object();
  group["file"] = table.file.filename().string();
  group["rows"] = last - first;
  group["decimated"] = d.decimated;
  Json xj = Json::object();
  xj["name"] = xc.name;
  xj["unit"] = xc.unit;
  xj["values"] = NumberArray(d.x, x_digits);
  group["x"] = std::move(xj);
  Json channels = Json::array();
  for (size_t c = 0; c < columns.size(); ++c) {
    const CsvColumn& col = table.columns[columns[c]];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, at_lo = NAN, at_hi = NAN;
    for (size_t i = 0; i < ys[c].size(); ++i) {
      const double v = ys[c][i];
      if (std::isnan(v)) continue;
      if (v < lo) lo = v, at_lo = x[i];
      if (v > hi) hi = v, at_hi = x[i];
    }
    Json ch = Json::object();
    ch["name"] = col.name;
    ch["unit"] = col.unit;
    ch["min"] = lo;
    ch["max"] = hi;
    ch["at_min"] = at_lo;
    ch["at_max"] = at_hi;
    ch["values"] = NumberArray(d.y[c], kValueDigits);
    channels.push_back(std::move(ch));
  }
  group["channels"] = std::move(channels);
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

namespace {

// The channel CSVs output.format = "hdf5" leaves out.
constexpr const char* kChannelCsvs[] = {"rail.csv", "track.csv", "vehicle.csv", "contact.csv"};

// A group of channels.h5 as the table of its CSV: "time [s]", then "name [unit]" per channel.
CsvTable GroupTable(const fs::path& file, const ChannelsHdf5Group& group) {
  CsvTable table;
  table.file = file;
  table.rows = group.time.size();
  table.columns.push_back({"time [" + group.time_unit + "]", "time", group.time_unit, group.time});
  for (const Channel& c : group.channels)
    table.columns.push_back({c.name + " [" + c.unit + "]", c.name, c.unit, c.values});
  return table;
}

}  // namespace

ChannelTables ReadChannelTables(const fs::path& folder) {
  ChannelTables out;
  std::error_code ec;
  bool any_csv = false;
  for (const char* name : kChannelCsvs) any_csv = any_csv || fs::exists(folder / name, ec);
  const fs::path h5 = folder / kChannelsHdf5File;
  if (!any_csv && fs::exists(h5, ec)) {
    const ChannelsHdf5Content content = ReadChannelsHdf5(h5);
    for (const ChannelsHdf5Group& group : content.groups) {
      const std::string label = std::string(kChannelsHdf5File) + " /" + group.name;
      if (group.name == "load_distribution") {
        out.load_distribution = GroupTable(h5, group);
        out.load_distribution_label = label;
        continue;
      }
      CsvTable table = GroupTable(h5, group);
      if (!IsTimeTable(table)) continue;
      out.labels[group.name] = label;
      out.time_tables.emplace(group.name, std::move(table));
    }
    return out;
  }
  for (const fs::path& file : CsvFiles(folder)) {
    const std::string name = file.filename().string();
    if (name == "wheel_profile.csv") continue;
    if (name == "load_distribution.csv") {
      out.load_distribution = ReadCsvTable(file);
      out.load_distribution_label = name;
      continue;
    }
    CsvTable table = ReadCsvTable(file);
    if (!IsTimeTable(table)) continue;
    const std::string stem = file.stem().string();
    out.labels[stem] = name;
    out.time_tables.emplace(stem, std::move(table));
  }
  return out;
}

}  // namespace wt::report
