// Reading the CSV files of a run folder for the report: "name [unit]" headers (or bare names),
// comma-separated, no quoting. Numeric columns are parsed; a field that is not a number reads as
// NaN and is kept as text.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wt::report {

struct CsvColumn {
  std::string header;  // as in the file, e.g. "node31_accel [m/s^2]"
  std::string name;    // "node31_accel"
  std::string unit;    // "m/s^2"; "" when the header has none
  std::vector<double> values;
};

struct CsvTable {
  std::filesystem::path file;
  std::vector<CsvColumn> columns;
  std::vector<std::vector<std::string>> text;  // every field as text, by row (only if kept)
  size_t rows = 0;

  const CsvColumn* Find(const std::string& name) const;
};

// Splits "name [unit]" into name and unit.
void SplitHeader(const std::string& header, std::string* name, std::string* unit);

// Throws InputError naming the file on a file that cannot be read or has rows of the wrong
// length. With keep_text, CsvTable::text holds the fields.
CsvTable ReadCsvTable(const std::filesystem::path& file, bool keep_text = false);

}  // namespace wt::report
