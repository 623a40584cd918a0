#include "vehicle/vehicle_schema.h"

#include <set>

#include "base/errors.h"

namespace wt {
namespace {

// One name per mass and a spring-damper pair between consecutive masses; the names are plain
// and unique (they name CSV columns and summary keys).
void CheckMassChain(const VehicleParams& v, const std::string& source) {
  if (v.masses.empty()) throw InputError(source, "vehicle.masses", "at least one mass is needed");
  RequireListSize(v.names, v.masses.size(), source, "vehicle.names", "one per mass");
  RequireListSize(v.stiffness, v.masses.size() - 1, source, "vehicle.stiffness",
                  "one between each pair of masses");
  RequireListSize(v.damping, v.masses.size() - 1, source, "vehicle.damping",
                  "one between each pair of masses");
  for (size_t i = 0; i < v.names.size(); ++i)
    RequirePlainName(v.names[i], source, "vehicle.names[" + std::to_string(i) + "]", false);
  std::set<std::string> names(v.names.begin(), v.names.end());
  if (names.size() != v.names.size())
    throw InputError(source, "vehicle.names", "names must be unique");
}

Schema<VehicleParams> MakeVehicleSchema() {
  Schema<VehicleParams> s;
  using V = VehicleParams;
  s.TextList(
      "names",
      "Names of the masses, bottom (contact mass) up, unique; letters, digits, '_' and '-' "
      "(they name CSV columns and summary keys).",
      [](V & v) -> auto& { return v.names; });
  s.RealList(
      "masses", "kg", Range::Positive(), "Masses m_bg1 (in contact), m_bg2, ..., bottom up.",
      [](V & v) -> auto& { return v.masses; });
  s.RealList(
      "stiffness", "N/m", Range::Positive(),
      "Springs between consecutive masses, bottom up (k_bg12, k_bg23, k_bg34).",
      [](V & v) -> auto& { return v.stiffness; });
  s.RealList(
      "damping", "N s/m", Range::NonNegative(),
      "Dampers in parallel with those springs (C_bg2, C_bg3, C_bg4).",
      [](V & v) -> auto& { return v.damping; });
  s.Real(
      "contact_damping", "N s/m", Range::NonNegative(),
      "C_bg1, damper of the contact mass (see vehicle.contact_damper).",
      [](V & v) -> auto& { return v.contact_damping; });
  s.Choice<ContactDamperMode>(
      "contact_damper",
      {{"contact", ContactDamperMode::kContact}, {"none", ContactDamperMode::kNone}},
      "Reading of C_bg1: 'contact' = in parallel with the contact spring, acting only while in "
      "contact; 'none' = ignored.",
      [](V & v) -> auto& { return v.contact_damper; });
  s.Real(
      "speed_kmh", "km/h", Range{0.0, 1000.0, true, false},
      "Running speed V (at most 1000 km/h: faster than any railway vehicle is a typo).",
      [](V & v) -> auto& { return v.speed_kmh; });
  s.Real(
      "start_position", "m", Range::NonNegative(),
      "Wheel centre position at t = 0, from the first sleeper.",
      [](V & v) -> auto& { return v.start_position; });
  s.AddRule("mass chain lists and names", {"masses", "names", "stiffness", "damping"},
            CheckMassChain);
  return s;
}

}  // namespace

const Schema<VehicleParams>& VehicleSchema() {
  static const Schema<VehicleParams> schema = MakeVehicleSchema();
  return schema;
}

}  // namespace wt
