// Wheel defects for the wheel tests: a chord flat, a haversine flat, a radius table.
#pragma once

#include <utility>
#include <vector>

#include "wheel/wheel_profile.h"

namespace wt::test {

inline WheelDefect ChordFlat(double length) {
  WheelDefect defect;
  defect.type = DefectType::kChordFlat;
  defect.length = length;
  return defect;
}

inline WheelDefect HaversineFlat(double length, double depth) {
  WheelDefect defect;
  defect.type = DefectType::kHaversineFlat;
  defect.length = length;
  defect.depth = depth;
  return defect;
}

inline WheelDefect DefectTable(std::vector<double> angle, std::vector<double> deviation) {
  WheelDefect defect;
  defect.type = DefectType::kTable;
  defect.table_angle = std::move(angle);
  defect.table_deviation = std::move(deviation);
  return defect;
}

}  // namespace wt::test
