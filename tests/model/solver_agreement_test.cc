// The modal solver against the direct reference on full cases (issue 3): contact force,
// penetration and vehicle accelerations within 0.1 %, rail accelerations low-passed at 5 kHz
// within 1 %, on the peaks and on the RMS of the difference (solver_comparison.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/case_io.h"
#include "model/simulation.h"
#include "model/solver_comparison.h"

namespace wt {
namespace {

// The tolerances.
constexpr double kTight = 1e-3;     // contact force, penetration, vehicle accelerations
constexpr double kRailLp5k = 1e-2;  // rail accelerations low-passed at 5 kHz

SolverDeviation CompareSolvers(const std::string& file, const std::vector<std::string>& overrides,
                               RunSummary* direct_summary, RunSummary* modal_summary = nullptr) {
  Case base = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/" + file, overrides);
  base.output.rail_accel_lowpass_hz = 5000.0;
  Case direct = base, modal = base;
  direct.integration.solver = SolverKind::kDirect;
  modal.integration.solver = SolverKind::kModal;
  Simulation direct_simulation(direct), modal_simulation(modal);
  const SimulationResult reference = direct_simulation.Run();
  const SimulationResult result = modal_simulation.Run();
  *direct_summary = reference.summary;
  if (modal_summary) *modal_summary = result.summary;
  EXPECT_NE(result.summary.integrator.find("modal"), std::string::npos);
  return CompareRuns(reference, result);
}

void ExpectAgreement(const SolverDeviation& d) {
  EXPECT_LT(d.contact_force, kTight);
  EXPECT_LT(d.penetration, kTight);
  EXPECT_LT(d.vehicle_accel, kTight);
  EXPECT_LT(d.rail_accel_lp5k, kRailLp5k);
}

TEST(SolverAgreement, PaperCase) {
  RunSummary direct, modal;
  const SolverDeviation d = CompareSolvers("paper-60kmh.toml", {}, &direct, &modal);
  ASSERT_EQ(direct.impacts.size(), 2u);  // the comparison covers both impacts
  ExpectAgreement(d);
  // The contact iteration starts from the force extrapolated over three steps
  // (LocalForceHistory): 1.34 evaluations a step measured, 3.0 with the linear start before.
  // 1.6 leaves room for round-off in the convergence test and catches a return to the old start.
  ASSERT_GT(modal.steps, 0);
  EXPECT_LT(static_cast<double>(modal.newton_iterations) / modal.steps, 1.6);
}

TEST(SolverAgreement, DifferentSpeed) {
  RunSummary direct;
  const SolverDeviation d = CompareSolvers("paper-60kmh.toml", {"vehicle.speed_kmh=90"}, &direct);
  ASSERT_GE(direct.impacts.size(), 2u);
  ExpectAgreement(d);
}

TEST(SolverAgreement, VoidedSleeper) {
  RunSummary direct;
  const SolverDeviation d = CompareSolvers("voided-sleeper-60kmh.toml", {}, &direct);
  ExpectAgreement(d);
}

}  // namespace
}  // namespace wt
