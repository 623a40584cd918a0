#include "track/track_schema.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/errors.h"
#include "base/format.h"
#include "integration/second_order_system.h"

namespace wt {
namespace {

// Support stiffnesses: at most 1e12 N/m, five times a 1 m cube of steel (E A / L = 2.1e11):
// a larger value is a typo, and it leaves the contact iteration without a solution.
const Range kStiffnessRange = Range::Closed(0.0, 1e12);

Schema<RailParams> MakeRailSchema() {
  Schema<RailParams> s;
  using R = RailParams;
  // Eqs. (1)-(3).
  s.Real(
      "youngs_modulus", "Pa", Range::Positive(), "Elastic modulus of the rail E_R.",
      [](R & r) -> auto& { return r.youngs_modulus; });
  s.Real(
      "second_moment", "m^4", Range::Positive(), "Second moment of area J_R about Y.",
      [](R & r) -> auto& { return r.second_moment; });
  s.Real(
      "mass_per_length", "kg/m", Range::Positive(),
      "Rail mass per metre m_R (rho_R A_R = 64.9 for R65).",
      [](R & r) -> auto& { return r.mass_per_length; });
  s.Real(
      "poisson_ratio", "-", Range{0.0, 0.5, false, true},
      "Poisson's ratio of the rail nu_R (contact stiffness, eq. 8).",
      [](R & r) -> auto& { return r.poisson_ratio; });
  s.Real(
      "axial_force", "N", Range::Any(), "Axial force F_a, tension positive (eq. 3).",
      [](R & r) -> auto& { return r.axial_force; });
  s.Real(
      "foundation_stiffness", "N/m^2", Range::NonNegative(),
      "Continuous elastic foundation k_S (eq. 3); 0 in the paper case.",
      [](R & r) -> auto& { return r.foundation_stiffness; });
  s.Real(
      "foundation_damping", "N s/m^2", Range::NonNegative(),
      "Viscous damping of the continuous foundation.",
      [](R & r) -> auto& { return r.foundation_damping; });
  s.Choice<RailEnd>(
      "end_condition",
      {{"free", RailEnd::kFree}, {"pinned", RailEnd::kPinned}, {"clamped", RailEnd::kClamped}},
      "Boundary condition at both rail ends.", [](R & r) -> auto& { return r.end_condition; });
  return s;
}

std::shared_ptr<const Schema<SupportOverride>> OverrideSchema() {
  auto s = std::make_shared<Schema<SupportOverride>>();
  using O = SupportOverride;
  s->IntegerList(
      "sleepers", Range::AtLeast(1), "Sleepers (1-based) that take these values.",
      [](O & o) -> auto& { return o.sleepers; });
  s->OptionalReal(
      "pad_stiffness", "N/m", kStiffnessRange, "Pad stiffness.",
      [](O & o) -> auto& { return o.pad_stiffness; });
  s->OptionalReal(
      "pad_damping", "N s/m", Range::NonNegative(), "Pad damping.",
      [](O & o) -> auto& { return o.pad_damping; });
  s->OptionalReal(
      "sleeper_mass", "kg", Range::Positive(), "Sleeper mass.",
      [](O & o) -> auto& { return o.sleeper_mass; });
  s->OptionalRealList(
      "ballast_mass", "kg", Range::Positive(), "Ballast layer masses, top down.",
      [](O & o) -> auto& { return o.ballast_mass; });
  s->OptionalRealList(
      "ballast_stiffness", "N/m", kStiffnessRange,
      "Vertical stiffnesses sleeper-layer 1, ..., layer L-ground. A voided "
      "(hanging) sleeper has a small first value.",
      [](O & o) -> auto& { return o.ballast_stiffness; });
  s->OptionalRealList(
      "ballast_damping", "N s/m", Range::NonNegative(), "Vertical dampings, same pairs.",
      [](O & o) -> auto& { return o.ballast_damping; });
  s->OptionalRealList(
      "shear_stiffness", "N/m", kStiffnessRange, "Shear stiffness to the next sleeper's layers.",
      [](O & o) -> auto& { return o.shear_stiffness; });
  s->OptionalRealList(
      "shear_damping", "N s/m", Range::NonNegative(), "Shear damping to the next sleeper's layers.",
      [](O & o) -> auto& { return o.shear_damping; });
  return s;
}

// The ballast columns of eqs. (4)-(5): L layers take L+1 vertical and L shear values.
void CheckSupportLists(const SupportParams& s, bool discrete_supports, const std::string& source) {
  const size_t layers = s.ballast_mass.size();
  if (layers == 0)
    throw InputError(source, "track.support.ballast_mass", "at least one ballast layer is needed");
  RequireListSize(s.ballast_stiffness, layers + 1, source, "track.support.ballast_stiffness",
                  "one per layer plus the ground");
  RequireListSize(s.ballast_damping, layers + 1, source, "track.support.ballast_damping",
                  "one per layer plus the ground");
  RequireListSize(s.shear_stiffness, layers, source, "track.support.shear_stiffness",
                  "one per layer");
  RequireListSize(s.shear_damping, layers, source, "track.support.shear_damping", "one per layer");
  if (s.ballast_stiffness.back() <= 0.0 && discrete_supports)
    throw InputError(source, "track.support.ballast_stiffness",
                     "the last layer must rest on the ground with a stiffness > 0");
}

void CheckOverride(const SupportOverride& o, const TrackParams& track, const std::string& key,
                   const std::string& source) {
  const size_t layers = track.support.ballast_mass.size();
  if (o.sleepers.empty()) throw InputError(source, key + ".sleepers", "list at least one sleeper");
  for (int sl : o.sleepers)
    if (sl > track.sleepers)
      throw InputError(source, key + ".sleepers",
                       "sleeper " + std::to_string(sl) + " does not exist (the track has " +
                           std::to_string(track.sleepers) + ")");
  if (o.ballast_mass)
    RequireListSize(*o.ballast_mass, layers, source, key + ".ballast_mass", "one per layer");
  if (o.ballast_stiffness)
    RequireListSize(*o.ballast_stiffness, layers + 1, source, key + ".ballast_stiffness",
                    "one per layer plus the ground");
  if (o.ballast_damping)
    RequireListSize(*o.ballast_damping, layers + 1, source, key + ".ballast_damping",
                    "one per layer plus the ground");
  if (o.shear_stiffness)
    RequireListSize(*o.shear_stiffness, layers, source, key + ".shear_stiffness", "one per layer");
  if (o.shear_damping)
    RequireListSize(*o.shear_damping, layers, source, key + ".shear_damping", "one per layer");
  if (o.ballast_stiffness && o.ballast_stiffness->back() <= 0.0 && track.discrete_supports)
    throw InputError(source, key + ".ballast_stiffness",
                     "the last layer must rest on the ground with a stiffness > 0");
}

void CheckSupports(const TrackParams& track, const std::string& source) {
  CheckSupportLists(track.support, track.discrete_supports, source);
  for (size_t i = 0; i < track.overrides.size(); ++i)
    CheckOverride(track.overrides[i], track, "track.sleeper_override[" + std::to_string(i) + "]",
                  source);
}

void DeclareSupport(Schema<TrackParams>& s) {
  using T = TrackParams;
  s.Real(
      "support.pad_stiffness", "N/m", kStiffnessRange, "Pad stiffness k_pad, rail to sleeper.",
      [](T & t) -> auto& { return t.support.pad_stiffness; });
  s.Real(
      "support.pad_damping", "N s/m", Range::NonNegative(), "Pad damping C_pad.",
      [](T & t) -> auto& { return t.support.pad_damping; });
  s.Real(
      "support.sleeper_mass", "kg", Range::Positive(), "Sleeper mass per rail seat m_sl.",
      [](T & t) -> auto& { return t.support.sleeper_mass; });
  s.RealList(
      "support.ballast_mass", "kg", Range::Positive(),
      "Ballast / sub-ballast block masses m_s1..m_sL under each sleeper, top down; the "
      "length sets the number of layers L.",
      [](T & t) -> auto& { return t.support.ballast_mass; });
  s.RealList(
      "support.ballast_stiffness", "N/m", kStiffnessRange,
      "Vertical stiffnesses k_s01 (sleeper-layer 1), k_s12, ..., k_sL(L+1) (layer "
      "L-ground): L+1 values.",
      [](T & t) -> auto& { return t.support.ballast_stiffness; });
  s.RealList(
      "support.ballast_damping", "N s/m", Range::NonNegative(),
      "Vertical dampings C_s01, ..., same pairs: L+1 values.",
      [](T & t) -> auto& { return t.support.ballast_damping; });
  s.RealList(
      "support.shear_stiffness", "N/m", kStiffnessRange,
      "Shear stiffness k_s11..k_sLL between the same layer of neighbouring columns: L "
      "values.",
      [](T & t) -> auto& { return t.support.shear_stiffness; });
  s.RealList(
      "support.shear_damping", "N s/m", Range::NonNegative(),
      "Shear damping C_s11..C_sLL, same pairs: L values.",
      [](T & t) -> auto& { return t.support.shear_damping; });
}

Schema<TrackParams> MakeTrackSchema() {
  Schema<TrackParams> s;
  using T = TrackParams;
  // Layout and supports (eqs. 4-5).
  s.Integer(
      "sleepers", Range::Closed(2, 100000),
      "Number of sleepers; the rail spans from the first to the last.",
      [](T & t) -> auto& { return t.sleepers; });
  s.Real(
      "sleeper_spacing", "m", Range::Positive(), "Sleeper spacing L_p.",
      [](T & t) -> auto& { return t.sleeper_spacing; });
  s.Integer(
      "elements_per_bay", Range::Closed(1, 1000),
      "Beam elements between two sleepers. The contact zone (2 contact.zone_half_width) may "
      "touch at most " +
          std::to_string(MaxContactElements()) + " elements.",
      [](T & t) -> auto& { return t.elements_per_bay; });
  s.Bool(
      "discrete_supports",
      "Model pads, sleepers and ballast columns; false leaves the rail on its continuous "
      "foundation only.",
      [](T & t) -> auto& { return t.discrete_supports; });
  s.Bool(
      "self_weight",
      "Apply gravity to rail, sleepers and ballast (false: displacements are relative to the "
      "track settled under its own weight).",
      [](T & t) -> auto& { return t.self_weight; });
  DeclareSupport(s);
  s.Tables<SupportOverride>(
      "sleeper_override",
      "Values that replace track.support at some sleepers (a voided or stiff sleeper, a "
      "transition). Later entries win.",
      OverrideSchema(), [](T & t) -> auto& { return t.overrides; });
  s.AddRule("ballast lists and sleeper overrides",
            {"support", "sleeper_override", "sleepers", "discrete_supports"}, CheckSupports);
  return s;
}

}  // namespace

int MaxContactElements() { return (LocalNonlinearity::kMaxDofs - 1) / 2 - 1; }

const Schema<RailParams>& RailSchema() {
  static const Schema<RailParams> schema = MakeRailSchema();
  return schema;
}

const Schema<TrackParams>& TrackSchema() {
  static const Schema<TrackParams> schema = MakeTrackSchema();
  return schema;
}

void CheckRailBuckling(const RailParams& rail, const TrackParams& track,
                       const std::string& source) {
  if (rail.axial_force >= 0.0) return;                              // tension
  const double bending = rail.youngs_modulus * rail.second_moment;  // E_R J_R, N m^2
  // The rail's lowest buckling loads: the Euler load of one bay pinned at its sleepers,
  // pi^2 EJ / L^2, and that of a beam on an elastic foundation of modulus k_f, 2 sqrt(k_f EJ)
  // (Hetenyi), with k_f the continuous foundation plus the discrete supports' series stiffness
  // (pad and ballast layers to the ground) per sleeper spacing.
  constexpr double kPi = 3.14159265358979323846;
  const double bay = track.sleeper_spacing;
  double foundation = rail.foundation_stiffness;
  if (track.discrete_supports) {
    // Springs in series to the ground; a zero one disconnects the support.
    bool connected = track.support.pad_stiffness > 0;
    double compliance = connected ? 1.0 / track.support.pad_stiffness : 0.0;
    for (double k : track.support.ballast_stiffness) {
      connected = connected && k > 0;
      if (k > 0) compliance += 1.0 / k;
    }
    if (connected) foundation += 1.0 / compliance / bay;
  }
  // Without discrete supports the rail's own length is the Euler span (its ends supported).
  const double span = track.discrete_supports ? bay : (track.sleepers - 1) * bay;
  const double critical =
      std::min(2.0 * std::sqrt(foundation * bending), kPi * kPi * bending / (span * span));
  if (-rail.axial_force >= critical)
    throw InputError(source, "rail.axial_force",
                     "a compression of " + FormatSignificant(-rail.axial_force, 4) +
                         " N reaches the rail's buckling load " + FormatSignificant(critical, 4) +
                         " N (the lower of pi^2 E_R J_R / L^2 for one bay, or the whole rail "
                         "without discrete supports, and 2 sqrt(k_f E_R J_R) on its foundation); "
                         "a rail's thermal force is about 1e6 N");
}

void CheckRailFoundation(const RailParams& rail, const TrackParams& track,
                         const std::string& source) {
  if (!track.discrete_supports && rail.foundation_stiffness <= 0.0 &&
      rail.end_condition == RailEnd::kFree)
    throw InputError(source, "rail.foundation_stiffness",
                     "with track.discrete_supports = false the rail needs a foundation "
                     "stiffness > 0 or supported ends");
}

}  // namespace wt
