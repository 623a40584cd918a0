#include "base/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

namespace wt {

namespace {

// Enough for any double in either form (the longest shortest text is 24 bytes).
constexpr size_t kNumberBuffer = 64;

}  // namespace

void AppendShortest(std::string* out, double value) {
  char buffer[kNumberBuffer];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, end);
}

std::string FormatShortest(double value) {
  std::string text;
  AppendShortest(&text, value);
  return text;
}

void AppendSignificant(std::string* out, double value, int digits) {
  char buffer[kNumberBuffer];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, digits);
  out->append(buffer, end);
}

std::string FormatSignificant(double value, int digits) {
  std::string text;
  AppendSignificant(&text, value, digits);
  return text;
}

std::string FormatWholeOrShortest(double value) {
  if (value == std::trunc(value) && std::abs(value) <= 1e6)
    return std::to_string(static_cast<long long>(value));
  return FormatShortest(value);
}

double RoundToSignificant(double value, int digits) {
  if (!std::isfinite(value) || digits <= 0) return value;
  if (value == 0) return 0.0;  // no -0
  char buffer[kNumberBuffer];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, digits);
  double rounded = value;
  std::from_chars(buffer, end, rounded);
  return rounded;
}

std::string CsvSafeField(std::string_view text, std::string_view replaced) {
  std::string field(text);
  for (char& ch : field)
    if (replaced.find(ch) != std::string_view::npos) ch = ';';
  return field;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string OneLine(std::string text) {
  for (char& ch : text)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace wt
