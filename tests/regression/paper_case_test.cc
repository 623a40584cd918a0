// The paper case as a regression (paper-parameters.md, "What the paper reports"): 730 unknowns,
// a 100 kN static wheel load, two impacts within 0.4 s and contact lost at each. The 61 g and
// the impact times are compared in docs/validation.md, not asserted: the calibration fits them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/case_io.h"
#include "model/simulation.h"

namespace wt {
namespace {

Case PaperCase() {
  return LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
}

class PaperCase60 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Case c = PaperCase();
    c.output.every = 10;
    c.output.rail_accel_lowpass_hz = 0;
    simulation_ = new Simulation(c);
    result_ = new SimulationResult(simulation_->Run());
  }
  static void TearDownTestSuite() {
    delete result_;
    delete simulation_;
  }
  static Simulation* simulation_;
  static SimulationResult* result_;
};
Simulation* PaperCase60::simulation_ = nullptr;
SimulationResult* PaperCase60::result_ = nullptr;

TEST_F(PaperCase60, Has730Unknowns) {
  // 301 rail nodes x 2 + 31 sleepers x 4 + 4 vehicle masses (paper-parameters.md).
  EXPECT_EQ(result_->summary.dofs, 730);
  EXPECT_EQ(simulation_->track().rail_nodes(), 301);
  // Node 31 (0-based 30) sits at sleeper 4 (0-based 3).
  EXPECT_EQ(simulation_->track().sleeper_node(3), 30);
}

TEST_F(PaperCase60, StaticWheelLoadIs100kN) {
  // The paper's 0.1 MN, within the 0.5 %.
  constexpr double kTolerance = 0.005;
  EXPECT_NEAR(result_->summary.static_state.wheel_load / 100e3, 1.0, kTolerance);
  // Equilibrium itself: the contact force equals the vehicle weight to solver precision.
  constexpr double kEquilibrium = 1e-6;  // N, static Newton tolerance
  EXPECT_NEAR(result_->summary.static_state.wheel_load, 10193.0 * 9.81, kEquilibrium * 1e3);
}

TEST_F(PaperCase60, TwoImpactsOneRevolutionApart) {
  const auto& impacts = result_->summary.impacts;
  ASSERT_EQ(impacts.size(), 2u);
  const double revolution = 2 * std::numbers::pi * 0.495 / (60 / 3.6);  // 0.1866 s
  // The landing repeats each revolution; the force peak may move by a fraction of a ms with
  // the state of the track, so 1 ms.
  constexpr double kSpacing = 1e-3;  // s
  EXPECT_NEAR(impacts[1].time_s - impacts[0].time_s, revolution, kSpacing);
  for (const ImpactEvent& e : impacts) EXPECT_GT(e.peak_force_N, 2 * 100e3);
}

TEST_F(PaperCase60, ContactIsLostAtEachImpact) {
  // Each impact is a landing after a flight: a contact-loss interval ends just before it.
  for (const ImpactEvent& e : result_->summary.impacts) {
    ASSERT_TRUE(std::isfinite(e.landing_s));
    bool found = false;
    for (const ContactLossInterval& l : result_->summary.contact_loss)
      found = found ||
              (l.end_s < e.landing_s && e.landing_s - l.end_s < 1e-4 && l.end_s - l.start_s > 1e-4);
    EXPECT_TRUE(found) << "no flight before the landing at " << e.landing_s << " s";
  }
}

TEST_F(PaperCase60, ForceIsZeroExactlyWhenNoRayPenetrates) {
  // Loss of contact: no force while the largest penetration is negative.
  const auto& groups = result_->groups;
  const auto& contact = groups.back();
  ASSERT_EQ(contact.file, "contact.csv");
  const auto& force = result_->Find("contact_force").values;
  const auto& penetration = result_->Find("penetration").values;
  for (size_t i = 0; i < force.size(); ++i) {
    if (penetration[i] < 0) {
      EXPECT_EQ(force[i], 0.0) << "row " << i;
    }
    EXPECT_GE(force[i], 0.0);
  }
}

// Impacts repeat every wheel revolution 2 pi R / V, at several speeds.
TEST(Impacts, OneRevolutionApartAtSeveralSpeeds) {
  for (double speed_kmh : {30.0, 60.0, 90.0}) {
    Case c = PaperCase();
    const double speed = speed_kmh / 3.6;
    const double revolution = 2 * std::numbers::pi * c.wheel.radius / speed;
    c.vehicle.speed_kmh = speed_kmh;
    c.wheel.defect_angle = 0.03 * speed / c.wheel.radius;  // first passage at 0.03 s
    c.simulation.duration = 0.06 + 2 * revolution;         // three passages
    c.simulation.time_step = 2e-5;  // resolves the 1.4 ms contact period 70 times
    c.output.every = 50;
    c.output.rail_accel_lowpass_hz = 0;
    c.output.load_distribution_every = 1000;
    ValidateCase(c, "test");
    const RunSummary s = Simulation(c).Run().summary;
    ASSERT_EQ(s.impacts.size(), 3u) << speed_kmh << " km/h";
    // The landing instant is set by the geometry; 0.5 ms covers the dynamics' scatter.
    constexpr double kSpacing = 5e-4;  // s
    for (int i = 0; i + 1 < 3; ++i)
      EXPECT_NEAR(s.impacts[i + 1].time_s - s.impacts[i].time_s, revolution, kSpacing)
          << speed_kmh << " km/h";
  }
}

}  // namespace
}  // namespace wt
