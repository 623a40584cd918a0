#include "track/track_schema.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>

#include "base/errors.h"
#include "base/format.h"
#include "integration/second_order_system.h"
#include "track/nonlinear_supports.h"
#include "track/support_law.h"
#include "track/track_model.h"

namespace wt {
namespace {

// Support stiffnesses: at most 1e12 N/m, five times a 1 m cube of steel (E A / L = 2.1e11):
// a larger value is a typo, and it leaves the contact iteration without a solution.
const Range kStiffnessRange = Range::Closed(0.0, 1e12);

const std::vector<std::pair<std::string, SupportLawKind>> kPadLaws = {
    {"linear", SupportLawKind::kLinear},
    {"tensionless", SupportLawKind::kTensionless},
    {"bilinear", SupportLawKind::kBilinear},
    {"table", SupportLawKind::kTable}};
const std::vector<std::pair<std::string, SupportLawKind>> kBallastLaws = {
    {"linear", SupportLawKind::kLinear}, {"tensionless", SupportLawKind::kTensionless}};

// The doc strings of the nonlinear keys, shared by track.support and the overrides.
const char* const kPadGapDoc =
    "Clearance before the pad carries load (a loose rail seat): no force until the compression "
    "exceeds it; > 0 makes the pad one-sided.";
const char* const kPadLawDoc =
    "Force-compression law of the pad: linear (pulls and pushes), tensionless (cannot pull), "
    "bilinear (pad_stiffness up to pad_knee, then pad_stiffness_beyond_knee) or table "
    "(pad_table_compression, pad_table_force).";
const char* const kPadKneeDoc = "Compression at the knee of a bilinear pad.";
const char* const kPadBeyondDoc =
    "Pad stiffness beyond the knee of a bilinear pad (> pad_stiffness: stiffening).";
const char* const kPadTableCompressionDoc =
    "Compressions of the table pad's curve, increasing; (0, 0) is its first point.";
const char* const kPadTableForceDoc =
    "Forces at pad_table_compression, increasing; beyond the last point the last slope holds.";
const char* const kBallastGapDoc =
    "Clearances of the L+1 ballast springs (k_s01 ... subgrade); a gap > 0 under the sleeper "
    "(first value) is a hanging sleeper over a void. Empty: no gaps.";
const char* const kBallastLawDoc =
    "Laws of the L+1 ballast springs: linear or tensionless (the layer may lift off). Empty: "
    "all linear.";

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
  s->OptionalReal(
      "pad_gap", "m", Range::NonNegative(), kPadGapDoc, [](O & o) -> auto& { return o.pad_gap; });
  s->OptionalChoice<SupportLawKind>(
      "pad_law", kPadLaws, kPadLawDoc, [](O & o) -> auto& { return o.pad_law; });
  s->OptionalReal(
      "pad_knee", "m", Range::Positive(), kPadKneeDoc, [](O & o) -> auto& { return o.pad_knee; });
  s->OptionalReal(
      "pad_stiffness_beyond_knee", "N/m", kStiffnessRange, kPadBeyondDoc,
      [](O & o) -> auto& { return o.pad_stiffness_beyond_knee; });
  s->OptionalRealList(
      "pad_table_compression", "m", Range::Positive(), kPadTableCompressionDoc,
      [](O & o) -> auto& { return o.pad_table_compression; });
  s->OptionalRealList(
      "pad_table_force", "N", Range::Positive(), kPadTableForceDoc,
      [](O & o) -> auto& { return o.pad_table_force; });
  s->OptionalRealList(
      "ballast_gap", "m", Range::NonNegative(), kBallastGapDoc,
      [](O & o) -> auto& { return o.ballast_gap; });
  s->OptionalChoiceList<SupportLawKind>(
      "ballast_law", kBallastLaws, kBallastLawDoc, [](O & o) -> auto& { return o.ballast_law; });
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

// A table's lists: as long as each other, increasing (a force-compression curve is monotone).
void CheckPadTable(const std::vector<double>& compression, const std::vector<double>& force,
                   const std::string& key, const std::string& source) {
  if (compression.size() != force.size())
    throw InputError(source, key + "pad_table_force",
                     "expected " + std::to_string(compression.size()) +
                         " values (one per pad_table_compression), got " +
                         std::to_string(force.size()));
  for (const auto& [values, name, unit] : {std::tuple{&compression, "pad_table_compression", " m"},
                                           std::tuple{&force, "pad_table_force", " N"}})
    for (size_t i = 1; i < values->size(); ++i)
      if (!((*values)[i] > (*values)[i - 1]))
        throw InputError(source, key + name,
                         "not increasing at entry " + std::to_string(i) + " (" +
                             FormatSignificant((*values)[i], 6) + unit + " after " +
                             FormatSignificant((*values)[i - 1], 6) + unit +
                             "): the force-compression curve must be monotone");
}

// The per-layer lists of the nonlinear ballast springs: empty or L+1 values (a law on a layer
// that does not exist is refused here).
template <class T>
void CheckBallastLawList(const std::vector<T>& values, size_t layers, const std::string& key,
                         const std::string& source) {
  if (!values.empty())
    RequireListSize(
        values, layers + 1, source, key,
        "one per ballast spring: " + std::to_string(layers) + " layers and the subgrade, or none");
}

// The merged values of one sleeper (`key`: the section that set them): the law's own values.
void CheckLawValues(const SupportParams& p, const std::string& key, const std::string& source) {
  if (p.pad_law == SupportLawKind::kBilinear && !(p.pad_knee > 0.0))
    throw InputError(source, key + "pad_knee", "a bilinear pad needs a knee > 0");
  if (p.pad_law == SupportLawKind::kBilinear && !(p.pad_stiffness_beyond_knee > 0.0))
    throw InputError(source, key + "pad_stiffness_beyond_knee",
                     "a bilinear pad needs a stiffness beyond the knee > 0");
  if (p.pad_law == SupportLawKind::kTable && p.pad_table_compression.empty())
    throw InputError(source, key + "pad_table_compression",
                     "a table pad needs at least one point of its curve");
  CheckPadTable(p.pad_table_compression, p.pad_table_force, key, source);
}

// A sleeper held by no element that can pull: its pad and the spring under it both one-sided.
bool SleeperMayFloat(const SupportParams& p) {
  const bool pad_one_sided = p.pad_gap > 0 || p.pad_law == SupportLawKind::kTensionless;
  const bool below_one_sided =
      (!p.ballast_gap.empty() && p.ballast_gap[0] > 0) ||
      (!p.ballast_law.empty() && p.ballast_law[0] == SupportLawKind::kTensionless);
  return pad_one_sided && below_one_sided;
}

void CheckSupports(const TrackParams& track, const std::string& source) {
  CheckSupportLists(track.support, track.discrete_supports, source);
  const size_t layers = track.support.ballast_mass.size();
  CheckBallastLawList(track.support.ballast_gap, layers, "track.support.ballast_gap", source);
  CheckBallastLawList(track.support.ballast_law, layers, "track.support.ballast_law", source);
  for (size_t i = 0; i < track.overrides.size(); ++i) {
    const std::string key = "track.sleeper_override[" + std::to_string(i) + "]";
    const SupportOverride& o = track.overrides[i];
    CheckOverride(o, track, key, source);
    if (o.ballast_gap) CheckBallastLawList(*o.ballast_gap, layers, key + ".ballast_gap", source);
    if (o.ballast_law) CheckBallastLawList(*o.ballast_law, layers, key + ".ballast_law", source);
  }
  if (!track.discrete_supports) return;
  // The merged values of each sleeper, named after the last override that touches it; the local
  // unknowns of its nonlinear elements (rail, sleeper, layers: each once per column).
  int local_unknowns = 0;
  for (int s = 0; s < track.sleepers; ++s) {
    std::string key = "track.support.";
    for (size_t i = 0; i < track.overrides.size(); ++i) {
      const auto& list = track.overrides[i].sleepers;
      if (std::find(list.begin(), list.end(), s + 1) != list.end())
        key = "track.sleeper_override[" + std::to_string(i) + "].";
    }
    const SupportParams p = SupportAt(track, s);
    CheckLawValues(p, key, source);
    std::vector<bool> column(layers + 2, false);  // rail, sleeper, layer 1..L
    for (int layer = -1; layer <= static_cast<int>(layers); ++layer) {
      if (!SupportLawOf(p, layer).nonlinear()) continue;
      column[layer + 1] = true;  // the upper DOF: rail (pad), sleeper, or layer `layer`
      if (layer < static_cast<int>(layers)) column[layer + 2] = true;
    }
    local_unknowns += static_cast<int>(std::count(column.begin(), column.end(), true));
    if (local_unknowns > NonlinearSupports::MaxDofs())
      throw InputError(source, key.substr(0, key.size() - 1),
                       "the nonlinear support elements up to sleeper " + std::to_string(s + 1) +
                           " already need " + std::to_string(local_unknowns) +
                           " local unknowns; at most " +
                           std::to_string(NonlinearSupports::MaxDofs()) +
                           " fit beside the contact's: give the laws to the sleepers that need "
                           "them with track.sleeper_override");
    if (SleeperMayFloat(p))
      throw InputError(source, key + (p.pad_gap > 0 ? "pad_gap" : "pad_law"),
                       "sleeper " + std::to_string(s + 1) +
                           " hangs on a one-sided pad over a one-sided ballast spring: nothing "
                           "holds it once both open; keep one of them linear without a gap");
  }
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
  // Nonlinear elements (docs/theory.md, "Nonlinear supports"; track/support_law.h).
  s.Real(
      "support.pad_gap", "m", Range::NonNegative(), kPadGapDoc,
      [](T & t) -> auto& { return t.support.pad_gap; });
  s.Choice<SupportLawKind>(
      "support.pad_law", kPadLaws, kPadLawDoc, [](T & t) -> auto& { return t.support.pad_law; });
  s.Real(
      "support.pad_knee", "m", Range::NonNegative(), kPadKneeDoc,
      [](T & t) -> auto& { return t.support.pad_knee; });
  s.Real(
      "support.pad_stiffness_beyond_knee", "N/m", kStiffnessRange, kPadBeyondDoc,
      [](T & t) -> auto& { return t.support.pad_stiffness_beyond_knee; });
  s.RealList(
      "support.pad_table_compression", "m", Range::Positive(), kPadTableCompressionDoc,
      [](T & t) -> auto& { return t.support.pad_table_compression; });
  s.RealList(
      "support.pad_table_force", "N", Range::Positive(), kPadTableForceDoc,
      [](T & t) -> auto& { return t.support.pad_table_force; });
  s.RealList(
      "support.ballast_gap", "m", Range::NonNegative(), kBallastGapDoc,
      [](T & t) -> auto& { return t.support.ballast_gap; });
  s.ChoiceList<SupportLawKind>(
      "support.ballast_law", kBallastLaws, kBallastLawDoc,
      [](T & t) -> auto& { return t.support.ballast_law; });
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

int MaxContactElements() { return (kContactDofBudget - 1) / 2 - 1; }
static_assert(kContactDofBudget < LocalNonlinearity::kMaxDofs);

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
