// A constant load moving on a beam on a Winkler foundation, below the critical speed, through
// the full simulator (static start, contact, integrator, output), against the steady-state
// closed form of Fryba (1972, ch. 9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "model/case.h"
#include "model/simulation.h"
#include "verification/analytic_solutions.h"

namespace wt {
namespace {

const Channel* FindChannel(const SimulationResult& r, const std::string& name) {
  for (const ChannelGroup& g : r.groups)
    for (const Channel& ch : g.channels)
      if (ch.name == name) return &ch;
  return nullptr;
}

// The reference functions themselves: the damped closed form reduces to Fryba's undamped one
// and to Hetenyi's static one, and the foundation carries the load.
TEST(VerificationAnalytic, MovingLoadClosedFormsAgree) {
  const double k = 140e6 / 0.5435, ei = 206e9 * 3.54e-5, m = 65.0, p = 1e5;
  const double v = 0.5 * analytic::WinklerCriticalSpeed(k, ei, m);
  const double w0 = analytic::WinklerPointLoadDeflection(p, k, ei, 0.0);
  constexpr double kRoundOff = 1e-10;  // of w0: a 4x4 eigenproblem and four residues
  for (double s : {-2.0, -0.7, -0.1, 0.0, 0.2, 1.3, 2.5}) {
    EXPECT_NEAR(analytic::WinklerMovingLoadDeflectionDamped(p, k, ei, m, 0.0, v, s),
                analytic::WinklerMovingLoadDeflection(p, k, ei, m, v, s), kRoundOff * w0);
    EXPECT_NEAR(analytic::WinklerMovingLoadDeflection(p, k, ei, m, 1e-3, s),
                analytic::WinklerPointLoadDeflection(p, k, ei, s), kRoundOff * w0);
  }
  // Under the load, undamped: the static value / sqrt(1 - alpha^2).
  EXPECT_NEAR(analytic::WinklerMovingLoadDeflection(p, k, ei, m, v, 0.0), w0 / std::sqrt(0.75),
              kRoundOff * w0);
  // k * integral of w over s = P, with damping (midpoint rule, h = 2 mm over +-20 m, tails
  // e^-30; the integrand has a slope kink at s = 0: error ~ h^2 |w''| / w0 ~ 1e-6).
  double integral = 0.0;
  const double h = 2e-3;
  for (double s = -20 + h / 2; s < 20; s += h)
    integral += k * analytic::WinklerMovingLoadDeflectionDamped(p, k, ei, m, 1e5, v, s) * h;
  EXPECT_NEAR(integral, p, 1e-5 * p);
}

struct MovingLoad {
  Case c;
  double k, ei, m, damping, v, load;
};

MovingLoad MakeCase(double speed_ratio, double last_probe, double window) {
  MovingLoad ml;
  Case& c = ml.c;
  c.track.discrete_supports = false;
  c.track.sleepers = 41;  // 21.7 m of rail
  c.rail.foundation_stiffness = 140e6 / 0.5435;
  // Foundation damping lets the start-up transient decay (rate c/2m = 770 1/s) within a few
  // metres of travel; the damped closed form accounts for it (zeta = 0.39 at the cut-off
  // frequency sqrt(k/m)).
  c.rail.foundation_damping = 1e5;
  ml.k = c.rail.foundation_stiffness;
  ml.damping = c.rail.foundation_damping;
  ml.ei = c.rail.youngs_modulus * c.rail.second_moment;
  ml.m = c.rail.mass_per_length;
  ml.v = speed_ratio * analytic::WinklerCriticalSpeed(ml.k, ml.ei, ml.m);
  // A light wheel pressed by a large gravity: the load is P = M g = 100 kN while the wheel's
  // inertia force M a stays far below 1% of P (checked), so the Hertz spring in series
  // transmits a constant force.
  c.vehicle.masses = {10.0};
  c.vehicle.names = {"wheel"};
  c.vehicle.stiffness = {};
  c.vehicle.damping = {};
  c.vehicle.contact_damper = ContactDamperMode::kNone;
  c.simulation.gravity = 1e4;
  ml.load = 10.0 * 1e4;
  c.vehicle.speed_kmh = ml.v * 3.6;
  c.vehicle.start_position = 3.0;
  c.wheel.defect.type = DefectType::kNone;
  c.contact.model = ContactModel::kPoint;
  c.simulation.time_step = 2e-5;
  // Until the load is `window` past the last probe; it stays >= 6 m (9/beta) from the rail end.
  c.simulation.duration = (last_probe + window - c.vehicle.start_position) / ml.v;
  c.output.rail_nodes = {};
  c.output.sleepers = {};
  c.output.rail_accel_lowpass_hz = 0;
  return ml;
}

TEST(VerificationMovingLoad, WinklerBeamMatchesSteadyStateBelowCriticalSpeed) {
  // Error budget, relative to the peak steady deflection: the start-up transient (<= 15% of
  // the peak at t = 0) decays as e^(-c t / 2m) to < 2e-5 by the time the load is 2 m before
  // the first probe; the Newmark and mesh errors measured at dt = 1e-5..2e-5, 10..20
  // elements per bay are ~2e-5. 5e-4 is a 10x margin; using the static or the undamped
  // shape instead misses by > 5% (checked below).
  constexpr double kTolerance = 5e-4;
  constexpr double kForceTolerance = 0.01;  // the contact force stays within 1% of P
  constexpr double kWindow = 2.0;           // m each side of the load (3.4 / beta)
  const std::vector<double> probes = {12.0, 13.0};
  for (double speed_ratio : {0.3, 0.5}) {
    MovingLoad ml = MakeCase(speed_ratio, probes.back(), kWindow);
    ml.c.output.rail_positions = probes;
    Simulation sim(ml.c);
    const SimulationResult r = sim.Run();
    ASSERT_EQ(r.time.size(), r.step_force.size());
    double w_peak = 0.0;  // the largest steady deflection (behind the load when damped)
    for (double s = -1.0; s <= 1.0; s += 1e-3)
      w_peak = std::max(w_peak, analytic::WinklerMovingLoadDeflectionDamped(
                                    ml.load, ml.k, ml.ei, ml.m, ml.damping, ml.v, s));
    double worst = 0.0, worst_static = 1e300, worst_undamped = 1e300, worst_massless = 1e300;
    double force_error = 0.0;
    for (double x : probes) {
      char name[64];
      std::snprintf(name, sizeof name, "x%gm_displacement", x);
      const Channel* channel = FindChannel(r, name);
      ASSERT_NE(channel, nullptr) << name;
      double probe_static = 0.0, probe_undamped = 0.0, probe_massless = 0.0;
      for (size_t i = 0; i < r.time.size(); ++i) {
        const double s = x - (ml.c.vehicle.start_position + ml.v * r.time[i]);
        if (std::abs(s) > kWindow) continue;
        const double fe = channel->values[i];
        const double exact = analytic::WinklerMovingLoadDeflectionDamped(ml.load, ml.k, ml.ei, ml.m,
                                                                         ml.damping, ml.v, s);
        worst = std::max(worst, std::abs(fe - exact) / w_peak);
        probe_static = std::max(
            probe_static,
            std::abs(fe - analytic::WinklerPointLoadDeflection(ml.load, ml.k, ml.ei, s)) / w_peak);
        probe_undamped =
            std::max(probe_undamped, std::abs(fe - analytic::WinklerMovingLoadDeflection(
                                                       ml.load, ml.k, ml.ei, ml.m, ml.v, s)) /
                                         w_peak);
        // The rail's inertia (m v^2 w'') left out: only the foundation's damping remains.
        probe_massless = std::max(
            probe_massless, std::abs(fe - analytic::WinklerMovingLoadDeflectionDamped(
                                              ml.load, ml.k, ml.ei, 1e-9, ml.damping, ml.v, s)) /
                                w_peak);
        force_error = std::max(force_error, std::abs(r.step_force[i] / ml.load - 1));
      }
      worst_static = std::min(worst_static, probe_static);
      worst_undamped = std::min(worst_undamped, probe_undamped);
      worst_massless = std::min(worst_massless, probe_massless);
    }
    EXPECT_LE(worst, kTolerance) << "v / v_cr = " << speed_ratio;
    EXPECT_LE(force_error, kForceTolerance) << "v / v_cr = " << speed_ratio;
    // The comparison discriminates: the wrong references are far off.
    EXPECT_GT(worst_static, 10 * kTolerance);
    EXPECT_GT(worst_undamped, 10 * kTolerance);
    EXPECT_GT(worst_massless, 10 * kTolerance);
    std::printf(
        "[moving load] v = %.1f m/s (%.1f v_cr): max error %.2e of the peak %.4e m; static "
        "shape off by %.2e, undamped by %.2e, inertia-free by %.2e; contact force within %.2e "
        "of P\n",
        ml.v, speed_ratio, worst, w_peak, worst_static, worst_undamped, worst_massless,
        force_error);
  }
}

}  // namespace
}  // namespace wt
