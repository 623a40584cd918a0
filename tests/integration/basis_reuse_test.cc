// ComplexModes::Shared's basis reuse on the paper track (726 DOFs, 20 kHz cutoff): the modes of
// another support against the exact setup, the damping-only change bit-identical, independence
// of the order of evaluations, and full modal runs against the exact modes and the direct solver.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "integration/complex_modes.h"
#include "model/case_io.h"
#include "model/simulation.h"
#include "model/solver_comparison.h"

namespace wt {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

struct Support {
  double pad_stiffness = 1.0, ballast_stiffness0 = 1.0, pad_damping = 1.0;  // factors
};

Case PaperCase(const Support& s, SolverKind solver, bool reuse) {
  Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
  c.integration.solver = solver;
  c.integration.modal_basis_reuse = reuse;
  c.track.support.pad_stiffness *= s.pad_stiffness;
  c.track.support.ballast_stiffness[0] *= s.ballast_stiffness0;
  c.track.support.pad_damping *= s.pad_damping;
  return c;
}

struct TrackMatrices {
  Sparse mass, damping, stiffness;
};
TrackMatrices PaperTrack(const Support& s) {
  const Simulation simulation(PaperCase(s, SolverKind::kModal, false));
  const int n = simulation.track().dof_count();
  const SecondOrderSystem& system = simulation.system();
  return {system.mass.topLeftCorner(n, n), system.damping.topLeftCorner(n, n),
          system.stiffness.topLeftCorner(n, n)};
}

std::shared_ptr<const ComplexModes> SharedModes(const TrackMatrices& t, bool reuse) {
  ComplexModesOptions options;
  options.reuse_basis = reuse;
  return ComplexModes::Shared(t.mass, t.damping, t.stiffness, options);
}

void ExpectBitIdentical(const ComplexModes& a, const ComplexModes& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a.eigenvalues() == b.eigenvalues());
  EXPECT_TRUE(a.shapes() == b.shapes());
  EXPECT_TRUE(a.weights() == b.weights());
}

// The largest distance of an exact eigenvalue to the nearest reused one, relative to |lambda|
// (dgeev returns the eigenvalues in no fixed order).
double MaxEigenvalueError(const ComplexModes& exact, const ComplexModes& reused) {
  double worst = 0.0;
  for (int i = 0; i < exact.size(); ++i) {
    double nearest = INFINITY;
    for (int j = 0; j < reused.size(); ++j)
      nearest = std::min(nearest, std::abs(reused.eigenvalues()(j) - exact.eigenvalues()(i)));
    worst = std::max(worst, nearest / std::abs(exact.eigenvalues()(i)));
  }
  return worst;
}

const Support kNewSupport{1.4, 0.7, 1.0};  // pad stiffness +40 %, top ballast spring -30 %

TEST(BasisReuse, ReusedModesMatchTheExactSetup) {
  ComplexModes::ClearSharedCache();
  const auto reference = SharedModes(PaperTrack({}), true);
  EXPECT_EQ(reference->basis().iterations, 0);  // the first track: solved exactly
  const TrackMatrices track = PaperTrack(kNewSupport);
  const auto reused = SharedModes(track, true);
  ASSERT_GE(reused->basis().iterations, 1);  // it did iterate from the reference
  EXPECT_LE(reused->basis().max_residual, ComplexModesOptions().reuse_tolerance);
  // The exact setup on the basis size the reuse keeps (reuse_basis_factor): the iteration's
  // error alone (the trimming's is in the run against the direct solver below).
  ComplexModesOptions same_size;
  same_size.basis_factor = same_size.reuse_basis_factor;
  const ComplexModes exact(track.mass, track.damping, track.stiffness, same_size);
  EXPECT_LT(reused->basis_size(), reference->basis_size());  // 230 of 248
  EXPECT_EQ(reused->basis_size(), exact.basis_size());
  ASSERT_EQ(reused->size(), exact.size());  // no mode sits near the cutoff
  // Ritz values err by about the square of the Ritz vectors' residual (<= 1e-3, measured
  // 1.1e-4): 6.4e-7 measured for the damped eigenvalues relative to |lambda|. 1e-5 leaves a
  // factor 15 and fails one step early: Rayleigh-Ritz on the reference's vectors alone has the
  // residual 0.21 and errs by 1.1e-4 (measured).
  constexpr double kEigenvalueTolerance = 1e-5;
  EXPECT_LT(MaxEigenvalueError(exact, *reused), kEigenvalueTolerance);
}

TEST(BasisReuse, ASmallChangeNeedsOnlyTheRayleighRitzOfTheStartBasis) {
  // A finite-difference step of the pad stiffness (1e-4): the reference's vectors already meet
  // the tolerance, so no solve with K, one Rayleigh-Ritz on span(V).
  ComplexModes::ClearSharedCache();
  SharedModes(PaperTrack({}), true);
  const TrackMatrices track = PaperTrack({1.0001, 1.0, 1.0});
  const auto reused = SharedModes(track, true);
  EXPECT_EQ(reused->basis().iterations, 0);
  EXPECT_GT(reused->basis().max_residual, 0.0);  // an approximation, not the exact basis
  ComplexModesOptions same_size;
  same_size.basis_factor = same_size.reuse_basis_factor;
  const ComplexModes exact(track.mass, track.damping, track.stiffness, same_size);
  ASSERT_EQ(reused->size(), exact.size());
  // Measured 3.8e-8; the tolerance of ReusedModesMatchTheExactSetup.
  constexpr double kEigenvalueTolerance = 1e-5;
  EXPECT_LT(MaxEigenvalueError(exact, *reused), kEigenvalueTolerance);
}

TEST(BasisReuse, OptionsAreChecked) {
  ComplexModesOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.reuse_tolerance = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("reuse_tolerance"), std::string::npos);
  options = ComplexModesOptions();
  options.reuse_max_iterations = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("reuse_max_iterations"), std::string::npos);
}

TEST(BasisReuse, DampingOnlyChangeIsBitIdenticalToTheExactSetup) {
  ComplexModes::ClearSharedCache();
  const auto first = SharedModes(PaperTrack({}), false);
  const TrackMatrices damped = PaperTrack({1.0, 1.0, 1.3});  // pad damping +30 %
  const auto second = SharedModes(damped, false);
  EXPECT_EQ(&first->basis(), &second->basis());  // the undamped basis was reused as it is
  const ComplexModes exact(damped.mass, damped.damping, damped.stiffness, ComplexModesOptions());
  ExpectBitIdentical(*second, exact);
  EXPECT_FALSE(second->eigenvalues() == first->eigenvalues());  // the damping changed the modes
  // With reuse_basis: the reference track's damping column, as exact as the first setup.
  ComplexModes::ClearSharedCache();
  const auto reference = SharedModes(PaperTrack({}), true);
  ExpectBitIdentical(*SharedModes(damped, true), exact);
}

TEST(BasisReuse, ModesDoNotDependOnTheOrderOfEvaluations) {
  const TrackMatrices start = PaperTrack({}), a = PaperTrack(kNewSupport),
                      b = PaperTrack({0.8, 1.3, 1.0});
  ComplexModes::ClearSharedCache();
  SharedModes(start, true);
  const auto a_first = SharedModes(a, true), b_second = SharedModes(b, true);
  ComplexModes::ClearSharedCache();
  SharedModes(start, true);
  const auto b_first = SharedModes(b, true), a_second = SharedModes(a, true);
  ASSERT_GE(a_first->basis().iterations, 1);
  ExpectBitIdentical(*a_first, *a_second);
  ExpectBitIdentical(*b_first, *b_second);
  // Two threads at once, as a calibration's Jacobian columns run.
  ComplexModes::ClearSharedCache();
  SharedModes(start, true);
  std::shared_ptr<const ComplexModes> a_thread, b_thread;
  std::thread worker([&] { a_thread = SharedModes(a, true); });
  b_thread = SharedModes(b, true);
  worker.join();
  ExpectBitIdentical(*a_first, *a_thread);
  ExpectBitIdentical(*b_first, *b_thread);
}

TEST(BasisReuse, ModalRunAgreesWithExactModesAndTheDirectSolver) {
  // 0.2 s of the paper case: the flat's impacts at 0.14 s.
  auto run = [](SolverKind solver, bool reuse) {
    Case c = PaperCase(kNewSupport, solver, reuse);
    // The exact modes on the basis size the reuse keeps: the comparison isolates the iteration.
    if (!reuse) c.integration.modal_basis_factor = ComplexModesOptions().reuse_basis_factor;
    c.simulation.duration = 0.2;
    c.output.rail_accel_lowpass_hz = 5000.0;
    Simulation simulation(c);
    SimulationResult result = simulation.Run();
    if (reuse) {
      EXPECT_GE(simulation.modes()->basis().iterations, 1);
    }
    return result;
  };
  ComplexModes::ClearSharedCache();
  Simulation(PaperCase({}, SolverKind::kModal, true)).PrepareSolver();  // the reference
  const SimulationResult reused = run(SolverKind::kModal, true);
  const SimulationResult exact = run(SolverKind::kModal, false);
  const SimulationResult direct = run(SolverKind::kDirect, false);
  ASSERT_GE(direct.summary.impacts.size(), 1u);
  // The tolerances against the direct solver.
  constexpr double kTight = 1e-3, kRailLp5k = 1e-2;
  const SolverDeviation d = CompareRuns(direct, reused);
  EXPECT_LT(d.contact_force, kTight);
  EXPECT_LT(d.penetration, kTight);
  EXPECT_LT(d.vehicle_accel, kTight);
  EXPECT_LT(d.rail_accel_lp5k, kRailLp5k);
  // Against the exact modes of the same basis size: the iteration's error alone, a small part
  // of the truncation's (vehicle accel 6e-4 against direct); measured 2.8e-5 (vehicle accel),
  // 5e-8 (force), 2e-8 (penetration), 1.7e-6 (rail). Against the exact modes of the full
  // basis (1.5 x cutoff) the trimmed basis moves the rail accelerations by 9e-4 and the others
  // by <= 8e-5, while its deviations from the direct solver stay those of the full basis.
  constexpr double kReuseVsExact = 1e-4;
  const SolverDeviation e = CompareRuns(exact, reused);
  EXPECT_LT(e.contact_force, kReuseVsExact);
  EXPECT_LT(e.penetration, kReuseVsExact);
  EXPECT_LT(e.vehicle_accel, kReuseVsExact);
  EXPECT_LT(e.rail_accel_lp5k, kReuseVsExact);
  RecordProperty("reuse_vs_exact_vehicle_accel", std::to_string(e.vehicle_accel));
  std::printf("reused vs direct: force %.2e pen %.2e veh %.2e rail %.2e\n", d.contact_force,
              d.penetration, d.vehicle_accel, d.rail_accel_lp5k);
  std::printf("reused vs exact: force %.2e pen %.2e veh %.2e rail %.2e\n", e.contact_force,
              e.penetration, e.vehicle_accel, e.rail_accel_lp5k);
}

}  // namespace
}  // namespace wt
