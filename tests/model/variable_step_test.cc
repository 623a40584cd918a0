// The modal solver's variable step (integration.max_step_factor): on a window of the paper
// case with its first flat impact, the runs with a longer step away from the impact agree with
// the direct solver (solver_comparison.h, the tolerances) and with the fixed-step modal
// run, take a measured fraction of the steps, and do not step over the impact; with an
// irregular rail (no hint) and at factor 1 the run is the fixed-step run, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "model/case_io.h"
#include "model/simulation.h"
#include "model/solver_comparison.h"

namespace wt {
namespace {

// The tolerances (tests/model/solver_agreement_test.cc).
constexpr double kVariableStepTight = 1e-3;     // contact force, penetration, vehicle accelerations
constexpr double kVariableStepRailLp5k = 1e-2;  // rail accelerations low-passed at 5 kHz
// Against the fixed-step modal run: what the variable step adds. Measured on this window
// (wheeltrack simulate ... --set simulation.duration=0.2, RMS of the difference): vehicle
// accelerations 1.6e-4 at factor 8 and 1.9e-4 at 16, contact force and penetration < 3.1e-5,
// the low-passed rail accelerations 9.0e-4 and 1.16e-3 (the post-impact ringing integrated once
// the step grows again); the bounds leave 2x.
constexpr double kAgainstFixed = 4e-4;
constexpr double kRailAgainstFixed = 2.5e-3;
// Steps taken of 40,000 on the window: 8,363 at factor 8 (4.78x fewer), 6,622 at 16 (6.04x):
// ~16 ms around the impact stay fine. The bounds leave ~10 %.
constexpr double kMinReduction8 = 4.3, kMinReduction16 = 5.4;

Case WindowCase(std::vector<std::string> overrides) {
  overrides.push_back("simulation.duration=0.2");  // the first impact at 0.14 s and its decay
  Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml", overrides);
  c.output.rail_accel_lowpass_hz = 5000.0;
  return c;
}

SimulationResult RunModal(int max_step_factor, std::vector<std::string> overrides = {}) {
  overrides.push_back("integration.solver=modal");
  overrides.push_back("integration.max_step_factor=" + std::to_string(max_step_factor));
  Simulation simulation(WindowCase(overrides));
  return simulation.Run();
}

// "..., N steps taken of M)" in the solver line; M when the step is fixed.
long StepsTaken(const RunSummary& summary) {
  const std::string key = " steps taken of ";
  const size_t at = summary.integrator.find(key);
  if (at == std::string::npos) {
    EXPECT_EQ(summary.steps_taken, summary.steps);
    return summary.steps;
  }
  const size_t start = summary.integrator.rfind(' ', at - 1) + 1;
  EXPECT_EQ(std::stol(summary.integrator.substr(at + key.size())), summary.steps);
  const long taken = std::stol(summary.integrator.substr(start, at - start));
  EXPECT_EQ(summary.steps_taken, taken) << "summary.json's solver.steps_taken";
  return taken;
}

// The runs shared by the tests (each takes 0.2-1.5 s).
class VariableStep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Case direct_case = WindowCase({"integration.solver=direct"});
    direct_ = std::make_unique<SimulationResult>(Simulation(direct_case).Run());
    fixed_ = std::make_unique<SimulationResult>(RunModal(1));
    factor8_ = std::make_unique<SimulationResult>(RunModal(8));
    factor16_ = std::make_unique<SimulationResult>(RunModal(16));
  }
  static void TearDownTestSuite() {
    direct_.reset();
    fixed_.reset();
    factor8_.reset();
    factor16_.reset();
  }
  static std::unique_ptr<SimulationResult> direct_, fixed_, factor8_, factor16_;
};
std::unique_ptr<SimulationResult> VariableStep::direct_, VariableStep::fixed_,
    VariableStep::factor8_, VariableStep::factor16_;

void ExpectWithin(const SolverDeviation& d, double tight, double rail) {
  EXPECT_LT(d.contact_force, tight);
  EXPECT_LT(d.penetration, tight);
  EXPECT_LT(d.vehicle_accel, tight);
  EXPECT_LT(d.rail_accel_lp5k, rail);
}

TEST_F(VariableStep, AgreesWithTheDirectSolver) {
  ASSERT_EQ(direct_->summary.impacts.size(), 1u);  // the window covers the first impact
  for (const SimulationResult* run : {factor8_.get(), factor16_.get()})
    ExpectWithin(CompareRuns(*direct_, *run), kVariableStepTight, kVariableStepRailLp5k);
}

TEST_F(VariableStep, AgreesWithTheFixedStep) {
  for (const SimulationResult* run : {factor8_.get(), factor16_.get()})
    ExpectWithin(CompareRuns(*fixed_, *run), kAgainstFixed, kRailAgainstFixed);
}

TEST_F(VariableStep, TakesFewerSteps) {
  const long steps = fixed_->summary.steps;
  ASSERT_EQ(steps, 40000);
  EXPECT_EQ(StepsTaken(fixed_->summary), steps);
  EXPECT_EQ(factor8_->summary.steps, steps);
  EXPECT_EQ(factor16_->summary.steps, steps);
  EXPECT_GT(static_cast<double>(steps) / StepsTaken(factor8_->summary), kMinReduction8);
  EXPECT_GT(static_cast<double>(steps) / StepsTaken(factor16_->summary), kMinReduction16);
}

TEST_F(VariableStep, DoesNotStepOverTheImpact) {
  // The hint ends the long steps before the flat reaches the contact zone: the impact, the
  // contact loss and the landing are those of the fixed step to within one fine step.
  const double dt = 5e-6;
  const RunSummary& fixed = fixed_->summary;
  ASSERT_EQ(fixed.impacts.size(), 1u);
  ASSERT_FALSE(fixed.contact_loss.empty());
  for (const SimulationResult* run : {factor8_.get(), factor16_.get()}) {
    const RunSummary& s = run->summary;
    ASSERT_EQ(s.impacts.size(), 1u);
    EXPECT_NEAR(s.impacts[0].time_s, fixed.impacts[0].time_s, dt);
    EXPECT_NEAR(s.impacts[0].landing_s, fixed.impacts[0].landing_s, dt);
    ASSERT_EQ(s.contact_loss.size(), fixed.contact_loss.size());
    EXPECT_NEAR(s.contact_loss[0].start_s, fixed.contact_loss[0].start_s, dt);
    // Every step recorded, on the fine grid (interpolated where the step was long).
    ASSERT_EQ(run->step_time.size(), fixed_->step_time.size());
    for (size_t i = 0; i < run->step_time.size(); i += 997)
      EXPECT_NEAR(run->step_time[i], fixed_->step_time[i], 1e-12);
  }
}

TEST(VariableStepHint, ContactSmoothUntilTheFlatComesWithinReach) {
  Simulation simulation(WindowCase({}));
  const WheelRailContact& contact = simulation.contact();
  EXPECT_EQ(contact.SmoothUntil(0.0), 0.0);               // no accepted contact yet: no bound
  simulation.SolveStatic();                               // the wheel at rest on the rail
  const double passage = contact.defect_passage_time(0);  // ~0.14 s
  ASSERT_GT(passage, 0.1);
  // Reach: the chord's half angle asin(L / 2R) + the largest |psi| of the rays in contact (the
  // flat only removes material) + 1 ms of rotation.
  const double radius = 0.495, speed = 60.0 / 3.6;
  double patch = 0.0;
  for (size_t k = 0; k < contact.ray_offsets().size(); ++k)
    if (contact.load_distribution()[k] > 0.0)
      patch = std::max(patch, std::asin(std::abs(contact.ray_offsets()[k]) / radius));
  ASSERT_GT(patch, 0.005 / radius);  // the static patch: ~9 mm either side
  const double reach =
      std::asin(0.05 / radius) + patch + speed / radius * WheelRailContact::kSmoothMargin;
  const double entry = passage - reach * radius / speed;
  constexpr double kRoundOff = 1e-12;  // s
  EXPECT_NEAR(contact.SmoothUntil(0.0), entry, kRoundOff);
  EXPECT_NEAR(contact.SmoothUntil(0.05), entry, kRoundOff);
  EXPECT_EQ(contact.SmoothUntil(entry + 1e-6), entry + 1e-6);  // within reach: no hint
  EXPECT_EQ(contact.SmoothUntil(passage), passage);
  // After the flat has passed, the next turn's entry.
  const double period = 2 * std::numbers::pi * radius / speed;
  EXPECT_NEAR(contact.SmoothUntil(passage + 0.5 * period), entry + period, 1e-9);
}

TEST(VariableStepHint, IrregularRailTakesOnlyFineStepsBitForBit) {
  // No hint with a rail irregularity: every step is fine, and the run is the fixed-step run
  // exactly (the cached constants of the fine step are the fixed step's).
  const std::vector<std::string> rough = {
      "irregularity.type=harmonic", "irregularity.amplitude=2e-5", "irregularity.wavelength=0.3",
      "simulation.duration=0.05"};
  const SimulationResult fixed = RunModal(1, rough);
  const SimulationResult variable = RunModal(16, rough);
  EXPECT_EQ(StepsTaken(variable.summary), variable.summary.steps);
  ASSERT_EQ(fixed.step_force.size(), variable.step_force.size());
  for (size_t i = 0; i < fixed.step_force.size(); ++i)
    ASSERT_EQ(fixed.step_force[i], variable.step_force[i]) << "step " << i;
  ASSERT_EQ(fixed.groups.size(), variable.groups.size());
  for (size_t g = 0; g < fixed.groups.size(); ++g)
    for (size_t c = 0; c < fixed.groups[g].channels.size(); ++c)
      ASSERT_EQ(fixed.groups[g].channels[c].values, variable.groups[g].channels[c].values)
          << fixed.groups[g].channels[c].name;
}

TEST(VariableStepOutput, DecimatedRowsAreTheFullRateRows) {
  // output.every = 4 and load_distribution_every = 40 with a variable step: the rows and the
  // snapshots are those of the full-rate output at the same steps, interpolated alike.
  const std::vector<std::string> shorter = {"simulation.duration=0.03"};
  const SimulationResult full = RunModal(16, shorter);
  std::vector<std::string> decimated = shorter;
  decimated.push_back("output.every=4");
  const SimulationResult every4 = RunModal(16, decimated);
  ASSERT_LT(StepsTaken(every4.summary), every4.summary.steps / 4);  // long steps were taken
  for (size_t g = 0; g < full.groups.size(); ++g)
    for (size_t c = 0; c < full.groups[g].channels.size(); ++c) {
      const std::vector<double>& a = full.groups[g].channels[c].values;
      const std::vector<double>& b = every4.groups[g].channels[c].values;
      ASSERT_EQ(b.size(), (a.size() - 1) / 4 + 1);
      for (size_t row = 0; row < b.size(); ++row)
        ASSERT_EQ(b[row], a[4 * row]) << full.groups[g].channels[c].name << " row " << row;
    }
  ASSERT_EQ(full.load_values.size(), every4.load_values.size());
  for (size_t k = 0; k < full.load_values.size(); ++k) {
    EXPECT_EQ(full.load_times[k], every4.load_times[k]);
    EXPECT_EQ(full.load_values[k], every4.load_values[k]);
  }
}

}  // namespace
}  // namespace wt
