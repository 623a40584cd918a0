// --range KEY=FROM:TO:STEP.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/commands.h"

namespace wt {
namespace {

std::vector<double> Values(const std::string& text, std::string* key = nullptr) {
  std::string ignored;
  return ParseRange(text, key ? key : &ignored);
}

TEST(CliParseRange, AscendingRangeIncludesBothEnds) {
  std::string key;
  EXPECT_EQ(Values("vehicle.speed_kmh=40:80:20", &key), (std::vector<double>{40, 60, 80}));
  EXPECT_EQ(key, "vehicle.speed_kmh");
}

TEST(CliParseRange, DescendingRangeAndIndexedKey) {
  std::string key;
  EXPECT_EQ(Values("track.support.ballast_stiffness[0]=1:0:-0.25", &key),
            (std::vector<double>{1, 0.75, 0.5, 0.25, 0}));
  EXPECT_EQ(key, "track.support.ballast_stiffness[0]");
}

TEST(CliParseRange, DecimalStepsGiveTheDecimalValues) {
  const std::vector<double> values = Values("x=0:1:0.1");
  ASSERT_EQ(values.size(), 11u);
  EXPECT_EQ(values[3], 0.3);  // not 0.30000000000000004
  EXPECT_EQ(values[7], 0.7);
  EXPECT_EQ(values.back(), 1.0);
}

TEST(CliParseRange, StopsBeforeTheEndWhenTheStepDoesNotReachIt) {
  EXPECT_EQ(Values("x=0:1:0.3"), (std::vector<double>{0, 0.3, 0.6, 0.9}));
  EXPECT_EQ(Values("x=5:5:1"), (std::vector<double>{5}));
}

std::string RangeError(const std::string& text) {
  try {
    Values(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--range");
    return e.reason();
  }
  ADD_FAILURE() << text << " was accepted";
  return "";
}

TEST(CliParseRange, MalformedRangesAreInputErrors) {
  EXPECT_EQ(RangeError("x=1:2"), "expected KEY=FROM:TO:STEP");
  EXPECT_EQ(RangeError("x"), "expected KEY=FROM:TO:STEP");
  EXPECT_EQ(RangeError("=1:2:1"), "expected KEY=FROM:TO:STEP");
  EXPECT_EQ(RangeError("x=1:2:0"), "STEP must be non-zero and go from FROM towards TO");
  EXPECT_EQ(RangeError("x=2:1:1"), "STEP must be non-zero and go from FROM towards TO");
  EXPECT_EQ(RangeError("x=a:2:1"), "'a' is not a number");
  EXPECT_EQ(RangeError("x=1:inf:1"), "'inf' is not a number");
  EXPECT_EQ(RangeError("x=1:2:1:4"), "expected KEY=FROM:TO:STEP");  // four parts
  EXPECT_EQ(RangeError("x=0:1e6:1"), "more than 100000 values");
}

}  // namespace
}  // namespace wt
