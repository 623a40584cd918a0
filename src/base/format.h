// Number and CSV text shared by every writer: one formatter with the few documented variants
// the outputs use (each keeps its callers' text byte for byte), and one CSV field sanitiser.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace wt {

// The shortest text that reads back to exactly `value` (std::to_chars): "0.1", "5e-06", "60",
// "-0", "inf", "nan". Sweep values, case keys written back as text, JSON numbers.
std::string FormatShortest(double value);
void AppendShortest(std::string* out, double value);

// `digits` significant digits in the printf %g style (std::to_chars general): with 9 digits
// "0.123456789", "1.5e-05", "200"; with 6 digits "1.23457e+07". The CSV columns use 9 digits
// (kCsvDigits), which round-trips every single-precision-meaningful figure of a trace.
inline constexpr int kCsvDigits = 9;
std::string FormatSignificant(double value, int digits);
void AppendSignificant(std::string* out, double value, int digits);

// Whole numbers of moderate size (|value| <= 1e6) in full ("100000", not "1e+05"), every
// other value as FormatShortest: the schema's ranges and defaults in messages and docs.
std::string FormatWholeOrShortest(double value);

// `value` rounded to `digits` significant digits: the double that the %g text of
// FormatSignificant(value, digits) reads back to; -0 becomes 0, non-finite values are kept.
// digits <= 0 returns `value` unchanged.
double RoundToSignificant(double value, int digits);

// `text` as one unquoted CSV field: every byte of `replaced` (by default the separator, the
// line breaks and the quote) becomes ';'. The readers of our CSVs split on ',' without quoting.
std::string CsvSafeField(std::string_view text, std::string_view replaced = ",\n\r\"");

// Levenshtein distance (insertions, deletions, substitutions) between two names, for the
// "did you mean" hints of unknown keys and variables.
size_t EditDistance(const std::string& a, const std::string& b);

// `text` on one line, as error messages are printed: line breaks become spaces, trailing
// spaces go.
std::string OneLine(std::string text);

}  // namespace wt
