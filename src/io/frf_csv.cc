#include "io/frf_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "io/csv_text.h"
#include "io/input_file.h"

namespace wt {

const FrfSeries* FrfTable::Find(const std::string& id) const {
  for (const FrfSeries& s : series)
    if (s.id == id) return &s;
  return nullptr;
}

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

std::string QuoteFrfField(std::string_view text) {
  std::string out = "\"";
  for (const char c : text.substr(0, 40)) {
    const auto byte = static_cast<unsigned char>(c);
    out += byte >= 0x20 && byte < 0x7f ? std::string(1, c) : "?";
  }
  return out + (text.size() > 40 ? "...\"" : "\"");
}

std::string UnitList() {
  std::string list;
  for (std::string_view u : kFrfUnits) list += (list.empty() ? "" : ", ") + std::string(u);
  return list;
}

// The role of a column "<id>.<part>".
enum class FrfPart { kExtra, kReal, kImag, kMagnitude, kPhase };

struct FrfColumn {
  std::string name, unit, id;
  FrfPart part = FrfPart::kExtra;
  size_t series = 0;  // index into the table's series (FRF columns)
};

// The columns of one <id> found in the header.
struct SeriesColumns {
  std::string id, unit;
  std::optional<size_t> real, imag, magnitude, phase;  // column indices
};

class FrfCsvParser {
 public:
  FrfCsvParser(const std::string& file, const FrfCsvOptions& options)
      : file_(file), options_(options) {}

  FrfTable Parse(std::string_view text) {
    table_.file = file_;
    if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
    size_t pos = 0, blank_line = 0;
    bool header = false;
    while (pos < text.size()) {
      const size_t newline = text.find('\n', pos);
      std::string_view line =
          text.substr(pos, newline == std::string_view::npos ? text.npos : newline - pos);
      pos = newline == std::string_view::npos ? text.size() : newline + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.find('\0') != std::string_view::npos)
        Fail("header", "the file is binary (NUL byte), not a CSV text file");
      if (!header) {
        if (TrimBlanks(line).empty()) Fail("header", "the first line must be the header");
        ReadHeader(line);
        header = true;
        continue;
      }
      if (TrimBlanks(line).empty()) {
        if (blank_line == 0) blank_line = line_;
        continue;
      }
      if (blank_line != 0) {
        line_ = blank_line;
        Fail("frequency", "empty line inside the data (allowed only at the end of the file)");
      }
      ReadRow(line);
    }
    if (!header) {
      line_ = 1;  // as the trace reader: the header line is missing
      Fail("header", "the file is empty");
    }
    if (table_.frequency_hz.empty()) Fail("frequency", "no data rows");
    Assemble();
    return std::move(table_);
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& reason) const {
    throw InputError(file_ + ":" + std::to_string(line_), where, reason);
  }

  void ReadHeader(std::string_view line) {
    size_t pos = 0;
    while (pos <= line.size()) {
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      ReadHeaderField(TrimBlanks(line.substr(pos, comma - pos)));
      pos = comma + 1;
    }
    if (groups_.empty())
      Fail("header",
           "no FRF column: name them \"<id>.real [m/N]\" and \"<id>.imag [m/N]\" (or "
           "\"<id>.magnitude\" and \"<id>.phase [deg]\")");
    for (const SeriesColumns& g : groups_) {
      const bool complex = g.real && g.imag, polar = g.magnitude && g.phase;
      if (!complex && !polar)
        Fail(g.id, "an FRF needs both " + g.id + ".real and " + g.id + ".imag, or both " + g.id +
                       ".magnitude and " + g.id + ".phase columns");
      if (g.unit.empty())
        Fail(g.id, "only a phase column: give the magnitude or real and imaginary parts");
    }
  }

  void ReadHeaderField(std::string_view field) {
    const size_t open = field.find('[');
    const size_t close = field.find(']');
    const std::string name(TrimBlanks(field.substr(0, open)));
    const size_t number = columns_.size() + 1;
    // As the trace reader: a control character (a lone CR, say) would break the one-line error.
    for (const char c : field)
      if (const auto byte = static_cast<unsigned char>(c); byte < 0x20 || byte == 0x7f)
        Fail("header", "column " + std::to_string(number) + " " + QuoteFrfField(field) +
                           " contains a control character");
    if (name.empty())
      Fail("header", "column " + std::to_string(number) + " has no name: " + QuoteFrfField(field));
    if (open == std::string_view::npos || close == std::string_view::npos || close < open ||
        !TrimBlanks(field.substr(close + 1)).empty())
      Fail(name, "expected \"name [unit]\", got " + QuoteFrfField(field));
    FrfColumn column{
        name, std::string(TrimBlanks(field.substr(open + 1, close - open - 1))), "", {}, 0};
    if (column.unit.empty()) Fail(name, "empty unit \"[]\"");
    for (const FrfColumn& c : columns_)
      if (c.name == name) Fail(name, "duplicate column name");
    if (columns_.empty()) {
      if (name != "frequency" || column.unit != "Hz")
        Fail("header", "the first column must be \"frequency [Hz]\", not " + QuoteFrfField(field));
      columns_.push_back(std::move(column));
      return;
    }
    const size_t dot = name.rfind('.');
    static const std::map<std::string, FrfPart, std::less<>> kParts = {
        {"real", FrfPart::kReal},
        {"imag", FrfPart::kImag},
        {"magnitude", FrfPart::kMagnitude},
        {"phase", FrfPart::kPhase}};
    const auto part = dot == std::string::npos ? kParts.end() : kParts.find(name.substr(dot + 1));
    if (part != kParts.end() && dot > 0) {
      column.part = part->second;
      column.id = name.substr(0, dot);
      AddToSeries(column, columns_.size());
    }
    columns_.push_back(std::move(column));
  }

  void AddToSeries(FrfColumn& column, size_t index) {
    auto group = std::find_if(groups_.begin(), groups_.end(),
                              [&](const SeriesColumns& g) { return g.id == column.id; });
    if (group == groups_.end()) {
      SeriesColumns added;
      added.id = column.id;
      group = groups_.insert(groups_.end(), std::move(added));
    }
    column.series = static_cast<size_t>(group - groups_.begin());
    if (column.part == FrfPart::kPhase) {
      if (column.unit != "deg")
        Fail(column.name, "the unit of a phase must be deg, not " + QuoteFrfField(column.unit));
      group->phase = index;
      return;
    }
    if (std::find(std::begin(kFrfUnits), std::end(kFrfUnits), column.unit) == std::end(kFrfUnits))
      Fail(column.name, "unit " + QuoteFrfField(column.unit) + " is not an FRF unit; one of " +
                            UnitList() + " (receptance, mobility, accelerance)");
    if (!group->unit.empty() && group->unit != column.unit)
      Fail(column.name, "mixed units in the FRF " + column.id + ": " + QuoteFrfField(column.unit) +
                            " here, " + QuoteFrfField(group->unit) + " in another of its columns");
    group->unit = column.unit;
    (column.part == FrfPart::kReal   ? group->real
     : column.part == FrfPart::kImag ? group->imag
                                     : group->magnitude) = index;
  }

  void ReadRow(std::string_view line) {
    if (table_.frequency_hz.size() >= options_.max_rows)
      Fail("frequency", "more than " + std::to_string(options_.max_rows) +
                            " data rows: the file is too large (FrfCsvOptions::max_rows)");
    if (rows_.empty()) rows_.resize(columns_.size());
    size_t pos = 0;
    for (size_t col = 0; col < columns_.size(); ++col) {
      if (pos > line.size())
        Fail(columns_[col].name, "missing value: the row has " + std::to_string(col) +
                                     " values, the header names " +
                                     std::to_string(columns_.size()) + " columns");
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      const double value = Number(line.substr(pos, comma - pos), columns_[col]);
      pos = comma + 1;
      rows_[col].push_back(value);
    }
    if (pos <= line.size())
      Fail("header", "the row has more values than the header names columns (" +
                         std::to_string(columns_.size()) + ")");
    const double f = rows_[0].back();
    if (!(f > 0)) Fail("frequency", "frequency " + FormatShortest(f) + " Hz: must be > 0");
    if (!table_.frequency_hz.empty() && !(f > table_.frequency_hz.back()))
      Fail("frequency", "frequency " + FormatShortest(f) + " Hz is not above the previous " +
                            FormatShortest(table_.frequency_hz.back()) +
                            " Hz: the frequencies must be strictly increasing");
    table_.frequency_hz.push_back(f);
  }

  double Number(std::string_view field, const FrfColumn& column) const {
    std::string_view text = TrimBlanks(field);
    if (text.empty()) Fail(column.name, "empty value");
    if (text.front() == '+' && text.size() > 1 && text[1] != '-') text.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    const bool whole = end == text.data() + text.size();
    const std::string lower = [&] {
      std::string s(text);
      for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return s;
    }();
    if ((error == std::errc() && whole && !std::isfinite(value)) ||
        lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      Fail(column.name, "NaN and infinite values are not allowed: " + QuoteFrfField(text));
    if (error != std::errc() || !whole) Fail(column.name, "not a number: " + QuoteFrfField(text));
    if (column.part == FrfPart::kMagnitude && !(value > 0))
      Fail(column.name, "magnitude " + FormatShortest(value) + ": must be > 0");
    return value;
  }

  void Assemble() {
    for (const SeriesColumns& g : groups_) {
      FrfSeries s{g.id, g.unit, {}};
      const size_t n = table_.frequency_hz.size();
      s.values.reserve(n);
      for (size_t i = 0; i < n; ++i)
        s.values.push_back(g.real && g.imag
                               ? std::complex<double>(rows_[*g.real][i], rows_[*g.imag][i])
                               : std::polar(rows_[*g.magnitude][i], rows_[*g.phase][i] * kDegree));
      table_.series.push_back(std::move(s));
    }
  }

  const std::string& file_;
  const FrfCsvOptions& options_;
  FrfTable table_;
  std::vector<FrfColumn> columns_;
  std::vector<SeriesColumns> groups_;
  std::vector<std::vector<double>> rows_;  // per column
  size_t line_ = 0;
};

// The decay-rate table: the same line handling, two columns that matter.
class DecayParser {
 public:
  DecayParser(const std::string& file, const FrfCsvOptions& options)
      : file_(file), options_(options) {}

  DecayRateTable Parse(std::string_view text) {
    DecayRateTable table{file_, {}, {}};
    if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
    size_t pos = 0, blank_line = 0, columns = 0, decay_column = 0;
    while (pos < text.size()) {
      const size_t newline = text.find('\n', pos);
      std::string_view line =
          text.substr(pos, newline == std::string_view::npos ? text.npos : newline - pos);
      pos = newline == std::string_view::npos ? text.size() : newline + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.find('\0') != std::string_view::npos)
        Fail("header", "the file is binary (NUL byte), not a CSV text file");
      const std::vector<std::string_view> fields = Split(line);
      if (line_ == 1) {
        columns = fields.size();
        if (TrimBlanks(fields[0]) != "band_centre [Hz]")
          Fail("header",
               "the first column must be \"band_centre [Hz]\", not " + QuoteFrfField(fields[0]));
        for (size_t k = 1; k < fields.size(); ++k)
          if (TrimBlanks(fields[k]) == "decay_rate [dB/m]") decay_column = k;
        if (decay_column == 0) Fail("header", "no column \"decay_rate [dB/m]\"");
        continue;
      }
      if (TrimBlanks(line).empty()) {
        if (blank_line == 0) blank_line = line_;
        continue;
      }
      if (blank_line != 0) {
        line_ = blank_line;
        Fail("band_centre", "empty line inside the data (allowed only at the end of the file)");
      }
      if (fields.size() != columns)
        Fail("band_centre", "the row has " + std::to_string(fields.size()) +
                                " values, the header names " + std::to_string(columns));
      if (table.centre_hz.size() >= options_.max_rows)
        Fail("band_centre", "more than " + std::to_string(options_.max_rows) + " data rows");
      const double centre = Value(fields[0], "band_centre");
      const double decay = Value(fields[decay_column], "decay_rate");
      if (!(centre > 0))
        Fail("band_centre", "band centre " + FormatShortest(centre) + " Hz: must be > 0");
      if (!table.centre_hz.empty() && !(centre > table.centre_hz.back()))
        Fail("band_centre", "band centre " + FormatShortest(centre) +
                                " Hz is not above the previous one: the bands must increase");
      if (!(decay > 0))
        Fail("decay_rate", "decay rate " + FormatShortest(decay) + " dB/m: must be > 0");
      table.centre_hz.push_back(centre);
      table.decay_db_per_m.push_back(decay);
    }
    if (line_ == 0) {
      line_ = 1;  // the header line is missing
      Fail("header", "the file is empty");
    }
    if (table.centre_hz.empty()) Fail("band_centre", "no data rows");
    return table;
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& reason) const {
    throw InputError(file_ + ":" + std::to_string(line_), where, reason);
  }

  static std::vector<std::string_view> Split(std::string_view line) {
    std::vector<std::string_view> fields;
    size_t pos = 0;
    while (pos <= line.size()) {
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      fields.push_back(line.substr(pos, comma - pos));
      pos = comma + 1;
    }
    return fields;
  }

  double Value(std::string_view field, const std::string& column) const {
    std::string_view text = TrimBlanks(field);
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || text.empty())
      Fail(column, "not a number: " + QuoteFrfField(TrimBlanks(field)));
    if (!std::isfinite(value))
      Fail(column, "NaN and infinite values are not allowed: " + QuoteFrfField(TrimBlanks(field)));
    return value;
  }

  const std::string& file_;
  const FrfCsvOptions& options_;
  size_t line_ = 0;
};

std::string ReadWholeFile(const std::string& path, const FrfCsvOptions& options,
                          const std::string& noun) {
  namespace fs = std::filesystem;
  RequireRegularFile(path, noun, "CSV");
  std::error_code ec;
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > options.max_file_bytes)
    throw InputError(path, "",
                     "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(options.max_file_bytes) + " for an " + noun +
                         " (FrfCsvOptions::max_file_bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

DecayRateTable ParseDecayRateCsv(std::string_view text, const std::string& name,
                                 const FrfCsvOptions& options) {
  return DecayParser(name, options).Parse(text);
}

DecayRateTable ReadDecayRateCsv(const std::string& path, const FrfCsvOptions& options) {
  return ParseDecayRateCsv(ReadWholeFile(path, options, "decay-rate file"), path, options);
}

FrfTable ParseFrfCsv(std::string_view text, const std::string& name, const FrfCsvOptions& options) {
  return FrfCsvParser(name, options).Parse(text);
}

FrfTable ReadFrfCsv(const std::string& path, const FrfCsvOptions& options) {
  return ParseFrfCsv(ReadWholeFile(path, options, "FRF file"), path, options);
}

}  // namespace wt
