// Typed edits of a case (Schema<Case>::RealSlot) and the validation of only the rules an edit
// concerns: for every real value of a case, an edit the full validation refuses is refused by
// the partial one with the same message, and one it accepts is accepted.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "model/case_io.h"

namespace wt {
namespace {

std::optional<std::string> FullError(const Case& c) {
  try {
    ValidateCase(c, "case.toml");
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

std::optional<std::string> PartialError(const Case& c, const std::string& path) {
  try {
    ValidateChangedFields(c, {path}, "case.toml");
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

// Every real value of `base` (reals and each list element), set to values around and far from
// its own, within its range.
void ExpectPartialAgreesWithFull(const Case& base) {
  ASSERT_EQ(FullError(base), std::nullopt);
  int refused = 0, edits = 0;
  for (const auto& field : CaseSchema().fields()) {
    if (!field.real_ref) continue;
    Case probe = base;
    const bool list = field.kind == "real list";
    std::vector<std::string> paths;
    if (!list) paths.push_back(field.key);
    for (size_t i = 0; list && field.real_ref(probe, i); ++i)
      paths.push_back(field.key + "[" + std::to_string(i) + "]");
    for (const std::string& path : paths) {
      const auto slot = CaseSchema().FindReal(path);
      ASSERT_TRUE(slot) << path;
      const double value = *slot->In(probe);
      for (double candidate : {0.0, -1.0, 1e-3 * value, 0.5 * value, 2.0 * value, 1e3 * value,
                               1e6 * value, value + 1.0, 1e9}) {
        if (!field.value_range.Contains(candidate)) continue;
        Case edited = base;
        slot->Set(edited, candidate, "case.toml");
        SCOPED_TRACE(path + " = " + std::to_string(candidate));
        EXPECT_EQ(PartialError(edited, path), FullError(edited));
        refused += FullError(edited).has_value();
        ++edits;
      }
    }
  }
  EXPECT_GT(refused, 0) << "no edit broke a rule: the comparison shows nothing";
  EXPECT_GT(edits, refused);
}

TEST(CaseEdit, PartialValidationAgreesWithTheFullOneOnTheDefaultCase) {
  ExpectPartialAgreesWithFull(Case{});
}

TEST(CaseEdit, PartialValidationAgreesWithTheFullOneOnThePaperCase) {
  ExpectPartialAgreesWithFull(
      LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml"));
}

TEST(CaseEdit, SetChecksTheRangeWithTheDecodersWording) {
  Case c;
  const auto slot = CaseSchema().FindReal("track.support.ballast_stiffness[1]");
  ASSERT_TRUE(slot);
  slot->Set(c, 2.5e8, "spec.toml");
  EXPECT_EQ(c.track.support.ballast_stiffness[1], 2.5e8);
  try {
    slot->Set(c, -1.0, "spec.toml");
    ADD_FAILURE() << "a negative stiffness was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "track.support.ballast_stiffness[1]");
    EXPECT_EQ(e.reason(), "must be [0, 1e+12], got -1");
  }
  EXPECT_EQ(c.track.support.ballast_stiffness[1], 2.5e8);  // unchanged by the refused edit
}

TEST(CaseEdit, FindRealResolvesOnlyRealValues) {
  Case c;
  EXPECT_TRUE(CaseSchema().FindReal("wheel.radius"));
  EXPECT_FALSE(CaseSchema().FindReal("track.sleepers"));  // an integer
  EXPECT_FALSE(CaseSchema().FindReal("no.such.key"));
  EXPECT_FALSE(CaseSchema().FindReal("vehicle.masses[x]"));
  const auto past_end = CaseSchema().FindReal("vehicle.masses[4]");
  ASSERT_TRUE(past_end);
  EXPECT_EQ(past_end->In(c), nullptr);  // the default chain has 4 masses
  EXPECT_EQ(*CaseSchema().FindReal("vehicle.masses[3]")->In(c), 8743.0);
}

}  // namespace
}  // namespace wt
