// The static equilibrium with nonlinear supports (Simulation::SolveStatic) against closed forms
// of the linear track (issue 15): a hanging sleeper under a growing wheel load follows the
// bilinear load-deflection curve of the equivalent spring system; a compressed tensionless
// spring is the linear track; under self-weight a sleeper over a void hangs from the rail or
// touches the ballast.
//
// The hanging sleeper's closed form. With the gap g open the track is linear without the
// element (stiffness K_open = K - k (e_s - e_b)(e_s - e_b)^T, s the sleeper, b the ballast
// layer below): under the wheel load P on the rail DOF r above the sleeper (point contact, round
// wheel: the contact force is the vehicle's weight P, applied at a rail node),
//   w = F_open P,   d = a P,   F_open = e_r^T K_open^-1 e_r,   a = (e_s - e_b)^T K_open^-1 e_r.
// The gap closes at P* = g / a. Beyond, the element is the linear spring with a prestrain g,
// K u = P e_r + k g (e_s - e_b): linear in P with slope F_closed = e_r^T K^-1 e_r and, at P*,
// where the element's force k (d - g) is zero, the open solution. So
//   w(P) = F_open P                        for P <= P*,
//   w(P) = F_open P* + F_closed (P - P*)   for P >= P*,
// and likewise d(P) = a P*, then a P* + a_closed (P - P*), a_closed = (e_s - e_b)^T K^-1 e_r.
// F_open, F_closed, a are computed here by dense LU solves of the assembled track stiffness,
// independent of the sparse factorisation and the local Newton solve of SolveStatic.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "model/case_io.h"
#include "model/simulation.h"

namespace wt {
namespace {

// The tolerance; SolveStatic stops at 1e-12 of the Hertz penetration (~1e-16 m) and
// the dense solves are accurate to ~1e-12 relative, so 1e-6 is a wide margin.
constexpr double kClosedFormTolerance = 1e-6;  // relative
// Two static solves of the same linear equations by different Newton sets: the local solve's
// stop (~1e-16 m against ~1e-3 m) and round-off.
constexpr double kRoundOff = 1e-10;  // relative to the largest displacement

constexpr int kLoadedSleeper = 3;  // 0-based: sleeper 4, under the wheel's start position

Case PointContactCase() {
  Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml");
  c.wheel.defect.type = DefectType::kNone;
  c.contact.model = ContactModel::kPoint;
  c.simulation.duration = 0.01;
  return c;
}

void AddOverride(Case* c, int sleeper, std::vector<double> ballast_gap,
                 std::vector<SupportLawKind> ballast_law = {}) {
  SupportOverride o;
  o.sleepers = {sleeper + 1};
  o.ballast_gap = std::move(ballast_gap);
  if (!ballast_law.empty()) o.ballast_law = std::move(ballast_law);
  c->track.overrides.push_back(o);
}

// Scales the vehicle's masses so that its weight is `weight` (N).
void SetWeight(Case* c, double weight) {
  double total = 0.0;
  for (double m : c->vehicle.masses) total += m;
  const double scale = weight / (total * c->simulation.gravity);
  for (double& m : c->vehicle.masses) m *= scale;
}

double StaticWeight(const Case& c) {
  double total = 0.0;
  for (double m : c.vehicle.masses) total += m;
  return total * c.simulation.gravity;
}

// The linear track of `c` with and without the spring under sleeper s (k_s01 there), factorised
// densely, and the unit vectors of the closed form.
struct LinearTrack {
  int rail = -1, sleeper = -1, ballast = -1;  // DOFs r (under the wheel), s, b
  int rail_above = -1;                        // the rail DOF above sleeper s
  double k = 0.0;                             // N/m, the element's stiffness
  Eigen::PartialPivLU<Eigen::MatrixXd> closed, open;
  Eigen::VectorXd self_weight;  // track self-weight load (zero unless enabled)

  LinearTrack(const Case& c, int s) {
    const TrackModel track(c.rail, c.track);
    Triplets m, d, kt;
    track.Assemble(&m, &d, &kt);
    SparseMatrix sparse(track.dof_count(), track.dof_count());
    sparse.setFromTriplets(kt.begin(), kt.end());
    Eigen::MatrixXd stiffness(sparse);
    rail = track.rail_deflection_dof(track.sleeper_node(kLoadedSleeper));
    rail_above = track.rail_deflection_dof(track.sleeper_node(s));
    sleeper = track.sleeper_dof(s);
    ballast = track.ballast_dof(s, 0);
    k = SupportAt(c.track, s).ballast_stiffness[0];
    closed.compute(stiffness);
    stiffness(sleeper, sleeper) -= k;
    stiffness(ballast, ballast) -= k;
    stiffness(sleeper, ballast) += k;
    stiffness(ballast, sleeper) += k;
    open.compute(stiffness);
    self_weight = Eigen::VectorXd::Zero(track.dof_count());
    track.AddSelfWeight(c.simulation.gravity, &self_weight);
  }
  Eigen::VectorXd Unit(int dof) const {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(self_weight.size());
    e(dof) = 1.0;
    return e;
  }
  // The element's compression u_s - u_b.
  double Compression(const Eigen::VectorXd& u) const { return u(sleeper) - u(ballast); }
  // The static state under the wheel load P: open gap, or closed over a gap g.
  Eigen::VectorXd Open(double P) const { return open.solve(self_weight + P * Unit(rail)); }
  Eigen::VectorXd Closed(double P, double g) const {
    return closed.solve(self_weight + P * Unit(rail) + k * g * (Unit(sleeper) - Unit(ballast)));
  }
};

double RelativeError(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

TEST(NonlinearSupportStatic, HangingSleeperFollowsBilinearLoadDeflectionCurve) {
  Case c = PointContactCase();
  const double nominal = StaticWeight(c);  // ~1e5 N
  const LinearTrack linear(c, kLoadedSleeper);
  const Eigen::VectorXd open_unit = linear.open.solve(linear.Unit(linear.rail));
  const Eigen::VectorXd closed_unit = linear.closed.solve(linear.Unit(linear.rail));
  const double f_open = open_unit(linear.rail), f_closed = closed_unit(linear.rail);
  const double a = linear.Compression(open_unit), a_closed = linear.Compression(closed_unit);
  ASSERT_GT(a, 0.0);
  ASSERT_GT(f_open, 1.05 * f_closed);  // the void softens the track visibly
  // The gap that the nominal weight's 0.6 closes.
  const double gap = 0.6 * nominal * a;
  const double p_star = gap / a;
  AddOverride(&c, kLoadedSleeper, {gap, 0.0, 0.0, 0.0});
  for (double fraction : {0.3, 0.54, 0.66, 1.0, 1.5}) {
    SCOPED_TRACE(testing::Message() << "P = " << fraction << " x nominal");
    const double P = fraction * nominal;
    Case loaded = c;
    SetWeight(&loaded, P);
    Simulation simulation(loaded);
    ASSERT_NE(simulation.supports(), nullptr);
    ASSERT_EQ(simulation.supports()->elements().size(), 1u);
    const StaticState s = simulation.SolveStatic();
    EXPECT_LT(RelativeError(s.wheel_load, P), kClosedFormTolerance);
    const bool closed = P > p_star;
    const double w = closed ? f_open * p_star + f_closed * (P - p_star) : f_open * P;
    const double d = closed ? a * p_star + a_closed * (P - p_star) : a * P;
    EXPECT_LT(RelativeError(s.displacement(linear.rail), w), kClosedFormTolerance)
        << s.displacement(linear.rail) << " m against " << w << " m";
    const SupportElementState& element = simulation.supports()->accepted()[0];
    EXPECT_LT(RelativeError(element.compression, d), kClosedFormTolerance);
    EXPECT_LT(RelativeError(linear.Compression(s.displacement), d), kClosedFormTolerance);
    EXPECT_EQ(element.in_contact, closed);
    if (closed) {
      EXPECT_LT(RelativeError(element.force, linear.k * (d - gap)), kClosedFormTolerance);
    } else {
      EXPECT_EQ(element.force, 0.0);
    }
  }
}

TEST(NonlinearSupportStatic, ZeroGapLinearLawIsTheLinearTrack) {
  Case c = PointContactCase();
  const LinearTrack linear(c, kLoadedSleeper);
  const double w = linear.closed.solve(linear.Unit(linear.rail))(linear.rail) * StaticWeight(c);
  Simulation paper(c);
  const StaticState reference = paper.SolveStatic();
  EXPECT_LT(RelativeError(reference.displacement(linear.rail), w), kClosedFormTolerance);
  AddOverride(&c, kLoadedSleeper, {0.0, 0.0, 0.0, 0.0}, std::vector(4, SupportLawKind::kLinear));
  Simulation zero_gap(c);
  EXPECT_EQ(zero_gap.supports(), nullptr);  // nothing nonlinear: the paper's path
  const StaticState s = zero_gap.SolveStatic();
  EXPECT_LE((s.displacement - reference.displacement).cwiseAbs().maxCoeff(),
            kRoundOff * reference.displacement.cwiseAbs().maxCoeff());
}

TEST(NonlinearSupportStatic, CompressedTensionlessSpringIsTheLinearTrack) {
  Case c = PointContactCase();
  Simulation paper(c);
  const StaticState reference = paper.SolveStatic();
  AddOverride(&c, kLoadedSleeper, {},
              {SupportLawKind::kTensionless, SupportLawKind::kLinear, SupportLawKind::kLinear,
               SupportLawKind::kLinear});
  Simulation tensionless(c);
  ASSERT_NE(tensionless.supports(), nullptr);
  const StaticState s = tensionless.SolveStatic();
  const SupportElementState& element = tensionless.supports()->accepted()[0];
  ASSERT_TRUE(element.in_contact);
  ASSERT_GT(element.force, 0.0);
  const double scale = reference.displacement.cwiseAbs().maxCoeff();
  EXPECT_LE((s.displacement - reference.displacement).cwiseAbs().maxCoeff(), kRoundOff * scale);
  EXPECT_LE(std::abs(s.wheel_load - reference.wheel_load), kRoundOff * reference.wheel_load);
  const LinearTrack linear(c, kLoadedSleeper);
  EXPECT_NEAR(element.force, linear.k * linear.Compression(reference.displacement),
              kRoundOff * element.force);
}

// Self-weight: the sleeper over a void far from the wheel (sleeper 16) hangs from the rail
// when the gap exceeds the compression the spring would have without it (its settlement
// relative to the ballast below), and rests on the ballast when the gap is smaller.
TEST(NonlinearSupportStatic, SelfWeightSleeperHangsOverLargeGapTouchesOverSmall) {
  Case c = PointContactCase();
  c.track.self_weight = true;
  constexpr int kHanging = 15;
  const LinearTrack linear(c, kHanging);
  const double P = StaticWeight(c);
  const Eigen::VectorXd open = linear.Open(P);
  const double settlement = linear.Compression(open);
  ASSERT_GT(settlement, 0.0) << "the sleeper would not settle onto the ballast";
  for (double gap : {2.0 * settlement, 0.5 * settlement}) {
    SCOPED_TRACE(testing::Message() << "gap " << gap << " m, settlement " << settlement << " m");
    Case voided = c;
    AddOverride(&voided, kHanging, {gap, 0.0, 0.0, 0.0});
    Simulation simulation(voided);
    const StaticState s = simulation.SolveStatic();
    const SupportElementState& element = simulation.supports()->accepted()[0];
    const bool hangs = gap > settlement;
    const Eigen::VectorXd expected = hangs ? open : linear.Closed(P, gap);
    const double d = linear.Compression(expected);
    EXPECT_LT(RelativeError(element.compression, d), kClosedFormTolerance);
    EXPECT_LT(RelativeError(s.displacement(linear.sleeper), expected(linear.sleeper)),
              kClosedFormTolerance);
    EXPECT_LT(RelativeError(s.displacement(linear.ballast), expected(linear.ballast)),
              kClosedFormTolerance);
    EXPECT_LT(RelativeError(s.displacement(linear.rail_above), expected(linear.rail_above)),
              kClosedFormTolerance);
    if (hangs) {
      EXPECT_LT(element.compression, gap);
      EXPECT_EQ(element.force, 0.0);
      EXPECT_FALSE(element.in_contact);
    } else {
      EXPECT_GT(element.compression, gap);
      EXPECT_LT(RelativeError(element.force, linear.k * (d - gap)), kClosedFormTolerance);
    }
  }
}

}  // namespace
}  // namespace wt
