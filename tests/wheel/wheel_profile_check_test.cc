// WheelProfile::CheckParameters, the cheap check a case validation runs, refuses exactly what
// the constructor refuses, with the same key and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"
#include "wheel/defects.h"  // tests/wheel
#include "wheel/wheel_profile.h"

namespace wt {
namespace {

struct Outcome {
  std::optional<std::string> where, reason;
};

Outcome Construct(double radius, const WheelDefect& defect, int harmonics) {
  try {
    const WheelProfile profile(radius, defect, harmonics);
  } catch (const InputError& e) {
    return {e.where(), e.reason()};
  }
  return {};
}

Outcome Check(double radius, const WheelDefect& defect, int harmonics) {
  try {
    WheelProfile::CheckParameters(radius, defect, harmonics);
  } catch (const InputError& e) {
    return {e.where(), e.reason()};
  }
  return {};
}

TEST(WheelProfileCheck, RefusesWhatTheConstructorRefusesWithTheSameMessage) {
  const double r = 0.495;
  const std::vector<WheelDefect> defects = {WheelDefect{},
                                            test::ChordFlat(0.05),
                                            test::ChordFlat(0.0),
                                            test::ChordFlat(1.0),
                                            test::ChordFlat(0.8),
                                            test::ChordFlat(0.69),
                                            test::HaversineFlat(0.1, 1e-3),
                                            test::HaversineFlat(0.8, 1e-3),
                                            test::HaversineFlat(0.1, 0.0),
                                            test::HaversineFlat(0.1, 0.06),
                                            test::DefectTable({-0.1, 0.1}, {-1e-3, 0.0}),
                                            test::DefectTable({0.0}, {0.0}),
                                            test::DefectTable({-0.1, 0.1}, {0.0}),
                                            test::DefectTable({0.1, -0.1}, {0.0, 0.0}),
                                            test::DefectTable({-4.0, 0.1}, {0.0, 0.0}),
                                            test::DefectTable({-0.1, 0.1}, {0.0, 0.06})};
  int refused = 0;
  for (size_t i = 0; i < defects.size(); ++i) {
    SCOPED_TRACE("defect " + std::to_string(i));
    const Outcome built = Construct(r, defects[i], 50), checked = Check(r, defects[i], 50);
    EXPECT_EQ(checked.where, built.where);
    EXPECT_EQ(checked.reason, built.reason);
    refused += built.where.has_value();
  }
  EXPECT_GE(refused, 10);  // most of the list is an impossible defect
  for (const auto& [radius, harmonics] :
       std::vector<std::pair<double, int>>{{-1.0, 50}, {NAN, 50}, {r, 0}, {r, 6000}}) {
    const Outcome built = Construct(radius, WheelDefect{}, harmonics);
    const Outcome checked = Check(radius, WheelDefect{}, harmonics);
    ASSERT_TRUE(built.where.has_value());
    EXPECT_EQ(checked.where, built.where);
    EXPECT_EQ(checked.reason, built.reason);
  }
}

}  // namespace
}  // namespace wt
