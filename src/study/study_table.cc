#include "study/study_table.h"

#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "base/format.h"
#include "study/study_point.h"

namespace wt {

std::vector<double> StudyTable::Column(const std::string& output) const {
  for (size_t o = 0; o < outputs.size(); ++o) {
    if (outputs[o] != output) continue;
    std::vector<double> column;
    column.reserve(rows.size());
    for (const Row& r : rows) column.push_back(r.outputs[o]);
    return column;
  }
  return {};
}

StudyTable BuildStudyTable(const StudyDesign& design, const std::vector<size_t>& points,
                           const std::vector<std::optional<nlohmann::json>>& lines) {
  StudyTable table;
  table.keys = design.keys;
  std::unordered_map<std::string, size_t> index;
  std::vector<std::vector<std::pair<std::string, double>>> scalars(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const std::optional<nlohmann::json>& line = lines[points[i]];
    if (!line || line->value("status", "") != "ok") continue;
    scalars[i] = ScalarOutputs(line->at("summary"));
    for (const auto& [name, value] : scalars[i])
      if (index.emplace(name, table.outputs.size()).second) table.outputs.push_back(name);
  }
  table.rows.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    StudyTable::Row& row = table.rows[i];
    row.point = points[i];
    for (size_t k = 0; k < design.keys.size(); ++k)
      row.values.push_back(design.Value(row.point, k));
    const std::optional<nlohmann::json>& line = lines[row.point];
    row.status = line ? line->value("status", "failed") : "not run";
    row.error = line ? line->value("error", "") : "not run: the study was interrupted";
    row.outputs.assign(table.outputs.size(), NAN);
    for (const auto& [name, value] : scalars[i]) row.outputs[index.at(name)] = value;
  }
  return table;
}

std::string StudyTableCsv(const StudyTable& table) {
  std::string csv = "point";
  // (append, not "," + ...: GCC 12 warns falsely of -Wrestrict there)
  for (const std::string& k : table.keys) csv.append(",").append(CsvSafeField(k));
  csv += ",status";
  for (const std::string& o : table.outputs) csv.append(",").append(CsvSafeField(o));
  csv += ",error\n";
  for (const StudyTable::Row& r : table.rows) {
    csv += std::to_string(r.point);
    for (const std::string& v : r.values) {
      csv += ',';
      csv += CsvSafeField(v);
    }
    csv += ',';
    csv += r.status;
    for (double x : r.outputs) {
      csv += ',';
      if (std::isfinite(x)) csv += FormatShortest(x);
    }
    csv += ',';
    csv += CsvSafeField(r.error);
    csv += '\n';
  }
  return csv;
}

std::vector<Hdf5TableColumn> StudyTableColumns(const StudyTable& table) {
  std::vector<Hdf5TableColumn> columns;
  Hdf5TableColumn point{"point", {}, {}, ""};
  for (const StudyTable::Row& r : table.rows) point.numbers.push_back(static_cast<double>(r.point));
  columns.push_back(std::move(point));
  for (size_t k = 0; k < table.keys.size(); ++k) {
    Hdf5TableColumn column{table.keys[k], {}, {}, ""};
    bool numeric = true;
    for (const StudyTable::Row& r : table.rows) {
      double x = NAN;
      numeric = numeric && ParseFiniteNumber(r.values[k], &x);
      column.numbers.push_back(x);
      column.texts.push_back(r.values[k]);
    }
    if (numeric)
      column.texts.clear();
    else
      column.numbers.clear();
    columns.push_back(std::move(column));
  }
  Hdf5TableColumn status{"status", {}, {}, ""}, error{"error", {}, {}, ""};
  for (const StudyTable::Row& r : table.rows) {
    status.texts.push_back(r.status);
    error.texts.push_back(r.error);
  }
  columns.push_back(std::move(status));
  for (size_t o = 0; o < table.outputs.size(); ++o) {
    Hdf5TableColumn column{table.outputs[o], {}, {}, ""};
    for (const StudyTable::Row& r : table.rows) column.numbers.push_back(r.outputs[o]);
    columns.push_back(std::move(column));
  }
  columns.push_back(std::move(error));
  return columns;
}

}  // namespace wt
