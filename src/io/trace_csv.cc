#include "io/trace_csv.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "base/errors.h"
#include "base/format.h"
#include "io/csv_text.h"
#include "io/input_file.h"

namespace wt {

const TraceChannel* Trace::Find(const std::string& name) const {
  for (const TraceChannel& channel : channels)
    if (channel.name == name) return &channel;
  return nullptr;
}

namespace {

constexpr std::array<std::string_view, 9> kUnits = {"s", "m",   "m/s", "m/s^2", "g",
                                                    "N", "N/m", "rad", "-"};
constexpr std::string_view kUnitList = "s, m, m/s, m/s^2, g, N, N/m, rad, -";
constexpr size_t kQuoteBytes = 40;  // longest text quoted in a message

enum class LineStatus { kLine, kEnd, kTooLong };

// Lines of an in-memory buffer. A final '\n' does not start another (empty) line.
class BufferLines {
 public:
  explicit BufferLines(std::string_view text) : text_(text) {}

  LineStatus Next(std::string_view& line) {
    if (pos_ >= text_.size()) return LineStatus::kEnd;
    const size_t newline = text_.find('\n', pos_);
    const size_t end = newline == std::string_view::npos ? text_.size() : newline;
    if (end - pos_ > kTraceCsvMaxLineBytes) return LineStatus::kTooLong;
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return LineStatus::kLine;
  }

  // The start of the text, as much as FileLines reads in its first chunk.
  std::string_view Head() const { return text_.substr(0, kHeadBytes); }

 private:
  static constexpr size_t kHeadBytes = size_t{1} << 18;
  std::string_view text_;
  size_t pos_ = 0;
};

// Lines of a file, read in chunks: at most one line (bounded by kTraceCsvMaxLineBytes) and one
// chunk are buffered at a time. The view returned by Next() lives until the next call.
class FileLines {
 public:
  FileLines(std::ifstream& in, const std::string& path) : in_(in), path_(path) {}

  LineStatus Next(std::string_view& line) {
    size_t scan = pos_;
    while (true) {
      const size_t newline = buffer_.find('\n', scan);
      if (newline != std::string::npos) {
        if (newline - pos_ > kTraceCsvMaxLineBytes) return LineStatus::kTooLong;
        line = std::string_view(buffer_).substr(pos_, newline - pos_);
        pos_ = newline + 1;
        return LineStatus::kLine;
      }
      if (buffer_.size() - pos_ > kTraceCsvMaxLineBytes) return LineStatus::kTooLong;
      if (eof_) {
        if (pos_ >= buffer_.size()) return LineStatus::kEnd;
        line = std::string_view(buffer_).substr(pos_);
        pos_ = buffer_.size();
        return LineStatus::kLine;
      }
      buffer_.erase(0, pos_);
      pos_ = 0;
      scan = buffer_.size();
      buffer_.resize(scan + kChunkBytes);
      in_.read(buffer_.data() + scan, kChunkBytes);
      const size_t got = static_cast<size_t>(in_.gcount());
      buffer_.resize(scan + got);
      if (got < kChunkBytes) {
        if (in_.bad()) throw InputError(path_, "", "cannot read the file");
        eof_ = true;
      }
    }
  }

  // The start of the file: valid right after the first Next(), before any other read.
  std::string_view Head() const { return buffer_; }

 private:
  static constexpr size_t kChunkBytes = size_t{1} << 18;
  std::ifstream& in_;
  const std::string& path_;
  std::string buffer_;
  size_t pos_ = 0;
  bool eof_ = false;
};

// `text` in double quotes for a one-line message: at most kQuoteBytes bytes, other bytes than
// printable ASCII as \xNN.
std::string QuoteCsvField(std::string_view text) {
  std::string out = "\"";
  const std::string_view shown = text.substr(0, kQuoteBytes);
  for (const char c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && c != '"' && c != '\\') {
      out += c;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  if (shown.size() < text.size()) out += "...";
  return out + "\"";
}

// The shortest text that reads back to `value`.
std::string FormatTraceNumber(double value) { return FormatShortest(value); }

std::string Plural(size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

struct TraceColumn {
  std::string name, unit;
};

class TraceCsvParser {
 public:
  TraceCsvParser(const std::string& file, const TraceCsvOptions& options)
      : file_(file), options_(options) {}

  template <class Lines>
  Trace Parse(Lines& lines) {
    trace_.file = file_;
    ReadHeader(lines);
    std::string_view line;
    size_t blank_line = 0;  // the first empty line after the last row, if any
    while (true) {
      const LineStatus status = lines.Next(line);
      if (status == LineStatus::kEnd) break;
      ++line_;
      if (status == LineStatus::kTooLong) Fail("time", TooLong());
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (TrimBlanks(line).empty()) {
        if (blank_line == 0) blank_line = line_;
        continue;
      }
      if (blank_line != 0) {
        line_ = blank_line;
        Fail("time",
             "empty line inside the data (empty lines are only allowed at the end of "
             "the file); every row needs " +
                 Plural(columns_.size(), "value"));
      }
      ReadRow(line);
    }
    if (rows_ < 2) {
      line_ = rows_ == 0 ? 1 : last_row_line_;
      Fail("time", (rows_ == 0 ? std::string("no data rows") : std::string("only 1 data row")) +
                       "; a trace needs at least 2");
    }
    return std::move(trace_);
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& reason) const {
    throw InputError(file_ + ":" + std::to_string(line_), where, reason);
  }

  static std::string TooLong() {
    return "line longer than " + std::to_string(kTraceCsvMaxLineBytes) + " bytes";
  }

  [[noreturn]] void FailBinary(std::string_view line, size_t nul) const {
    std::string where = "header";
    if (line_ > 1) {
      const size_t commas = static_cast<size_t>(
          std::count(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(nul), ','));
      where = columns_[std::min(commas, columns_.size() - 1)].name;
    }
    Fail(where, "the file is binary (NUL byte), not a CSV text file");
  }

  template <class Lines>
  void ReadHeader(Lines& lines) {
    std::string_view line;
    LineStatus status = lines.Next(line);
    line_ = 1;
    if (status == LineStatus::kEnd) Fail("header", "the file is empty");
    if (status == LineStatus::kTooLong) {
      if (lines.Head().find('\0') != std::string_view::npos)  // /dev/zero, a disk image...
        Fail("header", "the file is binary (NUL byte), not a CSV text file");
      Fail("header", TooLong());
    }
    if (line.substr(0, kUtf8Bom.size()) == kUtf8Bom) line.remove_prefix(kUtf8Bom.size());
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (const size_t nul = line.find('\0'); nul != std::string_view::npos) FailBinary(line, nul);
    if (TrimBlanks(line).empty()) {
      // Either an empty (whitespace-only) file, or a header that is not on the first line.
      while ((status = lines.Next(line)) != LineStatus::kEnd) {
        ++line_;
        if (status == LineStatus::kTooLong) break;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (const size_t nul = line.find('\0'); nul != std::string_view::npos) {
          Fail("header", "the file is binary (NUL byte), not a CSV text file");
        }
        if (!TrimBlanks(line).empty()) break;
      }
      const bool empty = status == LineStatus::kEnd;
      line_ = 1;
      if (empty) Fail("header", "the file is empty");
      Fail("header", "the first line is empty; it must be the header, e.g. \"time [s],force [N]\"");
    }
    // A NUL byte soon after a header that does not read is a binary file (an image, UTF-16
    // text...); a NUL after a good header is reported at its row, in its column.
    const std::string_view head = lines.Head();
    const size_t nul = head.find('\0');
    try {
      ReadHeaderFields(line);
    } catch (const InputError&) {
      if (nul == std::string_view::npos) throw;
      line_ = 1 + static_cast<size_t>(std::count(head.begin(), head.begin() + nul, '\n'));
      Fail("header", "the file is binary (NUL byte), not a CSV text file");
    }
  }

  void ReadHeaderFields(std::string_view line) {
    if (line.find('\r') != std::string_view::npos)
      Fail("header", "carriage return inside the header line: line ends must be LF or CRLF");
    if (line.find(',') == std::string_view::npos && line.find(';') != std::string_view::npos)
      Fail("header", "the header " + QuoteCsvField(line) +
                         " looks semicolon-separated: separate the fields with commas (and write "
                         "numbers with a decimal point)");
    size_t pos = 0;
    while (pos <= line.size()) {
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      ReadHeaderField(TrimBlanks(line.substr(pos, comma - pos)));
      pos = comma + 1;
    }
    if (columns_.size() < 2)
      Fail("header",
           "no channel: the header names only the time column; add channels such as "
           "\"time [s],force [N]\"");
  }

  void ReadHeaderField(std::string_view field) {
    const size_t number = columns_.size() + 1;
    for (const char c : field) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7f)
        Fail("header", "column " + std::to_string(number) + " " + QuoteCsvField(field) +
                           " contains a control character");
      if (c == '"')
        Fail("header", "column " + std::to_string(number) + " " + QuoteCsvField(field) +
                           ": quoted names are not supported");
    }
    const size_t open = field.find('[');
    const std::string_view name = TrimBlanks(field.substr(0, open));
    if (name.empty()) {
      Fail("header", "column " + std::to_string(number) + " has no name" +
                         (field.empty() ? std::string() : " (" + QuoteCsvField(field) + ")") +
                         "; the header is \"name [unit]\" for each column");
    }
    TraceColumn column{std::string(name), ""};
    if (name.find(']') != std::string_view::npos)
      Fail(column.name, "']' without '[' in the header");
    bool has_unit = false;
    if (open != std::string_view::npos) {
      const size_t close = field.find(']', open);
      if (close == std::string_view::npos)
        Fail(column.name, "the unit is not closed by ']' in the header: " + QuoteCsvField(field));
      const std::string_view unit = TrimBlanks(field.substr(open + 1, close - open - 1));
      if (unit.find('[') != std::string_view::npos)
        Fail(column.name, "unit with '[' in the header: " + QuoteCsvField(field));
      if (!TrimBlanks(field.substr(close + 1)).empty())
        Fail(column.name, "text after the unit in the header: " + QuoteCsvField(field));
      if (unit.empty())
        Fail(column.name, "empty unit \"[]\"; use [-] for a dimensionless channel; one of " +
                              std::string(kUnitList));
      column.unit = std::string(unit);
      has_unit = true;
    }

    if (columns_.empty()) {
      if (column.name != "time")
        Fail("header",
             "the first column must be the time, \"time [s]\", not " + QuoteCsvField(field));
      if (has_unit && column.unit != "s")
        Fail("time", "the unit of the time column must be s, not " + QuoteCsvField(column.unit));
      column.unit = "s";
    } else {
      if (!has_unit)
        Fail(
            column.name,
            "no unit: write it in square brackets after the name, e.g. \"accel [m/s^2]\"; one of " +
                std::string(kUnitList));
      if (std::find(kUnits.begin(), kUnits.end(), column.unit) == kUnits.end())
        Fail(column.name,
             "unknown unit " + QuoteCsvField(column.unit) + "; allowed: " + std::string(kUnitList));
    }
    for (size_t i = 0; i < columns_.size(); ++i) {
      if (columns_[i].name == column.name)
        Fail(column.name, "duplicate column name (columns " + std::to_string(i + 1) + " and " +
                              std::to_string(number) + ")");
    }
    if (!columns_.empty()) trace_.channels.push_back({column.name, column.unit, {}});
    columns_.push_back(std::move(column));
  }

  void ReadRow(std::string_view line) {
    if (const size_t nul = line.find('\0'); nul != std::string_view::npos) FailBinary(line, nul);
    if (rows_ >= options_.max_rows) {
      Fail("time", "more than " + Plural(options_.max_rows, "data row") +
                       ": the file is too large (limit TraceCsvOptions::max_rows = " +
                       std::to_string(options_.max_rows) + ")");
    }
    size_t pos = 0;
    for (size_t col = 0; col < columns_.size(); ++col) {
      if (pos > line.size()) {
        Fail(columns_[col].name, "missing value: the row has " + Plural(col, "value") +
                                     ", the header names " + Plural(columns_.size(), "column"));
      }
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      const double value = Number(line.substr(pos, comma - pos), columns_[col].name);
      pos = comma + 1;
      if (col == 0) {
        if (rows_ > 0 && !(value > trace_.time.back())) {
          const std::string previous =
              FormatTraceNumber(trace_.time.back()) + " of line " + std::to_string(last_row_line_);
          Fail("time", value == trace_.time.back()
                           ? "time " + FormatTraceNumber(value) + " repeats the time " + previous +
                                 "; times must be strictly increasing"
                           : "time " + FormatTraceNumber(value) + " is before the time " +
                                 previous + "; times must be strictly increasing");
        }
        trace_.time.push_back(value);
      } else {
        trace_.channels[col - 1].values.push_back(value);
      }
    }
    if (pos <= line.size()) {
      const size_t fields = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      Fail("header", "the row has " + Plural(fields, "value") + ", but the header names only " +
                         Plural(columns_.size(), "column") +
                         " (a name missing in the header, or an extra value in the row)");
    }
    ++rows_;
    last_row_line_ = line_;
  }

  double Number(std::string_view field, const std::string& column) const {
    const std::string_view text = TrimBlanks(field);
    if (text.empty()) Fail(column, "empty value: every row needs a number in each column");
    std::string_view digits = text;
    if (digits.front() == '+' && digits.size() > 1 && digits[1] != '-') digits.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value,
                                              std::chars_format::general);
    if (error == std::errc::result_out_of_range && end == digits.data() + digits.size())
      Fail(column, "number out of the range of a double: " + QuoteCsvField(text));
    if (error != std::errc() || end != digits.data() + digits.size())
      Fail(column, "not a number: " + QuoteCsvField(text));
    if (!std::isfinite(value))
      Fail(column, "NaN and infinite values are not allowed: " + QuoteCsvField(text));
    return value;
  }

  const std::string& file_;
  const TraceCsvOptions& options_;
  Trace trace_;
  std::vector<TraceColumn> columns_;
  size_t line_ = 0;           // 1-based number of the current line
  size_t rows_ = 0;           // data rows read
  size_t last_row_line_ = 0;  // line of the last data row
};

}  // namespace

Trace ParseTraceCsv(std::string_view text, const std::string& name,
                    const TraceCsvOptions& options) {
  BufferLines lines(text);
  return TraceCsvParser(name, options).Parse(lines);
}

Trace ReadTraceCsv(const std::string& path, const TraceCsvOptions& options) {
  namespace fs = std::filesystem;
  RequireRegularFile(path, "trace file", "CSV");
  std::error_code ec;
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > options.max_file_bytes)
    throw InputError(path, "",
                     "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(options.max_file_bytes) +
                         " for a trace (TraceCsvOptions::max_file_bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  FileLines lines(in, path);
  return TraceCsvParser(path, options).Parse(lines);
}

}  // namespace wt
