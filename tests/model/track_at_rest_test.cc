// SolveTrackAtRest: the rest state of a track with nonlinear supports and its linear track of
// small motions, against independent linear computations.
#include "model/track_at_rest.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "frequency/frequency_response.h"
#include "frequency/track_point.h"
#include "integration/second_order_system.h"
#include "model/case_io.h"
#include "track/track_model.h"

namespace wt {
namespace {

const std::string kAtRestPaperCase =
    std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml";
constexpr double kGravity = 9.81;  // m/s^2
constexpr int kSleeper = 8;        // 1-based: the hanging sleeper

// The paper track with `o` appended at sleeper 8.
TrackParams WithOverride(SupportOverride o) {
  TrackParams t = LoadCase(kAtRestPaperCase).track;
  o.sleepers = {kSleeper};
  t.overrides.push_back(std::move(o));
  return t;
}

// K^-1 (self-weight) of a linear track: the independent static solve.
Eigen::VectorXd LinearRest(const RailParams& rail, const TrackParams& track) {
  const TrackModel model(rail, track);
  Triplets m, c, k;
  model.Assemble(&m, &c, &k);
  SparseMatrix stiffness(model.dof_count(), model.dof_count());
  stiffness.setFromTriplets(k.begin(), k.end());
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  model.AddSelfWeight(kGravity, &load);
  return Eigen::SimplicialLDLT<SparseMatrix>(stiffness).solve(load);
}

TEST(TrackAtRest, AnOpenVoidIsTheTrackWithoutThatSpringInTheFrequencyResponse) {
  // self_weight = false: the rest state is u = 0, so a 1 mm void under sleeper 8 is open and
  // the linear track of small motions lacks k_s01 and C_s01 there.
  const RailParams rail = LoadCase(kAtRestPaperCase).rail;
  SupportOverride gap;
  gap.ballast_gap = std::vector<double>{1e-3, 0.0, 0.0, 0.0};
  const TrackAtRest rest = SolveTrackAtRest(rail, WithOverride(gap), kGravity);
  ASSERT_EQ(rest.nonlinear_elements, 1);
  ASSERT_EQ(rest.open_elements, std::vector<std::string>{"sleeper 8 ballast1"});
  SupportOverride removed;
  removed.ballast_stiffness = std::vector<double>{0.0, 170e6, 160e6, 150e6};
  removed.ballast_damping = std::vector<double>{0.0, 70e3, 60e3, 50e3};
  const TrackFrequencyResponse nonlinear(rail, rest.linearized),
      reference(rail, WithOverride(removed));
  const std::vector<double> hz = {5.0, 40.0, 120.0, 310.0, 900.0, 2500.0};
  const TrackPoint rail_point = ParseTrackPoint("rail:node=71"),
                   sleeper = ParseTrackPoint("sleeper:8");
  const Eigen::MatrixXcd a = nonlinear.Receptance(rail_point, {rail_point, sleeper}, hz);
  const Eigen::MatrixXcd b = reference.Receptance(rail_point, {rail_point, sleeper}, hz);
  // The same matrices assembled in the same order: equal to round-off of the assembly.
  constexpr double kRoundOff = 1e-12;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kRoundOff * b.cwiseAbs().maxCoeff());
  // And not the closed track's (the test can fail): the void changes the sleeper's receptance.
  const TrackFrequencyResponse closed(rail, LoadCase(kAtRestPaperCase).track);
  const Eigen::MatrixXcd h = closed.Receptance(rail_point, {sleeper}, hz);
  EXPECT_GT((h.col(0) - b.col(1)).cwiseAbs().maxCoeff(), 0.1 * b.col(1).cwiseAbs().maxCoeff());
}

TEST(TrackAtRest, UnderItsWeightASleeperHangsOverADeepVoidAndTouchesAShallowOne) {
  const Case paper = LoadCase(kAtRestPaperCase);
  // Relative 1e-9: a sparse LDL^T solve of the same system and Newton's tolerance 1e-12.
  constexpr double kRelative = 1e-9;
  TrackParams removed_track = paper.track;
  removed_track.self_weight = true;
  SupportOverride removed;
  removed.sleepers = {kSleeper};
  removed.ballast_stiffness = std::vector<double>{0.0, 170e6, 160e6, 150e6};
  removed_track.overrides.push_back(removed);
  const Eigen::VectorXd hanging = LinearRest(paper.rail, removed_track);
  const TrackModel model(paper.rail, removed_track);
  const double settle = hanging(model.sleeper_dof(kSleeper - 1)) -
                        hanging(model.ballast_dof(kSleeper - 1, 0));  // m, gap needed to hang
  ASSERT_GT(settle, 1e-6);

  for (const double gap : {3.0 * settle, 0.3 * settle}) {
    SupportOverride o;
    o.ballast_gap = std::vector<double>{gap, 0.0, 0.0, 0.0};
    TrackParams t = WithOverride(o);
    t.self_weight = true;
    const TrackAtRest rest = SolveTrackAtRest(paper.rail, t, kGravity);
    if (gap > settle) {
      // Hangs: the rest state is that of the track without the spring.
      EXPECT_EQ(rest.open_elements.size(), 1u);
      EXPECT_LE((rest.displacement - hanging).cwiseAbs().maxCoeff(),
                kRelative * hanging.cwiseAbs().maxCoeff());
    } else {
      // Touches: the spring carries k (compression - gap), the linear track with a prestrain;
      // the sleeper's compression exceeds the gap, and the sleeper rests higher than hanging.
      EXPECT_TRUE(rest.open_elements.empty());
      const double compression = rest.displacement(model.sleeper_dof(kSleeper - 1)) -
                                 rest.displacement(model.ballast_dof(kSleeper - 1, 0));
      EXPECT_GT(compression, gap);
      EXPECT_LT(compression, settle);
    }
  }
}

TEST(TrackAtRest, ABilinearPadBeyondItsKneeEntersWithItsSecondStiffness) {
  const Case paper = LoadCase(kAtRestPaperCase);
  SupportOverride o;
  o.pad_law = SupportLawKind::kBilinear;
  o.pad_knee = 1e-7;                    // m: the self-weight compresses the pad beyond it
  o.pad_stiffness_beyond_knee = 300e6;  // N/m
  TrackParams t = WithOverride(o);
  t.self_weight = true;
  const TrackAtRest rest = SolveTrackAtRest(paper.rail, t, kGravity);
  EXPECT_TRUE(rest.open_elements.empty());
  EXPECT_EQ(SupportAt(rest.linearized, kSleeper - 1).pad_stiffness, 300e6);
  EXPECT_EQ(SupportAt(rest.linearized, kSleeper - 2).pad_stiffness, 140e6);  // a linear pad
  EXPECT_EQ(SupportAt(rest.linearized, kSleeper - 1).pad_law, SupportLawKind::kLinear);
}

TEST(TrackAtRest, ALinearTrackIsReturnedUnchanged) {
  const Case paper = LoadCase(kAtRestPaperCase);
  const TrackAtRest rest = SolveTrackAtRest(paper.rail, paper.track, kGravity);
  EXPECT_EQ(rest.nonlinear_elements, 0);
  EXPECT_TRUE(rest.linearized.overrides.empty());
  EXPECT_EQ(TrackAtRestNote(rest), "");
}

}  // namespace
}  // namespace wt
