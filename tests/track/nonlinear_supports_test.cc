// NonlinearSupports (track/nonlinear_supports.h) on a small track: which elements it creates
// and on which DOFs, its Jacobians against finite differences, an open element's pseudo-force
// against the linear element the assembly holds (they cancel), and the DOF budget.
#include "track/nonlinear_supports.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "base/errors.h"
#include "track/track_schema.h"

namespace wt {
namespace {

using LocalVector = LocalNonlinearity::LocalVector;
using LocalMatrix = LocalNonlinearity::LocalMatrix;

// The laws are piecewise linear: away from kinks a central difference is exact but for
// round-off, eps |f| / h ~ 2e-16 * 1e6 N / 1e-9 m ~ 0.2 N/m against stiffnesses ~1e8 N/m.
constexpr double kStep = 1e-9;      // m (every compression is >= 5e-5 m from a kink)
constexpr double kRateStep = 1e-4;  // m/s (every closed one-sided element pushes by >= 1 kN)
constexpr double kJacobianTolerance = 1e-7;  // relative to the largest entry of each matrix
// The open element's pseudo-force and the assembled element: the same products, a few ulps.
constexpr double kCancelTolerance = 1e-12;  // relative to k d + c d'

constexpr double kPad = 140e6;  // N/m

// Six sleepers, two elements per bay, one kind of nonlinear element on each of the first five
// (1-based sleepers): 1 bilinear pad, 2 pad over a gap, 3 hanging sleeper (gap under it),
// 4 tensionless second ballast spring and subgrade, 5 table pad; 6 linear.
TrackParams SmallTrack() {
  TrackParams t;
  t.sleepers = 6;
  t.elements_per_bay = 2;
  SupportOverride bilinear, gap, hanging, tensionless, table;
  bilinear.sleepers = {1};
  bilinear.pad_law = SupportLawKind::kBilinear;
  bilinear.pad_knee = 0.3e-3;
  bilinear.pad_stiffness_beyond_knee = 3 * kPad;
  gap.sleepers = {2};
  gap.pad_gap = 0.2e-3;
  hanging.sleepers = {3};
  hanging.ballast_gap = std::vector<double>{0.25e-3, 0.0, 0.0, 0.0};
  tensionless.sleepers = {4};
  tensionless.ballast_law =
      std::vector<SupportLawKind>{SupportLawKind::kLinear, SupportLawKind::kTensionless,
                                  SupportLawKind::kLinear, SupportLawKind::kTensionless};
  table.sleepers = {5};
  table.pad_law = SupportLawKind::kTable;
  table.pad_table_compression = std::vector<double>{0.2e-3, 0.5e-3};
  table.pad_table_force = std::vector<double>{25e3, 90e3};
  t.overrides = {bilinear, gap, hanging, tensionless, table};
  return t;
}

// A global state with chosen compressions (m) and rates (m/s) of the elements, gathered on S.
void SmallTrackState(const TrackModel& track, const NonlinearSupports& supports, LocalVector* u,
                     LocalVector* v) {
  Eigen::VectorXd U = Eigen::VectorXd::Zero(track.dof_count()), V = U;
  auto set = [&](int dof, double value, double rate) {
    U(dof) = value;
    V(dof) = rate;
  };
  auto rail = [&](int s) { return track.rail_deflection_dof(track.sleeper_node(s)); };
  set(rail(0), 1.0e-3, 0.02);  // pad 1: d = 0.5 mm, beyond the knee
  set(track.sleeper_dof(0), 0.5e-3, 0.01);
  set(rail(1), 1.0e-3, 0.03);  // pad 2: d = 0.45 mm, the gap closed
  set(track.sleeper_dof(1), 0.55e-3, 0.01);
  set(track.sleeper_dof(2), 0.4e-3, -0.01);  // under sleeper 3: d = 0.1 mm, open
  set(track.ballast_dof(2, 0), 0.3e-3, 0.0);
  set(track.ballast_dof(3, 0), 0.5e-3, 0.01);  // ballast2 of 4: d = 0.2 mm, pushing
  set(track.ballast_dof(3, 1), 0.3e-3, 0.0);
  set(track.ballast_dof(3, 2), -0.1e-3, 0.02);  // subgrade of 4: in tension, open
  set(rail(4), 0.8e-3, -0.02);                  // pad 5: d = 0.35 mm, table's second segment
  set(track.sleeper_dof(4), 0.45e-3, 0.0);
  const auto dofs = supports.dofs();
  u->resize(static_cast<Eigen::Index>(dofs.size()));
  v->resize(u->size());
  for (size_t i = 0; i < dofs.size(); ++i) {
    (*u)(i) = U(dofs[i]);
    (*v)(i) = V(dofs[i]);
  }
}

SparseMatrix AssembledStiffness(const TrackModel& track, bool damping) {
  Triplets m, c, k;
  track.Assemble(&m, &c, &k);
  SparseMatrix a(track.dof_count(), track.dof_count());
  const Triplets& list = damping ? c : k;
  a.setFromTriplets(list.begin(), list.end());
  return a;
}

TEST(NonlinearSupports, CreatesOnlyTheNonlinearElementsOnTheirDofs) {
  const RailParams rail;
  const TrackModel track(rail, SmallTrack());
  ASSERT_TRUE(NonlinearSupports::Any(track.track_params()));
  const NonlinearSupports supports(track);
  struct Expected {
    int sleeper, layer;
    const char* name;
    int above, below;
  };
  auto rail_at = [&](int s) { return track.rail_deflection_dof(track.sleeper_node(s)); };
  const std::vector<Expected> expected = {
      {0, -1, "pad", rail_at(0), track.sleeper_dof(0)},
      {1, -1, "pad", rail_at(1), track.sleeper_dof(1)},
      {2, 0, "ballast1", track.sleeper_dof(2), track.ballast_dof(2, 0)},
      {3, 1, "ballast2", track.ballast_dof(3, 0), track.ballast_dof(3, 1)},
      {3, 3, "subgrade", track.ballast_dof(3, 2), -1},
      {4, -1, "pad", rail_at(4), track.sleeper_dof(4)},
  };
  ASSERT_EQ(supports.elements().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const SupportElement& e = supports.elements()[i];
    SCOPED_TRACE(i);
    EXPECT_EQ(e.sleeper, expected[i].sleeper);
    EXPECT_EQ(e.layer, expected[i].layer);
    EXPECT_EQ(e.name, expected[i].name);
    EXPECT_EQ(e.dof_above, expected[i].above);
    EXPECT_EQ(e.dof_below, expected[i].below);
    EXPECT_TRUE(e.law.nonlinear());
  }
  EXPECT_EQ(supports.elements()[0].law.kind, SupportLawKind::kBilinear);
  EXPECT_EQ(supports.elements()[2].law.gap, 0.25e-3);
  EXPECT_EQ(supports.elements()[2].law.stiffness, 180e6);  // k_s01 of the paper
  EXPECT_EQ(supports.elements()[4].law.stiffness, 150e6);  // k_s34, the subgrade
  // S holds each element's DOFs once (no element shares one here): 5 x 2 + 1 (the ground).
  const auto dofs = supports.dofs();
  EXPECT_EQ(dofs.size(), 11u);
  std::vector<int> sorted(dofs.begin(), dofs.end());
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  EXPECT_EQ(supports.PotentialDofs(), std::vector<int>(dofs.begin(), dofs.end()));
}

TEST(NonlinearSupports, LinearTrackHasNone) {
  const RailParams rail;
  TrackParams t;
  t.sleepers = 6;
  // Explicit lists of linear laws without gaps are still the paper's track.
  t.support.ballast_gap = {0.0, 0.0, 0.0, 0.0};
  t.support.ballast_law.assign(4, SupportLawKind::kLinear);
  EXPECT_FALSE(NonlinearSupports::Any(t));
  EXPECT_TRUE(NonlinearSupports(TrackModel(rail, t)).empty());
  t.support.pad_gap = 1e-4;
  EXPECT_TRUE(NonlinearSupports::Any(t));
  t.discrete_supports = false;  // no pads at all
  EXPECT_FALSE(NonlinearSupports::Any(t));
}

// dforce_du and dforce_dv against central differences of the force, on a state with every
// kind of element, open and closed.
TEST(NonlinearSupports, JacobiansMatchFiniteDifferences) {
  const RailParams rail;
  const TrackModel track(rail, SmallTrack());
  NonlinearSupports supports(track);
  LocalVector u, v;
  SmallTrackState(track, supports, &u, &v);
  const auto m = u.size();
  LocalVector force(m), plus(m), minus(m);
  LocalMatrix du(m, m), dv(m, m);
  supports.Evaluate(u, v, &force, &du, &dv);
  supports.AcceptStep();
  // The state is the one intended: open where planned, each law on its branch.
  const std::vector<bool> in_contact = {true, true, false, true, false, true};
  for (size_t i = 0; i < in_contact.size(); ++i)
    EXPECT_EQ(supports.accepted()[i].in_contact, in_contact[i]) << i;
  EXPECT_DOUBLE_EQ(supports.accepted()[0].compression, 0.5e-3);
  EXPECT_GT(du.cwiseAbs().maxCoeff(), 0.0);
  LocalMatrix fd_du(m, m), fd_dv(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (auto [fd, x, h] : {std::tuple{&fd_du, &u, kStep}, std::tuple{&fd_dv, &v, kRateStep}}) {
      const double saved = (*x)(j);
      (*x)(j) = saved + h;
      supports.Evaluate(u, v, &plus, nullptr, nullptr);
      (*x)(j) = saved - h;
      supports.Evaluate(u, v, &minus, nullptr, nullptr);
      (*x)(j) = saved;
      fd->col(j) = (plus - minus) / (2 * h);
    }
  }
  EXPECT_LE((du - fd_du).cwiseAbs().maxCoeff(), kJacobianTolerance * du.cwiseAbs().maxCoeff());
  EXPECT_LE((dv - fd_dv).cwiseAbs().maxCoeff(), kJacobianTolerance * dv.cwiseAbs().maxCoeff());
  // The bilinear pad beyond its knee adds (k - k2) on its DOFs: -2 k.
  EXPECT_NEAR(du(0, 0), kPad - 3 * kPad, kJacobianTolerance * kPad);
}

// An open element: its pseudo-force is the linear element's own force, so the two cancel and
// the element carries nothing; its Jacobians are the linear element's blocks of the assembled
// K and C (the difference with a track built without that element).
TEST(NonlinearSupports, OpenElementCancelsTheAssembledLinearElement) {
  const RailParams rail;
  const TrackParams with = SmallTrack();
  const TrackModel track(rail, with);
  NonlinearSupports supports(track);
  LocalVector u, v;
  SmallTrackState(track, supports, &u, &v);
  const auto m = u.size();
  LocalVector force(m);
  LocalMatrix du(m, m), dv(m, m);
  supports.Evaluate(u, v, &force, &du, &dv);
  supports.AcceptStep();
  const auto dofs = supports.dofs();
  auto local = [&](int dof) {
    return static_cast<Eigen::Index>(std::find(dofs.begin(), dofs.end(), dof) - dofs.begin());
  };
  // Element 2 (the gap under sleeper 3) and element 4 (the subgrade of sleeper 4) are open.
  for (size_t i : {size_t{2}, size_t{4}}) {
    SCOPED_TRACE(i);
    const SupportElement& e = supports.elements()[i];
    const SupportElementState& state = supports.accepted()[i];
    ASSERT_FALSE(state.in_contact);
    EXPECT_EQ(state.force, 0.0);
    const double linear = e.law.stiffness * state.compression + e.law.damping * state.rate;
    ASSERT_GT(std::abs(linear), 1e3);  // N: a real force to cancel
    const Eigen::Index a = local(e.dof_above);
    EXPECT_NEAR(force(a), linear, kCancelTolerance * std::abs(linear));
    if (e.dof_below >= 0) {
      EXPECT_EQ(force(local(e.dof_below)), -force(a));
    }

    // The same track without this element's spring and damper (zero values at its sleeper).
    TrackParams without = with;
    SupportOverride remove;
    remove.sleepers = {e.sleeper + 1};
    std::vector<double> k = SupportAt(with, e.sleeper).ballast_stiffness;
    std::vector<double> c = SupportAt(with, e.sleeper).ballast_damping;
    k[e.layer] = 0.0;
    c[e.layer] = 0.0;
    remove.ballast_stiffness = k;
    remove.ballast_damping = c;
    without.overrides.push_back(remove);
    const TrackModel removed(rail, without);
    for (bool damping : {false, true}) {
      const SparseMatrix difference =
          AssembledStiffness(track, damping) - AssembledStiffness(removed, damping);
      const LocalMatrix& jacobian = damping ? dv : du;
      const double scale = damping ? e.law.damping : e.law.stiffness;
      for (int p : {e.dof_above, e.dof_below}) {
        for (int q : {e.dof_above, e.dof_below}) {
          if (p < 0 || q < 0) continue;
          EXPECT_NEAR(jacobian(local(p), local(q)), difference.coeff(p, q),
                      kCancelTolerance * scale);
        }
      }
      // The difference holds nothing else: the element is that block alone.
      const double block = std::abs(difference.coeff(e.dof_above, e.dof_above));
      EXPECT_NEAR(difference.cwiseAbs().sum(), e.dof_below >= 0 ? 4 * block : block,
                  kCancelTolerance * scale);
    }
  }
}

TEST(NonlinearSupports, DofBudgetRefusesTooManyElements) {
  ASSERT_EQ(NonlinearSupports::MaxDofs(), 64);  // kMaxDofs 96 less the contact's 32
  const RailParams rail;
  TrackParams t;
  t.elements_per_bay = 1;
  t.support.pad_gap = 1e-4;  // one pad element, two DOFs, at every sleeper
  t.sleepers = 32;           // 64 DOFs: exactly at the budget
  EXPECT_EQ(NonlinearSupports(TrackModel(rail, t)).dofs().size(), 64u);
  t.sleepers = 33;  // 66 DOFs
  try {
    NonlinearSupports supports{TrackModel(rail, t)};
    FAIL() << "33 pad elements fitted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "track.support");
    EXPECT_NE(e.reason().find("more than 64 local unknowns"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("sleeper_override"), std::string::npos) << e.what();
  }
  // The case's rule refuses it first, naming the file and the sleeper where the count passes.
  try {
    TrackSchema().CheckRules(t, "case.toml");
    FAIL() << "the rule let 33 pad elements through";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "track.support");
    EXPECT_NE(e.reason().find("up to sleeper 33 already need 66"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("at most 64"), std::string::npos) << e.what();
  }
  t.sleepers = 32;
  EXPECT_NO_THROW(TrackSchema().CheckRules(t, "case.toml"));
}

}  // namespace
}  // namespace wt
