// WheelProfile::CheckParameters, the cheap check a case validation runs, refuses exactly what
// the constructor refuses, with the same key and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"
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

WheelDefect Chord(double length) {
  WheelDefect d;
  d.type = DefectType::kChordFlat;
  d.length = length;
  return d;
}

WheelDefect Haversine(double length, double depth) {
  WheelDefect d;
  d.type = DefectType::kHaversineFlat;
  d.length = length;
  d.depth = depth;
  return d;
}

WheelDefect Table(std::vector<double> angle, std::vector<double> deviation) {
  WheelDefect d;
  d.type = DefectType::kTable;
  d.table_angle = std::move(angle);
  d.table_deviation = std::move(deviation);
  return d;
}

TEST(WheelProfileCheck, RefusesWhatTheConstructorRefusesWithTheSameMessage) {
  const double r = 0.495;
  const std::vector<WheelDefect> defects = {WheelDefect{},
                                            Chord(0.05),
                                            Chord(0.0),
                                            Chord(1.0),
                                            Chord(0.8),
                                            Chord(0.69),
                                            Haversine(0.1, 1e-3),
                                            Haversine(0.8, 1e-3),
                                            Haversine(0.1, 0.0),
                                            Haversine(0.1, 0.06),
                                            Table({-0.1, 0.1}, {-1e-3, 0.0}),
                                            Table({0.0}, {0.0}),
                                            Table({-0.1, 0.1}, {0.0}),
                                            Table({0.1, -0.1}, {0.0, 0.0}),
                                            Table({-4.0, 0.1}, {0.0, 0.0}),
                                            Table({-0.1, 0.1}, {0.0, 0.06})};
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
