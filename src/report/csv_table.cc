#include "report/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "base/errors.h"

namespace wt::report {

const CsvColumn* CsvTable::Find(const std::string& name) const {
  for (const CsvColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

void SplitHeader(const std::string& header, std::string* name, std::string* unit) {
  std::string h = header;
  while (!h.empty() && (h.back() == ' ' || h.back() == '\r')) h.pop_back();
  const size_t open = h.rfind(" [");
  if (!h.empty() && h.back() == ']' && open != std::string::npos) {
    *name = h.substr(0, open);
    *unit = h.substr(open + 2, h.size() - open - 3);
  } else {
    *name = h;
    unit->clear();
  }
}

namespace {

double ParseNumber(std::string_view field) {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r'))
    field.remove_suffix(1);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  double value = NAN;
  auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size() || field.empty()) return NAN;
  return value;
}

}  // namespace

CsvTable ReadCsvTable(const std::filesystem::path& file, bool keep_text) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot read the file");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CsvTable table;
  table.file = file;
  std::string_view text = content;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  size_t line_no = 0;
  while (!text.empty()) {
    size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string_view> fields;
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (table.columns.empty()) {
      for (std::string_view f : fields) {
        CsvColumn c;
        c.header = std::string(f);
        SplitHeader(c.header, &c.name, &c.unit);
        table.columns.push_back(std::move(c));
      }
      continue;
    }
    if (fields.size() != table.columns.size())
      throw InputError(file.string() + ":" + std::to_string(line_no), "",
                       "expected " + std::to_string(table.columns.size()) + " fields, found " +
                           std::to_string(fields.size()));
    for (size_t k = 0; k < fields.size(); ++k)
      table.columns[k].values.push_back(ParseNumber(fields[k]));
    if (keep_text) {
      std::vector<std::string> row;
      for (std::string_view f : fields) row.emplace_back(f);
      table.text.push_back(std::move(row));
    }
    ++table.rows;
  }
  if (table.columns.empty()) throw InputError(file.string(), "", "the file is empty");
  return table;
}

}  // namespace wt::report
