#include "wheel/wheel_schema.h"

#include "base/errors.h"

namespace wt {
namespace {

void DeclareDefect(Schema<WheelParams>& s) {
  using W = WheelParams;
  s.Choice<DefectType>(
      "defect.type",
      {{"none", DefectType::kNone},
       {"chord", DefectType::kChordFlat},
       {"haversine", DefectType::kHaversineFlat},
       {"table", DefectType::kTable}},
      "Out-of-roundness: a fresh (chord) flat, a rounded (haversine) flat, or a "
      "measured table of radius deviation.",
      [](W & w) -> auto& { return w.defect.type; });
  s.Real(
      "defect.length", "m", Range::Positive(),
      "Flat length L (chord length for 'chord', at most 2 R sin(pi/4); arc length for "
      "'haversine', below pi R / 2).",
      [](W & w) -> auto& { return w.defect.length; });
  s.Real(
      "defect.depth", "m", Range::NonNegative(),
      "Depth of a haversine flat (a chord flat's depth follows from L and R).",
      [](W & w) -> auto& { return w.defect.depth; });
  s.RealList(
      "defect.table_angle", "rad", Range::Any(),
      "Measured table: material angles from the defect centre, increasing, in [-pi, pi).",
      [](W & w) -> auto& { return w.defect.table_angle; });
  s.RealList(
      "defect.table_deviation", "m", Range::Any(),
      "Measured table: radius deviation at those angles (negative = worn away).",
      [](W & w) -> auto& { return w.defect.table_deviation; });
  s.Real(
      "defect.angle", "rad", Range::Closed(-100, 100),
      "Angle of the defect centre ahead of the contact point at t = 0; the centre passes "
      "the contact point at t = angle R_W0 / V and every 2 pi R_W0 / V after.",
      [](W & w) -> auto& { return w.defect_angle; });
}

Schema<WheelParams> MakeWheelSchema() {
  Schema<WheelParams> s;
  using W = WheelParams;
  // Eq. (6).
  s.Real(
      "radius", "m", Range::Positive(), "Nominal wheel radius R_W0.",
      [](W & w) -> auto& { return w.radius; });
  s.Real(
      "youngs_modulus", "Pa", Range::Positive(), "Elastic modulus of the wheel E_W.",
      [](W & w) -> auto& { return w.youngs_modulus; });
  s.Real(
      "poisson_ratio", "-", Range{0.0, 0.5, false, true},
      "Poisson's ratio of the wheel nu_W (not in the paper; 0.3).",
      [](W & w) -> auto& { return w.poisson_ratio; });
  s.Integer(
      "harmonics", Range::Closed(1, 5000),
      "Number of harmonics NH of the radius Fourier series (eq. 6).",
      [](W & w) -> auto& { return w.harmonics; });
  s.Choice<ProfileKind>(
      "profile", {{"fourier", ProfileKind::kFourier}, {"exact", ProfileKind::kExact}},
      "Wheel geometry used in the contact: the Fourier series of eq. (6) or "
      "the unsmoothed exact defect.",
      [](W & w) -> auto& { return w.profile; });
  DeclareDefect(s);
  // The profile's own checks, without building its series (the simulation builds it once).
  s.AddRule("a defect the wheel can have", {"radius", "defect", "harmonics"},
            [](const WheelParams& w, const std::string& source) {
              try {
                WheelProfile::CheckParameters(w.radius, w.defect, w.harmonics);
              } catch (const InputError& e) {
                throw InputError(source, e.where(), e.reason());
              }
            });
  return s;
}

Schema<IrregularityParams> MakeIrregularitySchema() {
  Schema<IrregularityParams> s;
  using I = IrregularityParams;
  s.Choice<IrregularityType>(
      "type",
      {{"none", IrregularityType::kNone},
       {"harmonic", IrregularityType::kHarmonic},
       {"table", IrregularityType::kTable}},
      "Rail top irregularity dZ_R(x).", [](I & i) -> auto& { return i.type; });
  s.Real(
      "amplitude", "m", Range::Any(),
      "Harmonic: dz = amplitude sin(2 pi x / wavelength + phase), up positive.",
      [](I & i) -> auto& { return i.amplitude; });
  s.Real(
      "wavelength", "m", Range::Positive(), "Harmonic wavelength.",
      [](I & i) -> auto& { return i.wavelength; });
  s.Real(
      "phase", "rad", Range::Any(), "Harmonic phase.", [](I & i) -> auto& { return i.phase; });
  s.RealList(
      "table_x", "m", Range::Any(), "Table: positions, increasing.",
      [](I & i) -> auto& { return i.table_x; });
  s.RealList(
      "table_dz", "m", Range::Any(),
      "Table: rail top height above nominal (cubic spline between points).",
      [](I & i) -> auto& { return i.table_dz; });
  // Building the irregularity checks it (a small spline, cheap).
  s.AddRule("a valid irregularity",
            {"type", "amplitude", "wavelength", "phase", "table_x", "table_dz"},
            [](const IrregularityParams& params, const std::string& source) {
              try {
                const RailIrregularity irregularity(params);
              } catch (const InputError& e) {
                throw InputError(source, e.where(), e.reason());
              }
            });
  return s;
}

}  // namespace

const Schema<WheelParams>& WheelSchema() {
  static const Schema<WheelParams> schema = MakeWheelSchema();
  return schema;
}

const Schema<IrregularityParams>& IrregularitySchema() {
  static const Schema<IrregularityParams> schema = MakeIrregularitySchema();
  return schema;
}

}  // namespace wt
