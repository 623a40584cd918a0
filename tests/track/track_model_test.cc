// Topology and assembly of the track against counts and sums worked out by hand from the paper
// case (docs: shared/reference/paper-parameters.md, "total unknowns").
#include "track/track_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "model/case.h"
#include "model/simulation.h"

namespace wt {
namespace {

// Positions are products of integers and the spacing: a few ulps.
constexpr double kPositionTolerance = 1e-12;  // m
// Sums of ~10^3 assembled entries of magnitude up to 1e10: relative round-off.
constexpr double kSumTolerance = 1e-12;

SparseMatrix Assemble(const TrackModel& track, int which) {
  Triplets m, c, k;
  track.Assemble(&m, &c, &k);
  const Triplets& list = which == 0 ? m : which == 1 ? c : k;
  SparseMatrix a(track.dof_count(), track.dof_count());
  a.setFromTriplets(list.begin(), list.end());
  return a;
}

TEST(TrackModelTopology, PaperCaseHas726TrackDofsAnd730InAll) {
  const Case c;  // defaults = the paper case
  const TrackModel track(c.rail, c.track);
  // 31 sleepers, 30 bays x 10 elements: 301 nodes x 2 + 31 x (sleeper + 3 layers) = 726.
  EXPECT_EQ(track.rail_nodes(), 301);
  EXPECT_EQ(track.elements(), 300);
  EXPECT_EQ(track.sleepers(), 31);
  EXPECT_EQ(track.ballast_layers(), 3);
  EXPECT_EQ(track.dof_count(), 602 + 124);
  EXPECT_NEAR(track.rail_length(), 30 * 0.5435, kPositionTolerance);
  EXPECT_EQ(Simulation(c).dofs(), 730);  // + 4 vehicle masses
}

TEST(TrackModelTopology, Node31IsAtSleeper4) {
  const Case c;
  const TrackModel track(c.rail, c.track);
  // Node 31 (1-based) = index 30; sleeper 4 = index 3.
  EXPECT_EQ(track.sleeper_node(3), 30);
  EXPECT_NEAR(track.node_position(30), 3 * 0.5435, kPositionTolerance);
  EXPECT_NEAR(c.vehicle.start_position, track.node_position(30), kPositionTolerance);
  // The rail node at a sleeper is joined to that sleeper by the pad: the stiffness matrix has
  // -k_pad between them.
  const SparseMatrix k = Assemble(track, 2);
  EXPECT_DOUBLE_EQ(k.coeff(track.rail_deflection_dof(30), track.sleeper_dof(3)),
                   -c.track.support.pad_stiffness);
  EXPECT_DOUBLE_EQ(k.coeff(track.rail_deflection_dof(31), track.sleeper_dof(3)), 0.0);
  // Locate: x of node 31 is the start of element 30.
  int element;
  double xi;
  track.Locate(3 * 0.5435 + 1e-9, &element, &xi);
  EXPECT_EQ(element, 30);
  EXPECT_LT(xi, 1e-6);
}

TEST(TrackModelTopology, EndConditionsRemoveTwoOrFourDofs) {
  Case c;
  const int free_dofs = TrackModel(c.rail, c.track).dof_count();
  c.rail.end_condition = RailEnd::kPinned;
  {
    const TrackModel pinned(c.rail, c.track);
    EXPECT_EQ(pinned.dof_count(), free_dofs - 2);
    EXPECT_EQ(pinned.rail_deflection_dof(0), -1);
    EXPECT_EQ(pinned.rail_deflection_dof(300), -1);
    EXPECT_GE(pinned.rail_rotation_dof(0), 0);
    EXPECT_GE(pinned.rail_rotation_dof(300), 0);
  }
  c.rail.end_condition = RailEnd::kClamped;
  {
    const TrackModel clamped(c.rail, c.track);
    EXPECT_EQ(clamped.dof_count(), free_dofs - 4);
    EXPECT_EQ(clamped.rail_rotation_dof(0), -1);
    EXPECT_EQ(clamped.rail_rotation_dof(300), -1);
  }
}

// A rigid translation u = 1 of every translational DOF (rotations 0): the mass matrix gives
// the total mass, the stiffness only the ground springs (every internal spring and the beam are
// unstrained).
TEST(TrackModelAssembly, RigidTranslationGivesTotalMassAndGroundSprings) {
  const Case c;
  const TrackModel track(c.rail, c.track);
  Eigen::VectorXd one = Eigen::VectorXd::Zero(track.dof_count());
  for (int node = 0; node < track.rail_nodes(); ++node) one(track.rail_deflection_dof(node)) = 1;
  for (int s = 0; s < track.sleepers(); ++s) {
    one(track.sleeper_dof(s)) = 1;
    for (int j = 0; j < track.ballast_layers(); ++j) one(track.ballast_dof(s, j)) = 1;
  }
  const SupportParams& p = c.track.support;
  const double column_mass =
      p.sleeper_mass + std::accumulate(p.ballast_mass.begin(), p.ballast_mass.end(), 0.0);
  const double total_mass = c.rail.mass_per_length * track.rail_length() + 31 * column_mass;
  const SparseMatrix m = Assemble(track, 0), k = Assemble(track, 2);
  EXPECT_NEAR(one.dot(m * one), total_mass, kSumTolerance * total_mass);
  const double ground = 31 * p.ballast_stiffness.back();
  EXPECT_NEAR(one.dot(k * one), ground, kSumTolerance * k.coeffs().cwiseAbs().sum());
  // Both matrices are symmetric.
  EXPECT_EQ((SparseMatrix(m.transpose()) - m).norm(), 0.0);
  EXPECT_LE((SparseMatrix(k.transpose()) - k).norm(), kSumTolerance * k.norm());
}

}  // namespace
}  // namespace wt
