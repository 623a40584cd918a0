// Natural frequencies of the assembled track (generalized eigenvalues of K, M restricted to the
// track DOFs) against closed-form beam frequencies.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <vector>

#include "model/case.h"
#include "model/simulation.h"
#include "verification/analytic_solutions.h"

namespace wt {
namespace {

using analytic::kPi;

struct Modes {
  Eigen::VectorXd frequencies;  // Hz, ascending
  Eigen::MatrixXd shapes;       // columns, track DOFs
};

// The vehicle DOFs come last and are decoupled from the track in M, C and K (they interact only
// through the contact), so the track's modes are those of the leading block.
Modes TrackModes(const Simulation& sim) {
  const int nt = sim.track().dof_count();
  const Eigen::MatrixXd k = Eigen::MatrixXd(sim.system().stiffness).topLeftCorner(nt, nt);
  const Eigen::MatrixXd m = Eigen::MatrixXd(sim.system().mass).topLeftCorner(nt, nt);
  // The decoupling itself: no track-vehicle entries.
  EXPECT_EQ(Eigen::MatrixXd(sim.system().stiffness).bottomLeftCorner(sim.dofs() - nt, nt).norm(),
            0.0);
  EXPECT_EQ(Eigen::MatrixXd(sim.system().mass).bottomLeftCorner(sim.dofs() - nt, nt).norm(), 0.0);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  EXPECT_EQ(solver.info(), Eigen::Success);
  Modes modes;
  modes.frequencies = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt() / (2 * kPi);
  modes.shapes = solver.eigenvectors();
  return modes;
}

double BendingStiffness(const Case& c) { return c.rail.youngs_modulus * c.rail.second_moment; }

// Largest |rail deflection| at the sleepers relative to the largest over the rail nodes.
double SupportDeflectionRatio(const TrackModel& track, const Eigen::VectorXd& shape) {
  double rail = 0.0, supports = 0.0;
  for (int node = 0; node < track.rail_nodes(); ++node)
    if (const int dof = track.rail_deflection_dof(node); dof >= 0)
      rail = std::max(rail, std::abs(shape(dof)));
  for (int s = 0; s < track.sleepers(); ++s)
    if (const int dof = track.rail_deflection_dof(track.sleeper_node(s)); dof >= 0)
      supports = std::max(supports, std::abs(shape(dof)));
  return supports / rail;
}

// ---------------------------------------------------------------------------------------------

// A bare rail, simply supported at its ends: 10 bays = 5.435 m.
Case SimplySupportedRail(int elements_per_bay) {
  Case c;
  c.rail.end_condition = RailEnd::kPinned;
  c.track.discrete_supports = false;
  c.rail.foundation_stiffness = 0.0;
  c.track.sleepers = 11;
  c.track.elements_per_bay = elements_per_bay;
  c.vehicle.start_position = 5 * 0.5435;
  c.output.sleepers = {};
  return c;
}

TEST(VerificationBeamFrequencies, SimplySupportedRailConvergesToEulerBernoulli) {
  constexpr int kModes = 5;
  // Finest mesh (40 elements, 8 per half wave of mode 5): Hermite cubics with consistent mass
  // err by O((n pi h / L)^4) (every measured error here is (n pi h / L)^4 / 1440 within 1%),
  // 1.6e-5 for mode 5; 1e-4 is 6x that and 10x below the 0.1% asked of the model.
  constexpr double kFinestTolerance = 1e-4;
  // Each halving of h must cut every error by at least 8x (the O(h^4) rate gives 16x).
  constexpr double kMinimumRatio = 8.0;
  std::vector<std::vector<double>> errors;
  for (int epb : {1, 2, 4}) {
    const Case c = SimplySupportedRail(epb);
    const Simulation sim(c);
    const Modes modes = TrackModes(sim);
    const double length = sim.track().rail_length();
    std::vector<double> e;
    for (int n = 1; n <= kModes; ++n) {
      const double exact = analytic::SimplySupportedBeamFrequency(n, length, BendingStiffness(c),
                                                                  c.rail.mass_per_length);
      e.push_back((modes.frequencies(n - 1) - exact) / exact);
      // Consistent mass: Rayleigh-Ritz, so the FE frequencies are upper bounds.
      EXPECT_GT(modes.frequencies(n - 1), exact * (1 - 1e-12)) << "mode " << n;
    }
    std::printf("[ss beam] %3d elements: errors", sim.track().elements());
    for (double x : e) std::printf(" %.2e", x);
    std::printf("\n");
    errors.push_back(e);
  }
  for (int n = 0; n < kModes; ++n) {
    EXPECT_LE(std::abs(errors.back()[n]), kFinestTolerance) << "mode " << n + 1;
    for (size_t i = 0; i + 1 < errors.size(); ++i)
      EXPECT_GE(errors[i][n] / errors[i + 1][n], kMinimumRatio) << "mode " << n + 1;
  }
}

// ---------------------------------------------------------------------------------------------
// The pinned-pinned mode: sin(pi x / a), a node at every support.

// 10 bays of the paper track.
Case ShortTrack() {
  Case c;
  c.track.sleepers = 11;
  c.vehicle.start_position = 5 * 0.5435;
  return c;
}

TEST(VerificationBeamFrequencies, RailOnRigidSupportsHasItsFirstBandAbovePinnedPinned) {
  // Supports made rigid: pads and ballast springs 1e13 N/m (rail-on-support frequencies
  // ~10-30 kHz, far above the band). The free rail ends sit on the end supports, so the rail is
  // a 10-span continuous beam with pinned ends: its first band holds one mode per span, from
  // the pinned-pinned frequency (exact for rigid supports, Blevins 1979) up to below the
  // single-span clamped-clamped frequency.
  Case c = ShortTrack();
  c.track.support.pad_stiffness = 1e13;
  c.track.support.ballast_stiffness = {1e13, 1e13, 1e13, 1e13};
  const Simulation sim(c);
  const Modes modes = TrackModes(sim);
  const double ei = BendingStiffness(c), m = c.rail.mass_per_length;
  const double a = c.track.sleeper_spacing;
  const double f_pp = analytic::PinnedPinnedFrequency(a, ei, m);
  const double f_cc = analytic::ClampedClampedFrequency(a, ei, m);
  // Mesh (10 elements per half wave): +7e-6 (next test). The supports are stiff, not rigid:
  // the end supports, which react EI (pi/a)^3 per unit amplitude, deflect by ~7e-4 of the
  // amplitude and lower the frequency by a few 1e-5.
  constexpr double kTolerance = 1e-4;
  const double error = modes.frequencies(0) / f_pp - 1;
  EXPECT_NEAR(error, 0.0, kTolerance);
  int in_band = 0;
  for (int i = 0; i < modes.frequencies.size(); ++i)
    if (modes.frequencies(i) >= f_pp * (1 - kTolerance) && modes.frequencies(i) < f_cc) ++in_band;
  EXPECT_EQ(in_band, c.track.sleepers - 1);
  EXPECT_GT(modes.frequencies(in_band), f_cc);  // the second band starts near 4 f_pp
  std::printf(
      "[pinned-pinned] rigid supports: lowest %.3f Hz vs %.3f Hz (error %.2e), %d modes in "
      "[f_pp, f_cc = %.1f Hz), next %.1f Hz\n",
      modes.frequencies(0), f_pp, error, in_band, f_cc, modes.frequencies(in_band));
}

TEST(VerificationBeamFrequencies, PinnedPinnedModeOnElasticPadsIsExact) {
  // The paper's elastic pads and ballast, rail ends pinned at the end sleepers: sin(n pi x / a)
  // vanishes at every rail seat, so it loads no support and is an exact mode of the track at
  // n^2 f_pp, whatever the supports. Only the beam's mesh error remains: 10 (n = 1) and 5
  // (n = 2) elements per half wave give 6.8e-6 and 1.1e-4 on the simply supported beam above.
  constexpr double kTolerance1 = 2e-5, kTolerance2 = 2e-4;
  // The modes are identified by their shape: rail deflection at the sleepers ~0.
  constexpr double kNodeRatio = 1e-6;  // of the largest rail deflection; solver round-off
  Case c = ShortTrack();
  c.rail.end_condition = RailEnd::kPinned;
  const Simulation sim(c);
  const Modes modes = TrackModes(sim);
  const double f_pp = analytic::PinnedPinnedFrequency(c.track.sleeper_spacing, BendingStiffness(c),
                                                      c.rail.mass_per_length);
  std::vector<int> found;
  for (int i = 0; i < modes.frequencies.size(); ++i)
    if (SupportDeflectionRatio(sim.track(), modes.shapes.col(i)) < kNodeRatio) found.push_back(i);
  ASSERT_GE(found.size(), 2u);
  ASSERT_GE(found[0], 1);
  const double error1 = modes.frequencies(found[0]) / f_pp - 1;
  const double error2 = modes.frequencies(found[1]) / (4 * f_pp) - 1;
  EXPECT_NEAR(error1, 0.0, kTolerance1);
  EXPECT_NEAR(error2, 0.0, kTolerance2);
  // Its neighbours are band modes that do deflect the supports.
  EXPECT_GT(SupportDeflectionRatio(sim.track(), modes.shapes.col(found[0] - 1)), 0.1);
  EXPECT_GT(SupportDeflectionRatio(sim.track(), modes.shapes.col(found[0] + 1)), 0.1);
  std::printf(
      "[pinned-pinned] elastic pads, pinned ends: mode %d at %.3f Hz vs %.3f Hz (error %.2e), "
      "support/max %.1e; neighbours %.1f and %.1f Hz; n = 2 at %.1f Hz (error %.2e)\n",
      found[0], modes.frequencies(found[0]), f_pp, error1,
      SupportDeflectionRatio(sim.track(), modes.shapes.col(found[0])),
      modes.frequencies(found[0] - 1), modes.frequencies(found[0] + 1), modes.frequencies(found[1]),
      error2);
}

}  // namespace
}  // namespace wt
