// Static verification of the assembled track and contact: the rail on a Winkler foundation
// against Hetenyi's closed form, global equilibrium on discrete supports, and the static Hertz
// penetration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "model/case.h"
#include "model/simulation.h"
#include "verification/analytic_solutions.h"

namespace wt {
namespace {

double TotalVehicleWeight(const Case& c) {
  return std::accumulate(c.vehicle.masses.begin(), c.vehicle.masses.end(), 0.0) *
         c.simulation.gravity;
}

// A long rail on a continuous foundation of the pad stiffness smeared over a bay, the wheel at
// its centre.
Case WinklerCase(int elements_per_bay) {
  Case c;
  c.track.discrete_supports = false;
  c.track.sleepers = 61;  // 60 bays = 32.6 m = 56 / beta: the free ends are e^-28 away
  c.track.elements_per_bay = elements_per_bay;
  c.rail.foundation_stiffness = 140e6 / 0.5435;  // N/m^2
  c.contact.model = ContactModel::kPoint;        // a point load at the wheel centre
  c.vehicle.start_position = 30 * 0.5435;        // the middle node
  c.output.sleepers = {};
  return c;
}

TEST(VerificationWinklerStatic, RailDeflectionMatchesHetenyi) {
  // Hermite cubics with a consistent foundation matrix converge as O(h^4) (next test): the
  // 4/bay error 1.25e-5 extrapolates to 3e-7 at 10/bay; 2e-6 leaves margin for the points
  // between nodes, and an O(h^2) error (~1e-3 here) would fail. The contact spring is in
  // series and does not change the rail deflection for a given load.
  constexpr double kTolerance = 2e-6;  // of the deflection under the load
  const Case c = WinklerCase(10);
  Simulation sim(c);
  const StaticState s = sim.SolveStatic();
  const double load = TotalVehicleWeight(c);
  const double k = c.rail.foundation_stiffness;
  const double ei = c.rail.youngs_modulus * c.rail.second_moment;
  const double beta = analytic::WinklerBeta(k, ei);
  const double w0 = analytic::WinklerPointLoadDeflection(load, k, ei, 0.0);
  EXPECT_NEAR(s.wheel_load, load, 1e-9 * load);
  double worst = 0.0;
  // Points across the basin: the peak, the first zero (3 pi / 4 beta), the uplift.
  for (double x : {0.0, 0.1, -0.25, 0.5, -1.0, 3 * analytic::kPi / (4 * beta), 1.8, -2.5, 4.0}) {
    const double fe = sim.RailDeflection(s.displacement, c.vehicle.start_position + x);
    const double exact = analytic::WinklerPointLoadDeflection(load, k, ei, x);
    const double error = std::abs(fe - exact) / w0;
    worst = std::max(worst, error);
    EXPECT_LE(error, kTolerance) << "x = " << x << ": FE " << fe << ", Hetenyi " << exact;
  }
  EXPECT_NEAR(s.rail_deflection, w0, kTolerance * w0);
  std::printf("[winkler] w0 = %.6e m, worst error %.3e of w0 (beta = %.4f 1/m)\n", w0, worst, beta);
}

TEST(VerificationWinklerStatic, DeflectionConvergesWithTheMesh) {
  // The O(h^4) rate of cubic elements: from 2 to 4 elements per bay the error under the load
  // falls by ~16x; require at least 8x (a first-order bug gives 2x).
  constexpr double kMinimumRatio = 8.0;
  std::vector<double> errors;
  for (int epb : {2, 4}) {
    const Case c = WinklerCase(epb);
    Simulation sim(c);
    const StaticState s = sim.SolveStatic();
    const double ei = c.rail.youngs_modulus * c.rail.second_moment;
    const double exact = analytic::WinklerPointLoadDeflection(TotalVehicleWeight(c),
                                                              c.rail.foundation_stiffness, ei, 0.0);
    errors.push_back(std::abs(s.rail_deflection - exact) / exact);
  }
  EXPECT_GE(errors[0] / errors[1], kMinimumRatio);
  std::printf("[winkler] error under the load: 2/bay %.3e, 4/bay %.3e (ratio %.1f)\n", errors[0],
              errors[1], errors[0] / errors[1]);
}

TEST(VerificationDiscreteSupports, GroundReactionsBalanceTheWheelLoad) {
  // Equilibrium of the whole track: the ground springs carry the wheel load exactly; only the
  // static Newton tolerance (1e-12 relative) and round-off of the factorisation remain.
  constexpr double kTolerance = 1e-9;  // relative
  const Case c;                        // the paper case, self_weight off
  ASSERT_FALSE(c.track.self_weight);
  Simulation sim(c);
  const StaticState s = sim.SolveStatic();
  const TrackModel& track = sim.track();
  const int last = track.ballast_layers() - 1;
  double reaction = 0.0;
  for (int sl = 0; sl < track.sleepers(); ++sl)
    reaction +=
        c.track.support.ballast_stiffness.back() * s.displacement(track.ballast_dof(sl, last));
  EXPECT_NEAR(reaction, s.wheel_load, kTolerance * s.wheel_load);
  // The pad forces sum to the same load (each column is in series).
  double pads = 0.0;
  for (int sl = 0; sl < track.sleepers(); ++sl)
    pads += c.track.support.pad_stiffness *
            (s.displacement(track.rail_deflection_dof(track.sleeper_node(sl))) -
             s.displacement(track.sleeper_dof(sl)));
  EXPECT_NEAR(pads, s.wheel_load, kTolerance * s.wheel_load);
  std::printf("[equilibrium] ground %.9e N, pads %.9e N, wheel load %.9e N\n", reaction, pads,
              s.wheel_load);
}

// ---------------------------------------------------------------------------------------------
// Static Hertz contact on the paper case.

double PaperHertzConstant(const Case& c) {
  return analytic::HertzSphereConstant(c.rail.youngs_modulus, c.rail.poisson_ratio,
                                       c.wheel.youngs_modulus, c.wheel.poisson_ratio,
                                       c.wheel.radius);
}

TEST(VerificationStaticHertz, StaticWheelLoadIsTheVehicleWeight) {
  Case c;
  c.wheel.defect.type = DefectType::kNone;
  Simulation sim(c);
  const StaticState s = sim.SolveStatic();
  // The paper's rounded 100.0 kN; sum of masses x 9.81 = 99.99 kN.
  constexpr double kPaperTolerance = 0.005;
  EXPECT_NEAR(s.wheel_load, 100e3, kPaperTolerance * 100e3);
  // Exactly the weight, to the static iteration's residual (1e-9 of the weight).
  EXPECT_NEAR(s.wheel_load, TotalVehicleWeight(c), 1e-9 * TotalVehicleWeight(c));
}

TEST(VerificationStaticHertz, PointContactPenetrationIsHertz) {
  Case c;
  c.wheel.defect.type = DefectType::kNone;
  c.contact.model = ContactModel::kPoint;
  Simulation sim(c);
  const StaticState s = sim.SolveStatic();
  const double k = PaperHertzConstant(c);
  const double exact = analytic::PowerLawPenetration(s.wheel_load, k, 1.5);
  // One spring, solved by Newton to 1e-12 of the penetration.
  constexpr double kTolerance = 1e-9;  // relative
  EXPECT_NEAR(s.penetration, exact, kTolerance * exact);
  // The notes' numbers: k = 1.072e11 N/m^1.5, 95.5 um at 100 kN.
  EXPECT_NEAR(k, 1.072e11, 0.0005e11);
  EXPECT_NEAR(exact, 95.5e-6, 0.05e-6);
  std::printf("[hertz] k = %.5e N/m^1.5, point penetration %.6e m (Hertz %.6e m)\n", k,
              s.penetration, exact);
}

// The distributed bed (eqs. 9-11) is scaled so that a round wheel on a rigid flat rail gives
// eq. (8) in the continuum; the simulator integrates it with the trapezoid rule on 161 rays,
// 1 mm apart, across a contact ~19 mm long. Two effects separate the discrete model from
// eq. (8) with R = R_W:
//  * the rail bends under the load, curvature kappa = w'' < 0 (down positive), so the bodies
//    conform: the bed integral gives eq. (8) with 1/R_eff = 1/R_W + w'' and the penetration
//    changes by -(1/3) R_W |w''| (delta ~ R^(-1/3)), a physical, not a numerical, difference;
//  * the trapezoid rule on a cap q(s) ~ (a^2 - s^2) that ends with a kink between rays, spacing
//    h, half-length a = sqrt(2 R delta): the smooth part errs by h^2/(4 a^2) of the force, each
//    kink by at most h^2 |q'(a)| / 8, together <= (5/8) (h/a)^2 of the force and, with
//    delta ~ F^(2/3), <= (5/12) (h/a)^2 of the penetration (0.44% for 161 rays, h = 1 mm).
struct DistributedResult {
  double penetration, hertz_round, hertz_curved;  // m
  double quadrature_bound, curvature_effect;      // relative
};
DistributedResult DistributedPenetration(int points) {
  Case c;
  c.wheel.defect.type = DefectType::kNone;
  c.contact.model = ContactModel::kDistributed;
  c.contact.points = points;
  Simulation sim(c);
  const StaticState s = sim.SolveStatic();
  // Mean rail curvature over the contact (+-10 mm) from the static rail deflection.
  const double x = c.vehicle.start_position, dx = 0.01;
  const double curvature = (sim.RailDeflection(s.displacement, x + dx) - 2 * s.rail_deflection +
                            sim.RailDeflection(s.displacement, x - dx)) /
                           (dx * dx);
  const double k_round = PaperHertzConstant(c);
  const double k_curved = analytic::HertzSphereConstant(
      c.rail.youngs_modulus, c.rail.poisson_ratio, c.wheel.youngs_modulus, c.wheel.poisson_ratio,
      1.0 / (1.0 / c.wheel.radius + curvature));
  DistributedResult r;
  r.penetration = s.penetration;
  r.hertz_round = analytic::PowerLawPenetration(s.wheel_load, k_round, 1.5);
  r.hertz_curved = analytic::PowerLawPenetration(s.wheel_load, k_curved, 1.5);
  const double h = 2 * c.contact.zone_half_width / (points - 1);
  const double a = std::sqrt(2 * c.wheel.radius * r.hertz_round);
  r.quadrature_bound = 5.0 / 12.0 * (h / a) * (h / a);
  r.curvature_effect = c.wheel.radius * std::abs(curvature) / 3;
  return r;
}

TEST(VerificationStaticHertz, DistributedContactPenetrationIsHertzWithinQuadratureError) {
  for (int points : {161, 641}) {
    const DistributedResult r = DistributedPenetration(points);
    const double error_round = (r.penetration - r.hertz_round) / r.hertz_round;
    const double error_curved = (r.penetration - r.hertz_curved) / r.hertz_curved;
    // Against eq. (8) with the rail's curvature: the quadrature bound.
    const double curved_tolerance = r.quadrature_bound;
    // Against eq. (8) for a flat rail: plus the conformity of the bent rail.
    const double round_tolerance = r.quadrature_bound + r.curvature_effect;
    EXPECT_LE(std::abs(error_curved), curved_tolerance) << points << " rays";
    EXPECT_LE(std::abs(error_round), round_tolerance) << points << " rays";
    std::printf(
        "[hertz] distributed, %d rays: error %.3e vs eq. 8 (tolerance %.3e), %.3e vs eq. 8 on "
        "the bent rail (tolerance %.3e)\n",
        points, error_round, round_tolerance, error_curved, curved_tolerance);
  }
}

}  // namespace
}  // namespace wt
