#include "contact/contact_schema.h"

namespace wt {
namespace {

Schema<ContactParams> MakeContactSchema() {
  Schema<ContactParams> s;
  using P = ContactParams;
  s.Choice<ContactModel>(
      "model",
      {{"point", ContactModel::kPoint},
       {"distributed", ContactModel::kDistributed},
       {"minimum_gap", ContactModel::kMinimumGap}},
      "Contact model: bottom point, distributed bed (eqs. 9-11), or eq. (8) "
      "at the point of smallest gap.",
      [](P & p) -> auto& { return p.model; });
  s.Real(
      "exponent", "-", Range::Closed(1.0, 3.0), "Hertz exponent n of eq. (8).",
      [](P & p) -> auto& { return p.exponent; });
  s.Real(
      "restitution", "-", Range::Closed(0.0, 1.0),
      "Restitution coefficient e of the damping factor D (eq. 8).",
      [](P & p) -> auto& { return p.restitution; });
  s.Real(
      "max_penetration_rate", "m/s", Range::Positive(),
      "delta_dot_max of the damping factor D (eq. 8).",
      [](P & p) -> auto& { return p.max_penetration_rate; });
  s.Choice<HertzConstantMode>(
      "hertz_constant_mode",
      {{"radius", HertzConstantMode::kFromRadius}, {"fixed", HertzConstantMode::kFixed}},
      "'radius': k = 4/3 E* sqrt(R) of eq. (8); 'fixed': contact.hertz_constant.",
      [](P & p) -> auto& { return p.hertz_constant_mode; });
  s.Real(
      "hertz_constant", "N/m^n", Range::Positive(),
      "Hertz constant k when hertz_constant_mode = 'fixed' (full elliptic Hertz with a 0.3 m "
      "rail crown gives about 9e10).",
      [](P & p) -> auto& { return p.hertz_constant; });
  s.Real(
      "zone_half_width", "m", Range::Positive(),
      "Half-width of the potential contact zone, each side of the wheel centre; must cover "
      "half the flat length plus the contact patch.",
      [](P & p) -> auto& { return p.zone_half_width; });
  s.Integer(
      "points", Range::Closed(3, 4001), "NP, rays across the zone (distributed, minimum_gap).",
      [](P & p) -> auto& { return p.points; });
  s.Real(
      "newton_tolerance", "m", Range::Positive(),
      "Convergence tolerance of the contact iteration in each step (max correction of a "
      "local displacement).",
      [](P & p) -> auto& { return p.newton_tolerance; });
  s.Integer(
      "max_iterations", Range::Closed(1, 1000),
      "Iteration limit of the contact solve in each step.",
      [](P & p) -> auto& { return p.max_iterations; });
  return s;
}

}  // namespace

const Schema<ContactParams>& ContactSchema() {
  static const Schema<ContactParams> schema = MakeContactSchema();
  return schema;
}

}  // namespace wt
