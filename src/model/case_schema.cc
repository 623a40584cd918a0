// The case's schema: the physics folders' sections mounted under their names, the run's own
// settings ([simulation], [output]) and the rules across sections. Rules run in declaration
// order, so that a case with several faults reports the same one first.
#include <sstream>

#include "contact/contact_schema.h"
#include "integration/integration_schema.h"
#include "model/case_io.h"
#include "model/case_rules.h"
#include "track/track_schema.h"
#include "vehicle/vehicle_schema.h"
#include "wheel/wheel_schema.h"

namespace wt {
namespace {

void DeclareSimulation(Schema<Case>& s) {
  using C = Case;
  s.Real(
      "simulation.duration", "s", Range::Positive(), "Simulated time.",
      [](C & c) -> auto& { return c.simulation.duration; });
  s.Real(
      "simulation.time_step", "s", Range::Positive(), "Time step dt.",
      [](C & c) -> auto& { return c.simulation.time_step; });
  s.Real(
      "simulation.gravity", "m/s^2", Range::NonNegative(), "Gravitational acceleration.",
      [](C & c) -> auto& { return c.simulation.gravity; });
}

void DeclareOutput(Schema<Case>& s) {
  using C = Case;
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
  s.Choice<OutputFormat>(
      "output.format",
      {{"csv", OutputFormat::kCsv},
       {"csv+hdf5", OutputFormat::kCsvAndHdf5},
       {"hdf5", OutputFormat::kHdf5}},
      "The files of the channels: csv (rail.csv, track.csv, vehicle.csv, contact.csv, "
      "load_distribution.csv; 9 significant digits), csv+hdf5 (the CSVs and channels.h5: one "
      "group per CSV, full float64, compressed) or hdf5 (channels.h5 instead of the channel "
      "CSVs, for long runs). summary.json, case.resolved.toml and wheel_profile.csv are always "
      "written.",
      [](C & c) -> auto& { return c.output.format; });
}

void DeclareTopLevel(Schema<Case>& s) {
  using C = Case;
  s.Integer(
      "format_version", Range::Closed(1, 1), "Case file format version (required).",
      [](C & c) -> auto& { return c.format_version; });
  s.Text(
      "name",
      "Name of the case, shown in summaries and reports and naming the default run folder "
      "runs/<name>: letters, digits, '_', '-', '.' and spaces.",
      [](C & c) -> auto& { return c.name; });
  s.AddRule("a plain case name", {"name"}, case_rules::CheckName);
}

// The keys each cross-section rule reads (see case_validation.cc).
void DeclareRunRules(Schema<Case>& s) {
  s.AddRule("the contact zone on the rail",
            {"track.sleepers", "track.sleeper_spacing", "track.elements_per_bay",
             "vehicle.speed_kmh", "vehicle.start_position", "simulation.duration",
             "contact.zone_half_width", "contact.model", "wheel.radius", "wheel.defect"},
            case_rules::CheckContactZone);
  s.AddRule(
      "outputs on the track",
      {"track.sleepers", "track.sleeper_spacing", "track.elements_per_bay",
       "track.discrete_supports", "output.rail_nodes", "output.rail_positions", "output.sleepers"},
      case_rules::CheckOutputs);
  s.AddRule("the time step against the contact",
            {"simulation.time_step", "simulation.gravity", "vehicle.masses", "contact.exponent",
             "contact.hertz_constant_mode", "contact.hertz_constant", "rail.youngs_modulus",
             "rail.poisson_ratio", "wheel.youngs_modulus", "wheel.poisson_ratio", "wheel.radius",
             "output.every", "output.rail_accel_lowpass_hz"},
            case_rules::CheckTimeStep);
}

Schema<Case> MakeCaseSchema() {
  Schema<Case> s;
  DeclareTopLevel(s);
  s.Mount<RailParams>(
      "rail.", RailSchema(), [](Case & c) -> auto& { return c.rail; });
  s.Mount<TrackParams>(
      "track.", TrackSchema(), [](Case & c) -> auto& { return c.track; });
  s.AddRule("a rail without supports on a foundation",
            {"track.discrete_supports", "rail.foundation_stiffness", "rail.end_condition"},
            [](const Case& c, const std::string& source) {
              CheckRailFoundation(c.rail, c.track, source);
            });
  s.AddRule(
      "a rail compressed below its buckling load",
      {"rail.axial_force", "rail.youngs_modulus", "rail.second_moment", "rail.foundation_stiffness",
       "track.sleeper_spacing", "track.discrete_supports", "track.support.pad_stiffness",
       "track.support.ballast_stiffness"},
      [](const Case& c, const std::string& source) { CheckRailBuckling(c.rail, c.track, source); });
  s.Mount<VehicleParams>(
      "vehicle.", VehicleSchema(), [](Case & c) -> auto& { return c.vehicle; });
  s.AddRule("memory of the run",
            {"simulation.duration", "simulation.time_step", "track.sleepers",
             "track.sleeper_spacing", "track.elements_per_bay", "track.discrete_supports",
             "track.support.ballast_mass", "vehicle.masses", "vehicle.speed_kmh",
             "contact.zone_half_width", "contact.points", "output"},
            case_rules::CheckMemory);
  s.Mount<WheelParams>(
      "wheel.", WheelSchema(), [](Case & c) -> auto& { return c.wheel; });
  s.Mount<IrregularityParams>(
      "irregularity.", IrregularitySchema(), [](Case & c) -> auto& { return c.irregularity; });
  DeclareRunRules(s);
  s.Mount<ContactParams>(
      "contact.", ContactSchema(), [](Case & c) -> auto& { return c.contact; });
  s.Mount<IntegrationParams>(
      "integration.", IntegrationSchema(), [](Case & c) -> auto& { return c.integration; });
  DeclareSimulation(s);
  DeclareOutput(s);
  return s;
}

}  // namespace

const Schema<Case>& CaseSchema() {
  static const Schema<Case> schema = MakeCaseSchema();
  return schema;
}

std::string ConfigReference() {
  std::ostringstream out;
  out << "# Configuration reference\n\n"
         "<!-- Generated: build/wheeltrack config-reference > docs/config-reference.md -->\n\n"
         "Generated by `wheeltrack config-reference` from the declarations in "
         "the `*_schema.cc` files of the physics folders and `src/model/case_schema.cc`; a test "
         "checks that this file matches them. All units are SI "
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
