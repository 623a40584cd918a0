// The staged strategy (spec.h, Strategy::kStaged) on a three-channel twin, and set-ups that
// must not end in a false success (issue 12).
//
// The measurement: the twin-short case with a truth of its own (not the case file's values),
// three channels at 20 kHz with 3 % noise, each from its own logger with its own clock offset
// (rail acceleration at node 63: +1.1 ms, sleeper 7 displacement: -0.7 ms, wheelset
// acceleration: +0.4 ms); the spec starts every model parameter 40 % off (mixed directions) and
// every offset at 0 within +-20 ms. Before the staged strategy, Ceres from such a start ended
// in a minimum of the ringing with the dampings on their bounds (issue 12: cost 663 914 against
// 1 050 at the optimum). scripts/calibration-benchmark.py measures the same over seeded draws.
//
// Runtime (2 cores): ~5 s per fit, ~30 s for the file.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "calibration/twin_support.h"
#include "run_calibration.h"

namespace wt::calib {
namespace {

using twin::Free;

constexpr double kRateHz = 20000;
constexpr double kStagedNoiseFraction = 0.03;

// The truth, and the start 40 % off it.
const std::vector<Free>& Truth() {
  static const std::vector<Free> truth = {{twin::kPadStiffness, 230e6, 1.4 * 230e6, 30e6, 1.2e9},
                                          {twin::kPadDamping, 38e3, 0.6 * 38e3, 4e3, 400e3},
                                          {twin::kBallastStiffness, 110e6, 1.4 * 110e6, 20e6, 1e9},
                                          {"wheel.defect.length", 0.065, 0.6 * 0.065, 0.02, 0.13}};
  return truth;
}

std::vector<std::string> TruthOverrides() {
  std::vector<std::string> set;
  for (const Free& f : Truth()) set.push_back(f.key + "=" + std::to_string(f.truth));
  return set;
}

struct Channel {
  const char* column;
  const char* id;  // synth's channel
  OutputKind output;
  int node = 0, sleeper = 0;
  const char* mass = "";
  double offset;  // s, the truth
};

const std::vector<Channel>& Channels() {
  static const std::vector<Channel> channels = {
      {"r63", "rail_accel:node=63", OutputKind::kRailAccel, 63, 0, "", 0.0011},
      {"s7", "sleeper_displacement:sleeper=7", OutputKind::kSleeperDisplacement, 0, 7, "", -0.0007},
      {"w", "mass_accel:wheelset", OutputKind::kMassAccel, 0, 0, "wheelset", 0.0004}};
  return channels;
}

// One noisy trace per channel; noise sd = kStagedNoiseFraction x the RMS of its clean signal.
struct Measurement {
  std::unique_ptr<cli_test::ScratchDir> dir;
  std::vector<std::string> files;
  std::vector<double> noise_sd;
};

double Rms(const std::string& file, const std::string& column) {
  return twin::Rms(ReadTraceCsv(file).Find(column)->values);
}

// extra: overrides for every channel but the rail's (a model-form mismatch on the rail channel
// only).
Measurement Synthesise(const std::string& name, const std::vector<std::string>& extra = {}) {
  Measurement m;
  m.dir = std::make_unique<cli_test::ScratchDir>(name);
  unsigned seed = 21;
  for (const Channel& c : Channels()) {
    SynthOptions o;
    o.case_file = twin::kTwinCase.string();
    o.overrides = TruthOverrides();
    if (std::string(c.column) != "r63")
      o.overrides.insert(o.overrides.end(), extra.begin(), extra.end());
    o.channels = {std::string(c.column) + "=" + c.id};
    o.rate_hz = kRateHz;
    o.offset_s = c.offset;
    o.seed = seed++;
    o.out = (m.dir->path() / (std::string(c.column) + "-clean.csv")).string();
    if (RunSynthCommand(o) != 0) throw std::runtime_error("synth failed");
    const double sd = kStagedNoiseFraction * Rms(o.out, c.column);
    o.noise = sd;
    o.out = (m.dir->path() / (std::string(c.column) + ".csv")).string();
    if (RunSynthCommand(o) != 0) throw std::runtime_error("synth failed");
    m.files.push_back(o.out);
    m.noise_sd.push_back(sd);
  }
  return m;
}

const Measurement& Data() {
  static const Measurement data = Synthesise("twin-staged");
  return data;
}

// The spec: the given free parameters, the channels of `use` (indices into Channels()), each
// offset free within +-20 ms from 0, noise_sd x sd_factor; default optimiser settings.
CalibrationSpec Spec(const Measurement& m, const std::vector<Free>& free,
                     const std::vector<int>& use = {0, 1, 2}, double sd_factor = 1.0) {
  CalibrationSpec spec;
  spec.name = "twin-staged";
  spec.base_case = twin::kTwinCase.string();
  spec.source = (m.dir->path() / "spec.toml").string();
  for (const Free& f : free) {
    FreeParameter p;
    p.key = f.key;
    p.initial = f.initial;
    p.lower = f.lower;
    p.upper = f.upper;
    spec.parameters.push_back(p);
  }
  for (int k : use) {
    const Channel& c = Channels()[k];
    TraceSpec trace;
    trace.file = m.files[k];
    ChannelMap map;
    map.column = c.column;
    map.output = c.output;
    map.node = c.node;
    map.sleeper = c.sleeper;
    map.mass = c.mass;
    map.noise_sd = sd_factor * m.noise_sd[k];
    map.offset = Nuisance{0.0, -0.02, 0.02, true};
    trace.channels.push_back(map);
    spec.traces.push_back(trace);
  }
  spec.optimizer.threads = 2;
  return spec;
}

bool AnyWarningHas(const CalibrationRun& run, const std::string& text) {
  for (const std::string& w : run.analysis.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

void PrintRun(const char* test, const CalibrationProblem& problem, const CalibrationRun& run) {
  std::vector<Free> truths = Truth();
  for (const Channel& c : Channels())
    truths.push_back({std::string(c.column) + ".offset", c.offset, 0.0, -0.02, 0.02});
  twin::Report(test, problem, run, truths);
}

// (1) From 40 % off with the offsets at 0: the envelopes align each offset to within 0.3 ms
// (alignment_test.cc: the envelopes of a model this far off peak within ~0.15 ms of each
// other; 0.3 ms is a quarter period of the first band stage, 250 Hz, where its basin ends),
// and the fit ends at the optimum: every model parameter and offset within 3 SE of its truth
// (the linearised 99.7 % interval), a successful fit (converged, s^2 in its band, nothing on a
// bound), in a few hundred evaluations.
TEST(TwinStagedThreeChannels, FromFortyPercentOffWithOffsetsAtZeroReachesTheTruth) {
  const CalibrationProblem problem(Spec(Data(), Truth()));
  ASSERT_EQ(problem.num_parameters(), 7);
  const CalibrationRun run = RunCalibration(problem);
  PrintRun("TwinStagedThreeChannels", problem, run);
  ASSERT_EQ(run.start_logs.size(), 1u);
  const StartLog& log = run.start_logs[0];
  ASSERT_EQ(log.alignment.size(), 3u) << log.alignment_error;
  for (size_t k = 0; k < 3; ++k)
    std::printf("[TwinStagedThreeChannels] aligned %s: %.6g s (truth %.6g s)\n",
                log.alignment[k].name.c_str(), log.alignment[k].offset, Channels()[k].offset);
  // The acceleration channels ring after the impact: their envelopes align them to within
  // 0.3 ms (alignment_test.cc: a decay 40 % off biases the envelope by up to 0.32 ms). The
  // sleeper displacement is a slow bowl whose envelope is broad: within 1 ms, and the fit does
  // the rest.
  EXPECT_NEAR(log.alignment[0].offset, Channels()[0].offset, 3e-4);
  EXPECT_NEAR(log.alignment[1].offset, Channels()[1].offset, 1e-3);
  EXPECT_NEAR(log.alignment[2].offset, Channels()[2].offset, 3e-4);
  // No band stages by default: the full band right after the alignment, and the first start
  // is successful, so the other three are skipped.
  ASSERT_EQ(log.stages.size(), 1u);
  EXPECT_EQ(log.stages[0].band_hz, 0.0);
  EXPECT_EQ(run.starts.size(), 1u);
  EXPECT_EQ(run.starts_skipped, 3);
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  std::vector<Free> truths = Truth();
  for (const Channel& c : Channels())
    truths.push_back({std::string(c.column) + ".offset", c.offset, 0.0, -0.02, 0.02});
  // 3 SE, and a relative bound that only catches gross failures (the SEs are 0.1-1 %).
  twin::ExpectRecovered(run.analysis, truths, 0.05, 3.0);
  EXPECT_LE(run.best.evaluations, problem.spec().optimizer.max_evaluations + 20);
}

// (2) No false success: set-ups that are wrong in ways a user does not see. Each fit must not be
// successful, and a warning must name the reason.
//
// A wrong channel location: the rail data are from node 63, the spec says node 71 (4.3 m
// along, the other side of sleeper 8). No parameter set makes one node look like another, so
// s^2 stays far above its band.
TEST(TwinStagedWrongSetups, AWrongRailNodeIsNotASuccess) {
  CalibrationSpec spec = Spec(Data(), Truth());
  spec.traces[0].channels[0].node = 71;
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  PrintRun("TwinStagedWrongNode", problem, run);
  EXPECT_FALSE(run.Successful());
  EXPECT_TRUE(run.analysis.noise.above) << "s2 " << run.analysis.noise.s2;
  EXPECT_TRUE(AnyWarningHas(run, "the model does not describe the data"));
}

// The truth outside the bounds: pad stiffness 230e6 with an upper bound of 180e6. The best fit
// within the bounds sits on the bound, which is a warning and not a success.
TEST(TwinStagedWrongSetups, ATruthOutsideTheBoundsIsNotASuccess) {
  std::vector<Free> free = Truth();
  free[0].initial = 150e6;
  free[0].upper = 180e6;
  CalibrationSpec spec = Spec(Data(), free);
  spec.optimizer.starts = 2;  // the default 4 ends the same way, in twice the time
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  PrintRun("TwinStagedOutsideBounds", problem, run);
  EXPECT_FALSE(run.Successful());
  EXPECT_TRUE(run.analysis.parameters[0].at_bound);
  EXPECT_TRUE(AnyWarningHas(run, "ended at its upper bound"));
}

// A model-form mismatch on the rail channel only: its data from the case's mesh (10 elements a
// bay), the model fitted with 2 (the other channels' data from the 2-element model, which sees
// them as the 10-element one does). Measured with synth at node 63's position (x = 3.3697 m):
// the 2-element rail acceleration differs from the 10-element one by 1.1 noise sds RMS, which
// no support parameter absorbs, so s^2 rises above its band. (With 5 elements the difference is
// 0.08 noise sd: a fit to such data describes them, and its success would be a true one.)
TEST(TwinStagedWrongSetups, AFinerMeshOnTheRailChannelOnlyIsNotASuccess) {
  const std::vector<std::string> coarse = {"track.elements_per_bay=2", "output.rail_nodes=[14]"};
  static const Measurement data = Synthesise("twin-staged-mesh", coarse);
  CalibrationSpec spec = Spec(data, Truth());
  spec.set = coarse;
  spec.traces[0].channels[0].node = 0;
  spec.traces[0].channels[0].position = 3.3697;  // node 63 with 10 elements a bay
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  PrintRun("TwinStagedFinerMesh", problem, run);
  EXPECT_FALSE(run.Successful());
  EXPECT_TRUE(run.analysis.noise.above) << "s2 " << run.analysis.noise.s2;
  EXPECT_TRUE(AnyWarningHas(run, "the model does not describe the data"));
}

// A rail-only fit whose noise sd is stated 3x too small: s^2 ~ 9, far above the band.
TEST(TwinStagedWrongSetups, AnUnderstatedNoiseSdIsFlagged) {
  CalibrationSpec spec = Spec(Data(), Truth(), {0}, 1.0 / 3.0);
  spec.optimizer.starts = 2;  // every start fails the noise test: the default 4 takes twice as long
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  PrintRun("TwinStagedUnderstatedSd", problem, run);
  EXPECT_FALSE(run.Successful());
  EXPECT_TRUE(run.analysis.noise.above);
  EXPECT_NEAR(run.analysis.noise.s2, 9.0, 1.5);  // 9 x (1 +- 0.054 for 695 dof): +-0.5 at 1 sigma
  EXPECT_TRUE(AnyWarningHas(run, "s^2 = "));
}

}  // namespace
}  // namespace wt::calib
