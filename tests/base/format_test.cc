// The shared number formatter and CSV field: each variant gives the exact text its callers wrote
// before it was shared (the run folder's CSVs, sweep values, schema messages, the report's
// rounded arrays), and the shortest text reads back to the same double.
#include "base/format.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

namespace wt {
namespace {

double ReadBack(const std::string& text) {
  double value = NAN;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

TEST(FormatShortest, ReadsBackToTheSameDoubleForRandomBitPatterns) {
  std::mt19937_64 random(11);
  int checked = 0;
  while (checked < 100000) {
    const uint64_t bits = random();
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    if (!std::isfinite(value)) continue;
    ASSERT_EQ(ReadBack(FormatShortest(value)), value) << FormatShortest(value);
    ++checked;
  }
}

TEST(FormatShortest, WritesTheTextsOfTheSweepAndTheCaseWriter) {
  // cli/commands.cc ValueText, calibration/core/problem.cc Exact, io/trace_csv.cc Format.
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatShortest(5e-6), "5e-06");
  EXPECT_EQ(FormatShortest(60.0), "60");
  EXPECT_EQ(FormatShortest(140e6), "1.4e+08");  // shorter than 140000000
  EXPECT_EQ(FormatShortest(10000001), "10000001");
  EXPECT_EQ(FormatShortest(1e22), "1e+22");
  EXPECT_EQ(FormatShortest(-0.0), "-0");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::infinity()), "inf");
  std::string appended = "x=";
  AppendShortest(&appended, 0.5435);
  EXPECT_EQ(appended, "x=0.5435");
}

TEST(FormatSignificant, WritesTheTextsOfTheCsvColumns) {
  // the CSV writer (io/run_folder.cc) and the sweep figures (cli/commands.cc): 9 significant
  // digits.
  EXPECT_EQ(FormatSignificant(0.1 + 0.2, kCsvDigits), "0.3");
  EXPECT_EQ(FormatSignificant(0.123456789012, kCsvDigits), "0.123456789");
  EXPECT_EQ(FormatSignificant(1.5e-5, kCsvDigits), "1.5e-05");
  EXPECT_EQ(FormatSignificant(200.0, kCsvDigits), "200");
  EXPECT_EQ(FormatSignificant(123456789012.0, kCsvDigits), "1.23456789e+11");
  EXPECT_EQ(FormatSignificant(std::nan(""), kCsvDigits), "nan");
  // The report's old 6-digit arrays.
  EXPECT_EQ(FormatSignificant(12345678, 6), "1.23457e+07");
  std::string row = "1,";
  AppendSignificant(&row, 2.0 / 3.0, kCsvDigits);
  EXPECT_EQ(row, "1,0.666666667");
}

// The NLopt adapter's progress lines were printf's %.*g: the same text for every precision.
TEST(FormatSignificant, IsPrintfsGeneralFormat) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> exponent(-310, 310);
  char expected[64];
  for (int i = 0; i < 20000; ++i) {
    const double value = (i % 2 ? -1 : 1) * std::pow(10.0, exponent(random));
    const int digits = 1 + i % 17;
    std::snprintf(expected, sizeof(expected), "%.*g", digits, value);
    ASSERT_EQ(FormatSignificant(value, digits), expected) << digits;
  }
  for (double special : {0.0, -0.0, std::numeric_limits<double>::infinity(), 1e-320}) {
    std::snprintf(expected, sizeof(expected), "%.*g", 6, special);
    EXPECT_EQ(FormatSignificant(special, 6), expected);
  }
}

TEST(FormatWholeOrShortest, WritesTheSchemaRanges) {
  // base/schema FormatReal: whole numbers up to 1e6 in full.
  EXPECT_EQ(FormatWholeOrShortest(100000), "100000");
  EXPECT_EQ(FormatWholeOrShortest(-1000000), "-1000000");
  EXPECT_EQ(FormatWholeOrShortest(1e6), "1000000");  // FormatShortest: "1e+06"
  EXPECT_EQ(FormatWholeOrShortest(2e6), "2e+06");    // above 1e6: the shortest text
  EXPECT_EQ(FormatWholeOrShortest(1e7 + 1), "10000001");
  EXPECT_EQ(FormatWholeOrShortest(1e22), "1e+22");
  EXPECT_EQ(FormatWholeOrShortest(0.25), "0.25");
  EXPECT_EQ(FormatWholeOrShortest(1e-9), "1e-09");
}

TEST(RoundToSignificant, IsTheValueOfTheRoundedText) {
  EXPECT_EQ(RoundToSignificant(1.23456789, 6), 1.23457);
  EXPECT_EQ(RoundToSignificant(12345678, 6), 12345700.0);
  EXPECT_FALSE(std::signbit(RoundToSignificant(-0.0, 6)));
  EXPECT_TRUE(std::isnan(RoundToSignificant(NAN, 6)));
  EXPECT_EQ(RoundToSignificant(0.1 + 0.2, 0), 0.1 + 0.2);  // digits 0: unchanged
  // Rounded once, a value does not move again (the text reads back to itself).
  std::mt19937 random(3);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 10000; ++i) {
    const double value = std::pow(10.0, exponent(random));
    const double once = RoundToSignificant(value, 6);
    ASSERT_EQ(RoundToSignificant(once, 6), once) << value;
    ASSERT_EQ(FormatSignificant(once, 6), FormatSignificant(value, 6)) << value;
  }
}

TEST(CsvSafeField, ReplacesTheSeparatorsByASemicolon) {
  // cli/calibrate.cc's status column: ',', line break and quote.
  EXPECT_EQ(CsvSafeField("failed: \"a\", b\nc"), "failed: ;a;; b;c");
  EXPECT_EQ(CsvSafeField("a\r\nb"), "a;;b");  // a lone CR ends a record for many readers
  // cli/commands.cc's sweep error column: ',' and line break only.
  EXPECT_EQ(CsvSafeField("bad \"x\", y\nz", ",\n"), "bad \"x\"; y;z");
  EXPECT_EQ(CsvSafeField(""), "");
}

}  // namespace
}  // namespace wt
