#include "model/case_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "base/errors.h"
#include "contact/hertz_law.h"
#include "integration/second_order_system.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_profile.h"

namespace wt {
namespace {

// Beam elements the contact zone may touch: each node has 2 unknowns, and they and the wheel's
// must fit in the local contact solve.
constexpr int kMaxContactElements = (LocalNonlinearity::kMaxDofs - 1) / 2 - 1;

std::shared_ptr<const Schema<SupportOverride>> OverrideSchema() {
  auto s = std::make_shared<Schema<SupportOverride>>();
  using O = SupportOverride;
  s->IntegerList(
      "sleepers", Range::AtLeast(1), "Sleepers (1-based) that take these values.",
      [](O & o) -> auto& { return o.sleepers; });
  s->OptionalReal(
      "pad_stiffness", "N/m", Range::NonNegative(), "Pad stiffness.",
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
      "ballast_stiffness", "N/m", Range::NonNegative(),
      "Vertical stiffnesses sleeper-layer 1, ..., layer L-ground. A voided "
      "(hanging) sleeper has a small first value.",
      [](O & o) -> auto& { return o.ballast_stiffness; });
  s->OptionalRealList(
      "ballast_damping", "N s/m", Range::NonNegative(), "Vertical dampings, same pairs.",
      [](O & o) -> auto& { return o.ballast_damping; });
  s->OptionalRealList(
      "shear_stiffness", "N/m", Range::NonNegative(),
      "Shear stiffness to the next sleeper's layers.",
      [](O & o) -> auto& { return o.shear_stiffness; });
  s->OptionalRealList(
      "shear_damping", "N s/m", Range::NonNegative(), "Shear damping to the next sleeper's layers.",
      [](O & o) -> auto& { return o.shear_damping; });
  return s;
}

Schema<Case> MakeCaseSchema() {
  Schema<Case> s;
  using C = Case;
  s.Integer(
      "format_version", Range::Closed(1, 1), "Case file format version (required).",
      [](C & c) -> auto& { return c.format_version; });
  s.Text(
      "name",
      "Name of the case, shown in summaries and reports and naming the default run folder "
      "runs/<name>: letters, digits, '_', '-', '.' and spaces.",
      [](C & c) -> auto& { return c.name; });

  // Rail (eqs. 1-3).
  s.Real(
      "rail.youngs_modulus", "Pa", Range::Positive(), "Elastic modulus of the rail E_R.",
      [](C & c) -> auto& { return c.rail.youngs_modulus; });
  s.Real(
      "rail.second_moment", "m^4", Range::Positive(), "Second moment of area J_R about Y.",
      [](C & c) -> auto& { return c.rail.second_moment; });
  s.Real(
      "rail.mass_per_length", "kg/m", Range::Positive(),
      "Rail mass per metre m_R (rho_R A_R = 64.9 for R65).",
      [](C & c) -> auto& { return c.rail.mass_per_length; });
  s.Real(
      "rail.poisson_ratio", "-", Range{0.0, 0.5, false, true},
      "Poisson's ratio of the rail nu_R (contact stiffness, eq. 8).",
      [](C & c) -> auto& { return c.rail.poisson_ratio; });
  s.Real(
      "rail.axial_force", "N", Range::Any(), "Axial force F_a, tension positive (eq. 3).",
      [](C & c) -> auto& { return c.rail.axial_force; });
  s.Real(
      "rail.foundation_stiffness", "N/m^2", Range::NonNegative(),
      "Continuous elastic foundation k_S (eq. 3); 0 in the paper case.",
      [](C & c) -> auto& { return c.rail.foundation_stiffness; });
  s.Real(
      "rail.foundation_damping", "N s/m^2", Range::NonNegative(),
      "Viscous damping of the continuous foundation.",
      [](C & c) -> auto& { return c.rail.foundation_damping; });
  s.Choice<RailEnd>(
      "rail.end_condition",
      {{"free", RailEnd::kFree}, {"pinned", RailEnd::kPinned}, {"clamped", RailEnd::kClamped}},
      "Boundary condition at both rail ends.", [](C & c) -> auto& { return c.rail.end_condition; });

  // Track layout and supports (eqs. 4-5).
  s.Integer(
      "track.sleepers", Range::Closed(2, 100000),
      "Number of sleepers; the rail spans from the first to the last.",
      [](C & c) -> auto& { return c.track.sleepers; });
  s.Real(
      "track.sleeper_spacing", "m", Range::Positive(), "Sleeper spacing L_p.",
      [](C & c) -> auto& { return c.track.sleeper_spacing; });
  s.Integer(
      "track.elements_per_bay", Range::Closed(1, 1000),
      "Beam elements between two sleepers. The contact zone (2 contact.zone_half_width) may "
      "touch at most " +
          std::to_string(kMaxContactElements) + " elements.",
      [](C & c) -> auto& { return c.track.elements_per_bay; });
  s.Bool(
      "track.discrete_supports",
      "Model pads, sleepers and ballast columns; false leaves the rail on its continuous "
      "foundation only.",
      [](C & c) -> auto& { return c.track.discrete_supports; });
  s.Bool(
      "track.self_weight",
      "Apply gravity to rail, sleepers and ballast (false: displacements are relative to the "
      "track settled under its own weight).",
      [](C & c) -> auto& { return c.track.self_weight; });
  s.Real(
      "track.support.pad_stiffness", "N/m", Range::NonNegative(),
      "Pad stiffness k_pad, rail to sleeper.",
      [](C & c) -> auto& { return c.track.support.pad_stiffness; });
  s.Real(
      "track.support.pad_damping", "N s/m", Range::NonNegative(), "Pad damping C_pad.",
      [](C & c) -> auto& { return c.track.support.pad_damping; });
  s.Real(
      "track.support.sleeper_mass", "kg", Range::Positive(), "Sleeper mass per rail seat m_sl.",
      [](C & c) -> auto& { return c.track.support.sleeper_mass; });
  s.RealList(
      "track.support.ballast_mass", "kg", Range::Positive(),
      "Ballast / sub-ballast block masses m_s1..m_sL under each sleeper, top down; the "
      "length sets the number of layers L.",
      [](C & c) -> auto& { return c.track.support.ballast_mass; });
  s.RealList(
      "track.support.ballast_stiffness", "N/m", Range::NonNegative(),
      "Vertical stiffnesses k_s01 (sleeper-layer 1), k_s12, ..., k_sL(L+1) (layer "
      "L-ground): L+1 values.",
      [](C & c) -> auto& { return c.track.support.ballast_stiffness; });
  s.RealList(
      "track.support.ballast_damping", "N s/m", Range::NonNegative(),
      "Vertical dampings C_s01, ..., same pairs: L+1 values.",
      [](C & c) -> auto& { return c.track.support.ballast_damping; });
  s.RealList(
      "track.support.shear_stiffness", "N/m", Range::NonNegative(),
      "Shear stiffness k_s11..k_sLL between the same layer of neighbouring columns: L "
      "values.",
      [](C & c) -> auto& { return c.track.support.shear_stiffness; });
  s.RealList(
      "track.support.shear_damping", "N s/m", Range::NonNegative(),
      "Shear damping C_s11..C_sLL, same pairs: L values.",
      [](C & c) -> auto& { return c.track.support.shear_damping; });
  s.Tables<SupportOverride>(
      "track.sleeper_override",
      "Values that replace track.support at some sleepers (a voided or stiff sleeper, a "
      "transition). Later entries win.",
      OverrideSchema(), [](C & c) -> auto& { return c.track.overrides; });

  // Vehicle.
  s.TextList(
      "vehicle.names",
      "Names of the masses, bottom (contact mass) up, unique; letters, digits, '_' and '-' "
      "(they name CSV columns and summary keys).",
      [](C & c) -> auto& { return c.vehicle.names; });
  s.RealList(
      "vehicle.masses", "kg", Range::Positive(),
      "Masses m_bg1 (in contact), m_bg2, ..., bottom up.",
      [](C & c) -> auto& { return c.vehicle.masses; });
  s.RealList(
      "vehicle.stiffness", "N/m", Range::Positive(),
      "Springs between consecutive masses, bottom up (k_bg12, k_bg23, k_bg34).",
      [](C & c) -> auto& { return c.vehicle.stiffness; });
  s.RealList(
      "vehicle.damping", "N s/m", Range::NonNegative(),
      "Dampers in parallel with those springs (C_bg2, C_bg3, C_bg4).",
      [](C & c) -> auto& { return c.vehicle.damping; });
  s.Real(
      "vehicle.contact_damping", "N s/m", Range::NonNegative(),
      "C_bg1, damper of the contact mass (see vehicle.contact_damper).",
      [](C & c) -> auto& { return c.vehicle.contact_damping; });
  s.Choice<ContactDamperMode>(
      "vehicle.contact_damper",
      {{"contact", ContactDamperMode::kContact}, {"none", ContactDamperMode::kNone}},
      "Reading of C_bg1: 'contact' = in parallel with the contact spring, acting only while in "
      "contact; 'none' = ignored.",
      [](C & c) -> auto& { return c.vehicle.contact_damper; });
  s.Real(
      "vehicle.speed_kmh", "km/h", Range::Positive(), "Running speed V.",
      [](C & c) -> auto& { return c.vehicle.speed_kmh; });
  s.Real(
      "vehicle.start_position", "m", Range::NonNegative(),
      "Wheel centre position at t = 0, from the first sleeper.",
      [](C & c) -> auto& { return c.vehicle.start_position; });

  // Wheel (eq. 6).
  s.Real(
      "wheel.radius", "m", Range::Positive(), "Nominal wheel radius R_W0.",
      [](C & c) -> auto& { return c.wheel.radius; });
  s.Real(
      "wheel.youngs_modulus", "Pa", Range::Positive(), "Elastic modulus of the wheel E_W.",
      [](C & c) -> auto& { return c.wheel.youngs_modulus; });
  s.Real(
      "wheel.poisson_ratio", "-", Range{0.0, 0.5, false, true},
      "Poisson's ratio of the wheel nu_W (not in the paper; 0.3).",
      [](C & c) -> auto& { return c.wheel.poisson_ratio; });
  s.Integer(
      "wheel.harmonics", Range::Closed(1, 5000),
      "Number of harmonics NH of the radius Fourier series (eq. 6).",
      [](C & c) -> auto& { return c.wheel.harmonics; });
  s.Choice<ProfileKind>(
      "wheel.profile", {{"fourier", ProfileKind::kFourier}, {"exact", ProfileKind::kExact}},
      "Wheel geometry used in the contact: the Fourier series of eq. (6) or "
      "the unsmoothed exact defect.",
      [](C & c) -> auto& { return c.wheel.profile; });
  s.Choice<DefectType>(
      "wheel.defect.type",
      {{"none", DefectType::kNone},
       {"chord", DefectType::kChordFlat},
       {"haversine", DefectType::kHaversineFlat},
       {"table", DefectType::kTable}},
      "Out-of-roundness: a fresh (chord) flat, a rounded (haversine) flat, or a "
      "measured table of radius deviation.",
      [](C & c) -> auto& { return c.wheel.defect.type; });
  s.Real(
      "wheel.defect.length", "m", Range::Positive(),
      "Flat length L (chord length for 'chord', at most 2 R sin(pi/4); arc length for "
      "'haversine', below pi R / 2).",
      [](C & c) -> auto& { return c.wheel.defect.length; });
  s.Real(
      "wheel.defect.depth", "m", Range::NonNegative(),
      "Depth of a haversine flat (a chord flat's depth follows from L and R).",
      [](C & c) -> auto& { return c.wheel.defect.depth; });
  s.RealList(
      "wheel.defect.table_angle", "rad", Range::Any(),
      "Measured table: material angles from the defect centre, increasing, in [-pi, pi).",
      [](C & c) -> auto& { return c.wheel.defect.table_angle; });
  s.RealList(
      "wheel.defect.table_deviation", "m", Range::Any(),
      "Measured table: radius deviation at those angles (negative = worn away).",
      [](C & c) -> auto& { return c.wheel.defect.table_deviation; });
  s.Real(
      "wheel.defect.angle", "rad", Range::Closed(-100, 100),
      "Angle of the defect centre ahead of the contact point at t = 0; the centre passes "
      "the contact point at t = angle R_W0 / V and every 2 pi R_W0 / V after.",
      [](C & c) -> auto& { return c.wheel.defect_angle; });

  // Rail irregularity.
  s.Choice<IrregularityType>(
      "irregularity.type",
      {{"none", IrregularityType::kNone},
       {"harmonic", IrregularityType::kHarmonic},
       {"table", IrregularityType::kTable}},
      "Rail top irregularity dZ_R(x).", [](C & c) -> auto& { return c.irregularity.type; });
  s.Real(
      "irregularity.amplitude", "m", Range::Any(),
      "Harmonic: dz = amplitude sin(2 pi x / wavelength + phase), up positive.",
      [](C & c) -> auto& { return c.irregularity.amplitude; });
  s.Real(
      "irregularity.wavelength", "m", Range::Positive(), "Harmonic wavelength.",
      [](C & c) -> auto& { return c.irregularity.wavelength; });
  s.Real(
      "irregularity.phase", "rad", Range::Any(), "Harmonic phase.",
      [](C & c) -> auto& { return c.irregularity.phase; });
  s.RealList(
      "irregularity.table_x", "m", Range::Any(), "Table: positions, increasing.",
      [](C & c) -> auto& { return c.irregularity.table_x; });
  s.RealList(
      "irregularity.table_dz", "m", Range::Any(),
      "Table: rail top height above nominal (cubic spline between points).",
      [](C & c) -> auto& { return c.irregularity.table_dz; });

  // Contact (eqs. 7-11).
  s.Choice<ContactModel>(
      "contact.model",
      {{"point", ContactModel::kPoint},
       {"distributed", ContactModel::kDistributed},
       {"minimum_gap", ContactModel::kMinimumGap}},
      "Contact model: bottom point, distributed bed (eqs. 9-11), or eq. (8) "
      "at the point of smallest gap.",
      [](C & c) -> auto& { return c.contact.model; });
  s.Real(
      "contact.exponent", "-", Range::Closed(1.0, 3.0), "Hertz exponent n of eq. (8).",
      [](C & c) -> auto& { return c.contact.exponent; });
  s.Real(
      "contact.restitution", "-", Range::Closed(0.0, 1.0),
      "Restitution coefficient e of the damping factor D (eq. 8).",
      [](C & c) -> auto& { return c.contact.restitution; });
  s.Real(
      "contact.max_penetration_rate", "m/s", Range::Positive(),
      "delta_dot_max of the damping factor D (eq. 8).",
      [](C & c) -> auto& { return c.contact.max_penetration_rate; });
  s.Choice<HertzConstantMode>(
      "contact.hertz_constant_mode",
      {{"radius", HertzConstantMode::kFromRadius}, {"fixed", HertzConstantMode::kFixed}},
      "'radius': k = 4/3 E* sqrt(R) of eq. (8); 'fixed': contact.hertz_constant.",
      [](C & c) -> auto& { return c.contact.hertz_constant_mode; });
  s.Real(
      "contact.hertz_constant", "N/m^n", Range::Positive(),
      "Hertz constant k when hertz_constant_mode = 'fixed' (full elliptic Hertz with a 0.3 m "
      "rail crown gives about 9e10).",
      [](C & c) -> auto& { return c.contact.hertz_constant; });
  s.Real(
      "contact.zone_half_width", "m", Range::Positive(),
      "Half-width of the potential contact zone, each side of the wheel centre; must cover "
      "half the flat length plus the contact patch.",
      [](C & c) -> auto& { return c.contact.zone_half_width; });
  s.Integer(
      "contact.points", Range::Closed(3, 4001),
      "NP, rays across the zone (distributed, minimum_gap).",
      [](C & c) -> auto& { return c.contact.points; });
  s.Real(
      "contact.newton_tolerance", "m", Range::Positive(),
      "Convergence tolerance of the contact iteration in each step (max correction of a "
      "local displacement).",
      [](C & c) -> auto& { return c.contact.newton_tolerance; });
  s.Integer(
      "contact.max_iterations", Range::Closed(1, 1000),
      "Iteration limit of the contact solve in each step.",
      [](C & c) -> auto& { return c.contact.max_iterations; });

  // Time integration.
  s.Choice<SchemeKind>(
      "integration.scheme",
      {{"newmark", SchemeKind::kNewmark},
       {"generalized_alpha", SchemeKind::kGeneralizedAlpha},
       {"hht", SchemeKind::kHht}},
      "Newmark average acceleration (reference, no numerical damping), "
      "generalized-alpha (Chung-Hulbert) or HHT-alpha.",
      [](C & c) -> auto& { return c.integration.scheme; });
  s.Choice<SolverKind>(
      "integration.solver", {{"direct", SolverKind::kDirect}, {"modal", SolverKind::kModal}},
      "direct: sparse LDL^T of the whole system each step (the reference). modal: the track in "
      "complex modal coordinates up to integration.modal_cutoff_hz plus its static residual "
      "flexibility, the vehicle physical; needs integration.scheme = newmark "
      "(docs/performance.md).",
      [](C & c) -> auto& { return c.integration.solver; });
  s.Real(
      "integration.modal_cutoff_hz", "Hz", Range::Closed(100.0, 1e6),
      "Modal solver: the track modes kept, |lambda| / 2 pi up to this frequency. 20 kHz holds "
      "issue 3's tolerances at simulation.time_step = 5e-6 s; raise it as the step shrinks "
      "(40 kHz at 1.25e-6 s) and for runs without impacts (docs/performance.md).",
      [](C & c) -> auto& { return c.integration.modal_cutoff_hz; });
  s.Real(
      "integration.modal_basis_factor", "-", Range::Closed(1.0, 10.0),
      "Modal solver: the undamped modes up to this multiple of the cutoff span the Ritz basis "
      "of the complex modes.",
      [](C & c) -> auto& { return c.integration.modal_basis_factor; });
  s.Real(
      "integration.rho_infinity", "-", Range::Closed(0.0, 1.0),
      "Generalized-alpha spectral radius at infinite frequency (1 = no damping).",
      [](C & c) -> auto& { return c.integration.rho_infinity; });
  s.Real(
      "integration.hht_alpha", "-", Range::Closed(0.0, 1.0 / 3.0), "HHT alpha (0 = Newmark).",
      [](C & c) -> auto& { return c.integration.hht_alpha; });

  s.Real(
      "simulation.duration", "s", Range::Positive(), "Simulated time.",
      [](C & c) -> auto& { return c.simulation.duration; });
  s.Real(
      "simulation.time_step", "s", Range::Positive(), "Time step dt.",
      [](C & c) -> auto& { return c.simulation.time_step; });
  s.Real(
      "simulation.gravity", "m/s^2", Range::NonNegative(), "Gravitational acceleration.",
      [](C & c) -> auto& { return c.simulation.gravity; });

  s.IntegerList(
      "output.rail_nodes", Range::AtLeast(1),
      "Rail nodes (1-based; node 1 at sleeper 1) recorded in rail.csv.",
      [](C & c) -> auto& { return c.output.rail_nodes; });
  s.RealList(
      "output.rail_positions", "m", Range::NonNegative(),
      "Extra rail positions (from the first sleeper) recorded in rail.csv.",
      [](C & c) -> auto& { return c.output.rail_positions; });
  s.IntegerList(
      "output.sleepers", Range::AtLeast(1),
      "Sleepers (1-based) whose sleeper and ballast displacements go to track.csv.",
      [](C & c) -> auto& { return c.output.sleepers; });
  s.Integer(
      "output.every", Range::Closed(1, 1000000), "Write every n-th time step.",
      [](C & c) -> auto& { return c.output.every; });
  s.Real(
      "output.rail_accel_lowpass_hz", "Hz", Range::NonNegative(),
      "Cut-off of the zero-phase low-pass applied to extra rail-acceleration columns (an "
      "accelerometer's band); 0 = none.",
      [](C & c) -> auto& { return c.output.rail_accel_lowpass_hz; });
  s.Integer(
      "output.load_distribution_every", Range::Closed(1, 1000000),
      "Steps between snapshots of q(x) in load_distribution.csv.",
      [](C & c) -> auto& { return c.output.load_distribution_every; });
  return s;
}

template <class T>
void RequireSize(const std::vector<T>& v, size_t size, const std::string& source,
                 const std::string& key, const std::string& why) {
  if (v.size() != size)
    throw InputError(source, key,
                     "expected " + std::to_string(size) + " values (" + why + "), got " +
                         std::to_string(v.size()));
}

}  // namespace

const Schema<Case>& CaseSchema() {
  static const Schema<Case> schema = MakeCaseSchema();
  return schema;
}

toml::table ReadTomlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a folder, not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(path, "", "the file is empty");
  if (text.find('\0') != std::string::npos)
    throw InputError(path, "", "the file is binary, not a TOML text file");
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::string reason(e.description());
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw InputError(path + ":" + std::to_string(e.source().begin.line), "",
                     "TOML syntax error: " + reason);
  }
}

namespace {

// The key of a --set path without its indices: "vehicle.masses[0]" -> "vehicle.masses".
std::string PathBase(const std::string& path) { return path.substr(0, path.find('[')); }

// `--set key[i]=v` on a list the case file leaves at its default: copies the default list into
// the tree first, so that the element can be replaced.
void InsertDefaultList(toml::table& doc, const std::string& path) {
  if (path.find('[') == std::string::npos) return;
  const std::string base = PathBase(path);
  if (doc.at_path(base) || !CaseSchema().Find(base)) return;
  const toml::table defaults = CaseSchema().Encode(Case{});
  const toml::array* list = defaults.at_path(base).as_array();
  if (list) schema_detail::InsertDotted(doc, base, toml::array(*list));
}

// Whether an error at `where` concerns the value given by --set `path` (the key itself, or an
// element or entry inside it).
bool ConcernsOverride(const std::string& where, const std::string& path) {
  if (where.compare(0, path.size(), path) != 0) return false;
  return where.size() == path.size() || where[path.size()] == '[' || where[path.size()] == '.';
}

// Points an error at what the user wrote: "--set" for a value given on the command line, the
// line of the key in the case file for a cross-field check that only knew the key.
InputError Locate(const InputError& error, const toml::table& doc, const std::string& source,
                  const std::vector<std::string>& set_paths) {
  if (error.where().empty()) return error;
  for (const std::string& path : set_paths)
    if (ConcernsOverride(error.where(), path))
      return InputError("--set", error.where(), error.reason());
  if (error.source() != source) return error;
  const toml::node* node = doc.at_path(error.where()).node();
  if (!node || node->source().begin.line == 0) return error;
  return InputError(SourceOf(source, *node), error.where(), error.reason());
}

}  // namespace

void SetCaseValue(toml::table& doc, const std::string& path, const std::string& value_text,
                  const std::string& source) {
  InsertDefaultList(doc, path);
  SetByPath(doc, path, value_text, source);
}

Case CaseFromToml(toml::table doc, const std::string& source,
                  const std::vector<std::string>& overrides) {
  std::vector<std::string> set_paths;
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set", o, "expected KEY=VALUE");
    std::string path = o.substr(0, eq);
    // Tolerate "key = value" spacing.
    path.erase(0, path.find_first_not_of(' '));
    while (!path.empty() && path.back() == ' ') path.pop_back();
    if (path.empty()) throw InputError("--set", o, "expected KEY=VALUE");
    InsertDefaultList(doc, path);
    SetByPath(doc, path, o.substr(eq + 1));
    set_paths.push_back(path);
  }
  Case c;
  try {
    CaseSchema().Decode(doc, c, source, {"format_version"});
    ValidateCase(c, source);
  } catch (const InputError& e) {
    throw Locate(e, doc, source, set_paths);
  }
  return c;
}

Case LoadCase(const std::string& path, const std::vector<std::string>& overrides) {
  return CaseFromToml(ReadTomlFile(path), path, overrides);
}

double EstimateMemoryBytes(const Case& c) {
  const double nodes = (c.track.sleepers - 1.0) * c.track.elements_per_bay + 1;
  const double layers = static_cast<double>(c.track.support.ballast_mass.size());
  const double dofs = 2 * nodes +
                      (c.track.discrete_supports ? c.track.sleepers * (1 + layers) : 0) +
                      c.vehicle.masses.size();
  const double steps = std::ceil(c.simulation.duration / c.simulation.time_step);
  const double element = c.track.sleeper_spacing / c.track.elements_per_bay;
  const double travel =
      c.vehicle.speed_kmh / 3.6 * c.simulation.duration + 2 * c.contact.zone_half_width;
  const double responses = (2 * (travel / element + 3) + 1) * dofs * 8;  // dense unit responses
  const double matrices = 3 * dofs * 60 * 8;                             // M, C, K, factor
  const double channels = 3.0 * (c.output.rail_nodes.size() + c.output.rail_positions.size() + 1) +
                          c.output.sleepers.size() * (1 + layers) + 2.0 * c.vehicle.masses.size() +
                          12;
  const double records = steps / c.output.every * channels * 8 + steps * 4 * 8;
  const double snapshots = steps / c.output.load_distribution_every * c.contact.points * 8;
  return responses + matrices + records + snapshots;
}

namespace {

// Physical memory of the machine (bytes), or 0 when unknown.
double PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_size > 0 ? static_cast<double>(pages) * page_size : 0.0;
}

std::string FormatGigabytes(double bytes) {
  std::ostringstream text;
  text.precision(3);
  text << bytes / 1e9 << " GB";
  return text.str();
}

// Names end up as CSV column names, JSON keys and (the case name) a folder name.
void RequirePlainName(const std::string& name, const std::string& source, const std::string& key,
                      bool allow_dots_and_spaces) {
  if (name.empty()) throw InputError(source, key, "must not be empty");
  for (const char ch : name) {
    const bool plain = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ||
                       (allow_dots_and_spaces && (ch == '.' || ch == ' '));
    if (!plain)
      throw InputError(source, key,
                       "'" + name + "' may only contain letters, digits, " +
                           (allow_dots_and_spaces ? "'_', '-', '.' and spaces" : "'_' and '-'"));
  }
  if (name.front() == '.' || name.front() == ' ')
    throw InputError(source, key, "'" + name + "' must not start with '.' or a space");
}

void ValidateSupports(const Case& c, const std::string& source) {
  const SupportParams& s = c.track.support;
  const size_t layers = s.ballast_mass.size();
  if (layers == 0)
    throw InputError(source, "track.support.ballast_mass", "at least one ballast layer is needed");
  RequireSize(s.ballast_stiffness, layers + 1, source, "track.support.ballast_stiffness",
              "one per layer plus the ground");
  RequireSize(s.ballast_damping, layers + 1, source, "track.support.ballast_damping",
              "one per layer plus the ground");
  RequireSize(s.shear_stiffness, layers, source, "track.support.shear_stiffness", "one per layer");
  RequireSize(s.shear_damping, layers, source, "track.support.shear_damping", "one per layer");
  if (s.ballast_stiffness.back() <= 0.0 && c.track.discrete_supports)
    throw InputError(source, "track.support.ballast_stiffness",
                     "the last layer must rest on the ground with a stiffness > 0");
  for (size_t i = 0; i < c.track.overrides.size(); ++i) {
    const SupportOverride& o = c.track.overrides[i];
    const std::string key = "track.sleeper_override[" + std::to_string(i) + "]";
    if (o.sleepers.empty())
      throw InputError(source, key + ".sleepers", "list at least one sleeper");
    for (int sl : o.sleepers)
      if (sl > c.track.sleepers)
        throw InputError(source, key + ".sleepers",
                         "sleeper " + std::to_string(sl) + " does not exist (the track has " +
                             std::to_string(c.track.sleepers) + ")");
    if (o.ballast_mass)
      RequireSize(*o.ballast_mass, layers, source, key + ".ballast_mass", "one per layer");
    if (o.ballast_stiffness)
      RequireSize(*o.ballast_stiffness, layers + 1, source, key + ".ballast_stiffness",
                  "one per layer plus the ground");
    if (o.ballast_damping)
      RequireSize(*o.ballast_damping, layers + 1, source, key + ".ballast_damping",
                  "one per layer plus the ground");
    if (o.shear_stiffness)
      RequireSize(*o.shear_stiffness, layers, source, key + ".shear_stiffness", "one per layer");
    if (o.shear_damping)
      RequireSize(*o.shear_damping, layers, source, key + ".shear_damping", "one per layer");
    if (o.ballast_stiffness && o.ballast_stiffness->back() <= 0.0 && c.track.discrete_supports)
      throw InputError(source, key + ".ballast_stiffness",
                       "the last layer must rest on the ground with a stiffness > 0");
  }
  if (!c.track.discrete_supports && c.rail.foundation_stiffness <= 0.0 &&
      c.rail.end_condition == RailEnd::kFree)
    throw InputError(source, "rail.foundation_stiffness",
                     "with track.discrete_supports = false the rail needs a foundation "
                     "stiffness > 0 or supported ends");
}

void ValidateVehicle(const Case& c, const std::string& source) {
  const VehicleParams& v = c.vehicle;
  if (v.masses.empty()) throw InputError(source, "vehicle.masses", "at least one mass is needed");
  RequireSize(v.names, v.masses.size(), source, "vehicle.names", "one per mass");
  RequireSize(v.stiffness, v.masses.size() - 1, source, "vehicle.stiffness",
              "one between each pair of masses");
  RequireSize(v.damping, v.masses.size() - 1, source, "vehicle.damping",
              "one between each pair of masses");
  for (size_t i = 0; i < v.names.size(); ++i)
    RequirePlainName(v.names[i], source, "vehicle.names[" + std::to_string(i) + "]", false);
  std::set<std::string> names(v.names.begin(), v.names.end());
  if (names.size() != v.names.size())
    throw InputError(source, "vehicle.names", "names must be unique");
}

// Refuses a run that could not fit in memory before anything is allocated.
void ValidateMemory(const Case& c, const std::string& source) {
  const double steps = c.simulation.duration / c.simulation.time_step;
  if (steps < 1.0)
    throw InputError(source, "simulation.duration",
                     "must be at least one time step (simulation.time_step = " +
                         schema_detail::FormatReal(c.simulation.time_step) + " s)");
  if (steps > 2e8)
    throw InputError(source, "simulation.time_step",
                     "more than 2e8 steps (" + schema_detail::FormatReal(std::ceil(steps)) +
                         ") is not supported");
  const double memory = EstimateMemoryBytes(c);
  const double physical = PhysicalMemoryBytes();
  const double limit = physical > 0.0 ? std::min(8e9, 0.75 * physical) : 8e9;
  if (memory > limit) {
    const long long nodes = (c.track.sleepers - 1LL) * c.track.elements_per_bay + 1;
    std::ostringstream m;
    m << "the run would need about " << FormatGigabytes(memory) << " of memory (limit "
      << FormatGigabytes(limit) << "): " << nodes << " rail nodes (" << c.track.sleepers
      << " sleepers x " << c.track.elements_per_bay
      << " elements per bay); reduce track.sleepers, track.elements_per_bay, "
         "simulation.duration or the output rate";
    throw InputError(source, c.track.sleepers > 1000 ? "track.sleepers" : "track.elements_per_bay",
                     m.str());
  }
}

// Builds the wheel profile and the rail irregularity as the simulation will: their constructors
// check the defect (an impossible flat, a bad table) and the irregularity parameters.
void ValidateGeometry(const Case& c, const std::string& source) {
  try {
    const WheelProfile profile(c.wheel.radius, c.wheel.defect, c.wheel.harmonics);
    const RailIrregularity irregularity(c.irregularity);
  } catch (const InputError& e) {
    throw InputError(source, e.where(), e.reason());
  }
}

void ValidateContactZone(const Case& c, const std::string& source) {
  const VehicleParams& v = c.vehicle;
  // Geometry of the run: the contact zone must stay on the modelled rail.
  const double rail_length = (c.track.sleepers - 1) * c.track.sleeper_spacing;
  const double speed = v.speed_kmh / 3.6;
  const double end_position = v.start_position + speed * c.simulation.duration;
  const double zone = c.contact.zone_half_width;
  if (v.start_position - zone < 0.0 || end_position + zone > rail_length) {
    std::ostringstream m;
    m << "the wheel's contact zone would leave the modelled rail (0 to " << rail_length
      << " m): it spans " << v.start_position - zone << " to " << end_position + zone
      << " m during the run; move vehicle.start_position, lower vehicle.speed_kmh, shorten "
         "simulation.duration or add sleepers";
    const bool starts_off = v.start_position - zone < 0.0;
    throw InputError(source, starts_off ? "vehicle.start_position" : "simulation.duration",
                     m.str());
  }
  if (zone >= c.wheel.radius)
    throw InputError(source, "contact.zone_half_width", "must be smaller than the wheel radius");
  if (c.contact.model == ContactModel::kPoint) return;
  if (c.wheel.defect.type != DefectType::kNone && c.wheel.defect.type != DefectType::kTable &&
      zone < 0.5 * c.wheel.defect.length) {
    throw InputError(source, "contact.zone_half_width",
                     "must cover half the flat length (" +
                         schema_detail::FormatReal(0.5 * c.wheel.defect.length) +
                         " m) so that both corners of the flat can touch the rail");
  }
  // The rays of the zone touch at most floor(reach / h) + 2 beam elements (h the element
  // length), each node with 2 unknowns, plus the wheel: all must fit in the local contact solve.
  double largest_radius = c.wheel.radius;
  if (c.wheel.defect.type == DefectType::kTable)
    for (double deviation : c.wheel.defect.table_deviation)
      largest_radius = std::max(largest_radius, c.wheel.radius + deviation);
  const double reach = 2 * zone * largest_radius / c.wheel.radius;
  const double element = c.track.sleeper_spacing / c.track.elements_per_bay;
  const int elements = static_cast<int>(std::floor(reach / element)) + 2;
  const int max_elements = kMaxContactElements;
  if (elements > max_elements) {
    const int max_per_bay =
        static_cast<int>(std::floor((max_elements - 1) * c.track.sleeper_spacing / reach - 1e-9));
    std::ostringstream m;
    m << "the contact zone (" << reach << " m) spans up to " << elements << " beam elements of "
      << element << " m, but the contact solve takes at most " << max_elements
      << "; use track.elements_per_bay <= " << std::max(1, max_per_bay)
      << " or a smaller contact.zone_half_width";
    throw InputError(source, "track.elements_per_bay", m.str());
  }
}

void ValidateOutputs(const Case& c, const std::string& source) {
  const double rail_length = (c.track.sleepers - 1) * c.track.sleeper_spacing;
  const int nodes = (c.track.sleepers - 1) * c.track.elements_per_bay + 1;
  for (size_t i = 0; i < c.output.rail_nodes.size(); ++i) {
    const int n = c.output.rail_nodes[i];
    if (n > nodes)
      throw InputError(source, "output.rail_nodes[" + std::to_string(i) + "]",
                       "node " + std::to_string(n) + " does not exist (the rail has " +
                           std::to_string(nodes) + " nodes)");
  }
  for (size_t i = 0; i < c.output.rail_positions.size(); ++i) {
    const double x = c.output.rail_positions[i];
    if (x > rail_length)
      throw InputError(source, "output.rail_positions[" + std::to_string(i) + "]",
                       "position " + schema_detail::FormatReal(x) +
                           " m is beyond the rail end at " +
                           schema_detail::FormatReal(rail_length) + " m");
  }
  for (size_t i = 0; i < c.output.sleepers.size(); ++i) {
    const int sl = c.output.sleepers[i];
    const std::string key = "output.sleepers[" + std::to_string(i) + "]";
    if (!c.track.discrete_supports)
      throw InputError(source, key,
                       "there are no sleepers to record with track.discrete_supports = false");
    if (sl > c.track.sleepers)
      throw InputError(source, key,
                       "sleeper " + std::to_string(sl) + " does not exist (the track has " +
                           std::to_string(c.track.sleepers) + ")");
  }
}

// The time step must resolve the wheel bouncing on the contact spring (at 3x the static load)
// with at least 20 steps a period.
void ValidateTimeStep(const Case& c, const std::string& source) {
  const double dt = c.simulation.time_step;
  double weight = 0.0;
  for (double m : c.vehicle.masses) weight += m * std::max(c.simulation.gravity, 1.0);
  const double k =
      c.contact.hertz_constant_mode == HertzConstantMode::kFixed
          ? c.contact.hertz_constant
          : HertzConstant(c.rail.youngs_modulus, c.rail.poisson_ratio, c.wheel.youngs_modulus,
                          c.wheel.poisson_ratio, c.wheel.radius);
  const double n = c.contact.exponent;
  const double load = 3 * weight;
  const double tangent = n * k * std::pow(load / k, (n - 1) / n);
  const double period = 2 * std::numbers::pi * std::sqrt(c.vehicle.masses[0] / tangent);
  if (dt > period / 20) {
    std::ostringstream m;
    m << "time step " << dt << " s cannot resolve the contact: the contact mass on the Hertz "
      << "spring has a period of " << period << " s, so dt must be <= " << period / 20 << " s";
    throw InputError(source, "simulation.time_step", m.str());
  }
  const double nyquist = 0.5 / (dt * c.output.every);
  if (c.output.rail_accel_lowpass_hz >= nyquist) {
    std::ostringstream m;
    m << "cut-off must be below the output Nyquist frequency " << nyquist
      << " Hz (1 / (2 simulation.time_step output.every))";
    throw InputError(source, "output.rail_accel_lowpass_hz", m.str());
  }
}

}  // namespace

void ValidateCase(const Case& c, const std::string& source) {
  RequirePlainName(c.name, source, "name", true);
  ValidateSupports(c, source);
  ValidateVehicle(c, source);
  ValidateMemory(c, source);
  ValidateGeometry(c, source);
  ValidateContactZone(c, source);
  ValidateOutputs(c, source);
  ValidateTimeStep(c, source);
  if (c.integration.solver == SolverKind::kModal && c.integration.scheme != SchemeKind::kNewmark)
    throw InputError(source, "integration.solver",
                     "the modal solver integrates Newmark's average acceleration only; set "
                     "integration.scheme = \"newmark\"");
}

namespace {

std::string QuotedTomlString(const std::string& text) {
  std::string quoted = "\"";
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      quoted += '\\';
      quoted += ch;
    } else if (byte < 0x20 || byte == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\u%04x", byte);
      quoted += escape;
    } else {
      quoted += ch;
    }
  }
  return quoted + "\"";
}

// A value as TOML text; reals in their shortest form that reads back exactly ("5e-06",
// "0.5435", "60.0"), where toml++ would write 17 digits ("5.0000000000000004e-06").
std::string TomlValueText(const toml::node& node) {
  if (const auto* integer = node.as_integer()) return std::to_string(integer->get());
  if (const auto* real = node.as_floating_point()) {
    char buffer[64];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), real->get());
    std::string text(buffer, end);
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // "60" is an integer
    return text;
  }
  if (const auto* boolean = node.as_boolean()) return boolean->get() ? "true" : "false";
  if (const auto* string = node.as_string()) return QuotedTomlString(string->get());
  if (const auto* array = node.as_array()) {
    std::string text = "[";
    for (size_t i = 0; i < array->size(); ++i) text += (i ? ", " : "") + TomlValueText((*array)[i]);
    return text + "]";
  }
  if (const auto* table = node.as_table()) {
    std::string text = "{ ";
    bool first = true;
    for (const auto& [key, value] : *table) {
      text += (first ? "" : ", ") + std::string(key.str()) + " = " + TomlValueText(value);
      first = false;
    }
    return text + " }";
  }
  WT_CHECK(false, "a date or time in an encoded case");
}

}  // namespace

std::string CaseToToml(const Case& c) {
  const Schema<Case>& schema = CaseSchema();
  const toml::table encoded = schema.Encode(c);
  // Keys in declaration order, grouped by section (top-level keys first, as TOML requires).
  std::vector<std::pair<std::string, std::string>> sections{{"", ""}};  // name, "key = value" lines
  for (const auto& field : schema.fields()) {
    const toml::node* node = encoded.at_path(field.key).node();
    if (!node) continue;  // an unset optional
    const size_t dot = field.key.rfind('.');
    const std::string section = dot == std::string::npos ? "" : field.key.substr(0, dot);
    auto it = std::find_if(sections.begin(), sections.end(),
                           [&](const auto& s) { return s.first == section; });
    if (it == sections.end()) it = sections.insert(sections.end(), {section, ""});
    it->second += field.key.substr(dot + 1) + " = " + TomlValueText(*node) + "\n";
  }
  std::ostringstream out;
  out << "# Resolved case: every input after defaults and overrides (wheeltrack "
      << WHEELTRACK_VERSION << ").\n";
  for (const auto& [section, lines] : sections) {
    if (lines.empty()) continue;
    if (!section.empty()) out << "\n[" << section << "]\n";
    out << lines;
  }
  for (const auto& table_array : schema.table_arrays()) {
    const toml::array* entries = encoded.at_path(table_array.key).as_array();
    if (!entries) continue;
    for (const toml::node& entry : *entries) {
      out << "\n[[" << table_array.key << "]]\n";
      for (const auto& [key, value] : *entry.as_table())
        out << key.str() << " = " << TomlValueText(value) << "\n";
    }
  }
  return out.str();
}

std::string ConfigReference() {
  std::ostringstream out;
  out << "# Configuration reference\n\n"
         "<!-- Generated: build/wheeltrack config-reference > docs/config-reference.md -->\n\n"
         "Generated by `wheeltrack config-reference` from the declarations in "
         "`src/io/case_io.cc`; a test checks that this file matches them. All units are SI "
         "unless the unit column says otherwise. Keys are written in TOML with their sections, "
         "e.g. `rail.youngs_modulus` is `youngs_modulus` under `[rail]`. A key left out takes "
         "the default shown; only `format_version` is required.\n\n"
         "Any key can be changed from the command line with `--set key=value` (repeatable); "
         "the value is read as TOML, and a word that is not TOML is taken as a string:\n\n"
         "- a number or choice: `--set vehicle.speed_kmh=80`, `--set contact.model=point`\n"
         "- one list element (0-based): `--set track.support.ballast_stiffness[0]=1e6`\n"
         "- a whole list: `--set vehicle.masses=[110,640,700,8743]`\n"
         "- a key of an `[[array of tables]]` entry the file has: "
         "`--set track.sleeper_override[0].pad_stiffness=50e6`\n\n"
         "Besides each key's range, a case is checked as a whole before anything runs: list "
         "lengths that must agree, sleepers and rail nodes that must exist, the wheel's contact "
         "zone staying on the modelled rail, a time step that resolves the contact, a flat the "
         "wheel can have, and the memory the run would need.\n\n";
  out << CaseSchema().Reference(Case{}, true);
  return out.str();
}

}  // namespace wt
