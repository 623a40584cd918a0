// Runs of the paper case (data/cases/paper-60kmh.toml) with nonlinear supports (issue 15):
// a bilinear pad that never reaches its knee is the linear run; a sleeper hanging over a 1 mm
// void gives the same contact force and sleeper motion with the modal and the direct solver;
// halving the time step barely moves the peak force; and over a whole run every one-sided
// element obeys complementarity (no pull, no force while open) and the void closes and opens.
//
// The wheel starts above sleeper 4, passes sleeper 8 at ~0.13 s and hits with the flat at
// 0.14 s: runs of 0.16-0.2 s hold the hanging sleeper's loading and the first impact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "model/case_io.h"
#include "model/simulation.h"

namespace wt {
namespace {

// Both runs take the same path through the same linear algebra; the never-kinked bilinear pad's
// difference force is exactly zero, and only the local Newton set grows: its stop, 1e-13 m
// (contact.newton_tolerance) times a Hertz stiffness ~2e9 N/m, is ~5e-10 of the peak (measured
// 7e-10 modal, 0 direct).
constexpr double kSamePathTolerance = 1e-8;  // relative to the peak contact force
// The issue's solver agreement for the hanging sleeper: contact force as issue 3's (0.1 %),
// the sleeper's displacement 1 % (the modal solver truncates the track's modes at 20 kHz).
// The force: max |difference| / peak while the wheel loads the void (before the flat), and
// issue 3's peak-or-RMS measure over the whole run.
constexpr double kForceAgreement = 1e-3;
constexpr double kDisplacementAgreement = 1e-2;  // max |difference| / max |displacement|
// The pointwise difference over the flat's impact: the landing's front rises by ~1e5 N in a
// few steps, so the solvers' slightly different landing instants give 0.32 % of the peak on
// the linear paper case (measured) and 0.30 % with the void; 0.5 % bounds it.
constexpr double kLandingFront = 5e-3;  // max |difference| / peak over the whole run
constexpr double kBeforeFlat = 0.135;   // s: the flat reaches the rail at ~0.137 s
// The issue's time-step convergence of the peak contact force.
constexpr double kStepConvergence = 5e-3;  // relative

constexpr int kHangingSleeper = 7;   // 0-based: sleeper 8
constexpr double kVoid = 1e-3;       // m, the gap under it
constexpr double kImpactRun = 0.16;  // s: through the first impact at 0.14 s
constexpr double kGapRun = 0.2;      // s: the hanging sleeper loaded, unloaded, then the impact

Case PaperCase(SolverKind solver, double duration) {
  Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
  c.integration.solver = solver;
  c.simulation.duration = duration;
  return c;
}

double DynamicWeight(const Case& c) {
  double total = 0.0;
  for (double m : c.vehicle.masses) total += m;
  return total * c.simulation.gravity;
}

void AddVoid(Case* c) {
  SupportOverride o;
  o.sleepers = {kHangingSleeper + 1};
  o.ballast_gap = std::vector<double>{kVoid, 0.0, 0.0, 0.0};
  c->track.overrides.push_back(o);
}

// What a run gives, step by step (after each accepted step), and its complementarity record.
struct Trace {
  std::vector<double> force;            // N, contact force
  std::vector<double> hanging_sleeper;  // m, displacement of sleeper 8
  double peak = 0.0;                    // N, largest contact force
  long pulls = 0;                       // one-sided elements with force < 0
  long open_with_force = 0;             // ... with compression <= gap and force != 0
  long contact_flag_wrong = 0;          // in_contact != (force > 0)
  long closings = 0, openings = 0;      // changes of in_contact of one-sided elements
  long first_closing = -1;              // step index of the first closing (-1: none)
};

void CheckComplementarity(const NonlinearSupports& supports, std::vector<bool>* was_in_contact,
                          Trace* trace) {
  for (size_t i = 0; i < supports.elements().size(); ++i) {
    const SupportLaw& law = supports.elements()[i].law;
    if (!law.one_sided()) continue;
    const SupportElementState& state = supports.accepted()[i];
    if (state.force < 0.0) ++trace->pulls;
    if (state.compression <= law.gap && state.force != 0.0) ++trace->open_with_force;
    if (state.in_contact != (state.force > 0.0)) ++trace->contact_flag_wrong;
    if (state.in_contact && !(*was_in_contact)[i]) {
      if (trace->closings++ == 0) trace->first_closing = static_cast<long>(trace->force.size()) - 1;
    }
    if (!state.in_contact && (*was_in_contact)[i]) ++trace->openings;
    (*was_in_contact)[i] = state.in_contact;
  }
}

// The run of Simulation::Record without the recorder: static state, then the steps.
Trace RunCase(const Case& c) {
  Simulation simulation(c);
  const StaticState start = simulation.SolveStatic();
  std::unique_ptr<TimeIntegrator> integrator = simulation.MakeIntegrator();
  const int sleeper_dof = simulation.track().sleeper_dof(kHangingSleeper);
  const std::vector<int> observed = {sleeper_dof};
  integrator->Observe(observed, {});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(simulation.dofs());
  integrator->Initialize(0.0, start.displacement, zero, zero);
  const long steps = std::lround(c.simulation.duration / c.simulation.time_step);
  Trace trace;
  trace.force.reserve(steps);
  trace.hanging_sleeper.reserve(steps);
  const NonlinearSupports* supports = simulation.supports();
  std::vector<bool> in_contact;
  if (supports)
    for (const SupportElementState& s : supports->accepted()) in_contact.push_back(s.in_contact);
  for (long step = 1; step <= steps; ++step) {
    integrator->Step();
    trace.force.push_back(simulation.contact().accepted().force);
    trace.hanging_sleeper.push_back(integrator->displacement()(sleeper_dof));
    trace.peak = std::max(trace.peak, trace.force.back());
    if (supports) CheckComplementarity(*supports, &in_contact, &trace);
  }
  return trace;
}

// max |a - b| / max |reference| over the first `count` steps (all by default).
double MaxDifference(const std::vector<double>& a, const std::vector<double>& b,
                     const std::vector<double>& reference, size_t count = SIZE_MAX) {
  EXPECT_EQ(a.size(), b.size());
  double difference = 0.0, scale = 0.0;
  for (size_t i = 0; i < std::min({a.size(), b.size(), count}); ++i) {
    difference = std::max(difference, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(reference[i]));
  }
  return difference / scale;
}

// Issue 3's measure (model/solver_comparison.h): the larger of the peak's relative deviation
// and rms(a - reference) / rms(reference).
double PeakOrRmsDeviation(const std::vector<double>& a, const std::vector<double>& reference) {
  double peak = 0.0, peak_reference = 0.0, diff2 = 0.0, reference2 = 0.0;
  for (size_t i = 0; i < std::min(a.size(), reference.size()); ++i) {
    peak = std::max(peak, std::abs(a[i]));
    peak_reference = std::max(peak_reference, std::abs(reference[i]));
    diff2 += (a[i] - reference[i]) * (a[i] - reference[i]);
    reference2 += reference[i] * reference[i];
  }
  return std::max(std::abs(peak - peak_reference) / peak_reference, std::sqrt(diff2 / reference2));
}

// The hanging sleeper's runs, shared by the tests of one process (key: solver, time step).
const Trace& VoidRun(SolverKind solver, double time_step, double duration) {
  static std::map<std::tuple<SolverKind, double, double>, Trace> runs;
  const auto key = std::tuple{solver, time_step, duration};
  auto it = runs.find(key);
  if (it == runs.end()) {
    Case c = PaperCase(solver, duration);
    c.simulation.time_step = time_step;
    AddVoid(&c);
    it = runs.emplace(key, RunCase(c)).first;
  }
  return it->second;
}

// A measured number for the test's XML record.
std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

const char* SolverName(SolverKind solver) {
  return solver == SolverKind::kModal ? "modal" : "direct";
}

// (a) The bilinear pad at sleepers 6-10 with its knee far beyond any compression.
void ExpectBilinearBelowKneeIsLinear(SolverKind solver) {
  const Case linear = PaperCase(solver, kImpactRun);
  Case bilinear = linear;
  SupportOverride o;
  o.sleepers = {6, 7, 8, 9, 10};
  o.pad_law = SupportLawKind::kBilinear;
  o.pad_knee = 1.0;  // m: a thousand times any pad compression
  o.pad_stiffness_beyond_knee = 2 * linear.track.support.pad_stiffness;
  bilinear.track.overrides.push_back(o);
  const Trace reference = RunCase(linear), result = RunCase(bilinear);
  ASSERT_GT(reference.peak, 1.5 * DynamicWeight(linear));  // the impact is in the run
  const double difference = MaxDifference(result.force, reference.force, reference.force);
  EXPECT_LE(difference, kSamePathTolerance);
  testing::Test::RecordProperty(std::string("max_force_difference_") + SolverName(solver),
                                Scientific(difference));
}

// (c) Halving the time step, with the void.
void ExpectStepConvergence(SolverKind solver) {
  const Trace& coarse = VoidRun(solver, 5e-6, kImpactRun);
  const Trace& fine = VoidRun(solver, 2.5e-6, kImpactRun);
  ASSERT_GT(fine.closings, 0);
  const double change = std::abs(fine.peak - coarse.peak) / fine.peak;
  EXPECT_LT(change, kStepConvergence) << coarse.peak << " N against " << fine.peak << " N";
  testing::Test::RecordProperty(std::string("peak_change_") + SolverName(solver),
                                Scientific(change));
}

TEST(NonlinearSupportDynamic, BilinearPadBelowItsKneeIsTheLinearRunModal) {
  ExpectBilinearBelowKneeIsLinear(SolverKind::kModal);
}

// Two direct runs of 32000 steps: ~2 s alone, more on a loaded machine.
TEST(NonlinearSupportRunDirect, BilinearPadBelowItsKneeIsTheLinearRun) {
  ExpectBilinearBelowKneeIsLinear(SolverKind::kDirect);
}

TEST(NonlinearSupportDynamic, HangingSleeperModalAgreesWithDirect) {
  const Trace& direct = VoidRun(SolverKind::kDirect, 5e-6, kGapRun);
  const Trace& modal = VoidRun(SolverKind::kModal, 5e-6, kGapRun);
  const auto before_flat = static_cast<size_t>(std::lround(kBeforeFlat / 5e-6));
  // The void closes under the approaching wheel, before the flat: in the compared window.
  ASSERT_GE(direct.first_closing, 0);
  ASSERT_LT(static_cast<size_t>(direct.first_closing), before_flat);
  const double approach = MaxDifference(modal.force, direct.force, direct.force, before_flat);
  const double whole = MaxDifference(modal.force, direct.force, direct.force);
  const double issue3 = PeakOrRmsDeviation(modal.force, direct.force);
  const double sleeper =
      MaxDifference(modal.hanging_sleeper, direct.hanging_sleeper, direct.hanging_sleeper);
  EXPECT_LT(approach, kForceAgreement);
  EXPECT_LT(issue3, kForceAgreement);
  EXPECT_LT(whole, kLandingFront);
  EXPECT_LT(sleeper, kDisplacementAgreement);
  RecordProperty("force_difference_before_flat", Scientific(approach));
  RecordProperty("force_difference_whole_run", Scientific(whole));
  RecordProperty("force_peak_or_rms", Scientific(issue3));
  RecordProperty("sleeper_difference", Scientific(sleeper));
}

TEST(NonlinearSupportDynamic, HalvingTheStepBarelyMovesThePeakForceModal) {
  ExpectStepConvergence(SolverKind::kModal);
}

// Direct runs of 32000 and 64000 steps: ~3 s.
TEST(NonlinearSupportRunDirect, HalvingTheStepBarelyMovesThePeakForce) {
  ExpectStepConvergence(SolverKind::kDirect);
}

TEST(NonlinearSupportDynamic, OneSidedElementsNeverPullAndCarryNothingWhileOpen) {
  for (SolverKind solver : {SolverKind::kModal, SolverKind::kDirect}) {
    SCOPED_TRACE(SolverName(solver));
    const Trace& run = VoidRun(solver, 5e-6, kGapRun);
    EXPECT_EQ(run.pulls, 0);
    EXPECT_EQ(run.open_with_force, 0);
    EXPECT_EQ(run.contact_flag_wrong, 0);
    // The void closes under the wheel and opens after it (or in the impact's rebound).
    EXPECT_GE(run.closings, 1);
    EXPECT_GE(run.openings, 1);
  }
}

}  // namespace
}  // namespace wt
