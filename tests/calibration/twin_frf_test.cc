// Twin experiments with frequency-domain data (issue 14, item 4): a synthetic hammer test of the
// paper track (the rail point receptance at node 156 and the transfer receptance to sleeper 16,
// 20 Hz - 3 kHz, 200 log-spaced frequencies, 3 % log-normal magnitude noise and 1 deg phase
// noise, seed 1, written by `synth --frf-excite`), fitted back through the library API; and a
// combined fit of that receptance with the wheel-flat rail-acceleration trace of twin_support.h.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "calibration/twin_support.h"
#include "io/frf_csv.h"

namespace wt::calib::twin {
namespace {

// The recovery bound: 2 % of the truth and 3 standard errors (the linearised 99.7 %
// interval). The SEs of this design are 0.3-0.5 % (measured: pad stiffness 0.41 %, pad damping
// 0.48 %, ballast 0.45 %, sleeper mass 0.30 %), so 3 SE is the tighter bound.
constexpr double kFrfRelativeTolerance = 0.02;
constexpr double kFrfSeMultiple = 3.0;
// The issue asks for <= 2 s; measured ~0.5-1.2 s. The assertion is generous (ASan runs the
// suite ~5x slower, and the CI shares 2 cores); the figure is in the report.
constexpr double kWallBoundSeconds = 30.0;
// log_magnitude with noise_sd = the synthetic sd: 2 cost / (m - n) is chi^2 / nu with
// nu = 400 - 4, 1 +- sqrt(2 / 396) = 1 +- 0.071; 0.25 is 3.5 of those.
constexpr double kFrfS2Tolerance = 0.25;

constexpr double kFrfNoiseFraction = 0.03;  // sd of ln|H|
constexpr double kTrueSleeperMass = 265.0;  // kg, the paper track
constexpr const char* kSleeperMass = "track.support.sleeper_mass";
constexpr const char* kExcite = "rail:node=156";
constexpr const char* kSleeper = "sleeper:16";

const fs::path kPaperCase = fs::path(WHEELTRACK_SOURCE_DIR) / "data/cases/paper-60kmh.toml";

// The synthetic hammer test, written once per process.
const fs::path& HammerCsv() {
  static const cli_test::ScratchDir dir("twin-frf");
  static const fs::path path = [] {
    SynthOptions o;
    o.case_file = kPaperCase.string();
    o.frf_excite = kExcite;
    o.frf_respond = {kExcite, kSleeper};
    o.from_hz = 20;
    o.to_hz = 3000;
    o.points = 200;
    o.noise_fraction = kFrfNoiseFraction;
    o.phase_noise_deg = 1.0;
    o.seed = 1;
    o.out = (dir.path() / "hammer.csv").string();
    if (RunSynthCommand(o) != 0) throw std::runtime_error("synth --frf-excite failed");
    return fs::path(o.out);
  }();
  return path;
}

FrfSpec Frf(const std::string& respond, FrfResidual residual = FrfResidual::kLogMagnitude) {
  FrfSpec f;
  f.file = HammerCsv().string();
  f.column = respond;
  f.excite = kExcite;
  f.respond = respond;
  f.residual = residual;
  f.noise_sd = kFrfNoiseFraction;
  f.phase_noise_deg = 1.0;
  return f;
}

std::vector<Free> HammerParameters(double off) {
  return {
      {kPadStiffness, kTruePadStiffness, (1 + off) * kTruePadStiffness, 20e6, 1000e6},
      {kPadDamping, kTruePadDamping, (1 - off) * kTruePadDamping, 2e3, 500e3},
      {kBallastStiffness, kTrueBallastStiffness, (1 + off) * kTrueBallastStiffness, 20e6, 2000e6},
      {kSleeperMass, kTrueSleeperMass, (1 - off) * kTrueSleeperMass, 50, 1000}};
}

CalibrationSpec HammerSpec(const std::vector<Free>& free, const std::string& base_case) {
  CalibrationSpec spec;
  spec.name = "twin-frf";
  spec.base_case = base_case;
  spec.source = (HammerCsv().parent_path() / "twin-frf.toml").string();
  for (const Free& f : free) {
    FreeParameter p;
    p.key = f.key;
    p.initial = f.initial;
    p.lower = f.lower;
    p.upper = f.upper;
    p.scale = Scale::kLog;
    spec.parameters.push_back(p);
  }
  spec.frfs = {Frf(kExcite), Frf(kSleeper)};
  spec.optimizer.threads = 2;
  return spec;
}

TEST(TwinFrf, HammerTestRecoversPadBallastAndSleeperFrom40PercentOff) {
  const std::vector<Free> truths = HammerParameters(0.4);
  const CalibrationProblem problem(HammerSpec(truths, kPaperCase.string()));
  EXPECT_EQ(problem.num_residuals(), 400);
  const auto start = std::chrono::steady_clock::now();
  const CalibrationRun run = RunCalibration(problem);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Report("TwinFrf", problem, run, truths);
  std::printf("[TwinFrf] fit wall time %.3f s, %ld model evaluations (no time simulation)\n", wall,
              problem.simulations());
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  ExpectRecovered(run.analysis, truths, kFrfRelativeTolerance, kFrfSeMultiple);
  EXPECT_NEAR(run.analysis.s2, 1.0, kFrfS2Tolerance);
  EXPECT_LT(wall, kWallBoundSeconds);
}

// magnitude_phase uses the phase too: the same truths from the same start.
TEST(TwinFrf, MagnitudePhaseResidualsRecoverTheTruthsToo) {
  const std::vector<Free> truths = HammerParameters(0.4);
  CalibrationSpec spec = HammerSpec(truths, kPaperCase.string());
  for (FrfSpec& f : spec.frfs) f.residual = FrfResidual::kMagnitudePhase;
  const CalibrationProblem problem(spec);
  EXPECT_EQ(problem.num_residuals(), 800);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinFrfPhase", problem, run, truths);
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  ExpectRecovered(run.analysis, truths, kFrfRelativeTolerance, kFrfSeMultiple);
}

// At the truth the log-magnitude residuals are the synthetic noise itself: -ln(noise factor)
// / sd, whose sample sd over 400 rows is 1 +- 0.035 (and whose mean is 0 +- 0.05).
TEST(TwinFrf, ResidualsAtTheTruthAreTheStatedNoise) {
  const std::vector<Free> truths = HammerParameters(0.4);
  const CalibrationProblem problem(HammerSpec(truths, kPaperCase.string()));
  std::vector<double> u;
  for (size_t i = 0; i < truths.size(); ++i)
    u.push_back(problem.ToScaled(static_cast<int>(i), truths[i].truth));
  std::vector<double> r(problem.num_residuals());
  std::string error;
  ASSERT_TRUE(problem.Residuals(u, r, &error)) << error;
  double mean = 0, square = 0;
  for (double x : r) mean += x / r.size();
  for (double x : r) square += (x - mean) * (x - mean) / (r.size() - 1);
  constexpr double kSampleSdTolerance = 0.12;  // 3.5 x sqrt(1 / (2 x 400))
  constexpr double kMeanTolerance = 0.18;      // 3.5 x 1 / sqrt(400)
  EXPECT_NEAR(std::sqrt(square), 1.0, kSampleSdTolerance);
  EXPECT_NEAR(mean, 0.0, kMeanTolerance);
  EXPECT_EQ(problem.simulations(), 1);  // the frequency response only
}

// A receptance and the wheel-flat trace of twin_support.h in one spec: pad stiffness (seen by
// both) and the flat depth (seen by the trace only) from 30 % off. The twin-short case has the
// paper track, so the same hammer CSV is its truth.
TEST(TwinFrf, CombinedReceptanceAndTraceRecoverTheirTruths) {
  const std::vector<Free> truths = {
      {kPadStiffness, kTruePadStiffness, 1.3 * kTruePadStiffness, 50e6, 400e6},
      {kDepth, kTrueDepth, 1.3 * kTrueDepth, 0.0003, 0.003}};
  OptimizerSettings settings;
  settings.threads = 2;
  CalibrationSpec spec = TwinSpec("twin-frf-combined", truths, false, kTrueOffset, settings);
  spec.frfs = {Frf(kExcite)};
  const CalibrationProblem problem(spec);
  EXPECT_EQ(problem.num_residuals(), Data().samples + 200);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinFrfCombined", problem, run, truths);
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  ExpectRecovered(run.analysis, truths, 0.03, kFrfSeMultiple);
}

// A sleeper override is a track key the fit can free: the pad of sleeper 16 alone, under the
// excitation, from a hammer test of a track whose sleeper 16 has a soft pad.
TEST(TwinFrf, FreesASleeperOverride) {
  cli_test::ScratchDir dir("twin-frf-override");
  const fs::path base = dir.path() / "soft-pad.toml";
  cli_test::WriteFile(base,
                      "format_version = 1\n[[track.sleeper_override]]\nsleepers = [16]\n"
                      "pad_stiffness = 60e6\n");
  SynthOptions o;
  o.case_file = base.string();
  o.frf_excite = kExcite;
  o.frf_respond = {kSleeper};
  o.from_hz = 20;
  o.to_hz = 3000;
  o.points = 100;
  o.out = (dir.path() / "hammer.csv").string();
  ASSERT_EQ(RunSynthCommand(o), 0);
  const std::vector<Free> truths = {
      {"track.sleeper_override[0].pad_stiffness", 60e6, 90e6, 10e6, 500e6}};
  CalibrationSpec spec = HammerSpec(truths, base.string());
  spec.frfs = {Frf(kSleeper)};
  spec.frfs[0].file = o.out;
  spec.frfs[0].noise_sd = 0.0;  // noise-free: weight 1
  const CalibrationProblem problem(spec);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinFrfOverride", problem, run, truths);
  // Noise-free data: the fit returns the truth to the optimiser's tolerance.
  constexpr double kNoiseFreeTolerance = 1e-4;
  EXPECT_NEAR(run.analysis.parameters[0].value, 60e6, kNoiseFreeTolerance * 60e6);
}

// A measured decay rate alone (18 one-third-octave bands, 100 Hz - 5 kHz, EN 15461 positions
// from node 156, Gaussian noise 0.2 dB/m, seed 2: synth --decay-rate): pad stiffness and
// damping, the keys the TDR is most sensitive to, from 40 % off.
TEST(TwinFrf, DecayRateRecoversPadStiffnessAndDamping) {
  cli_test::ScratchDir dir("twin-tdr");
  SynthOptions o;
  o.case_file = kPaperCase.string();
  o.frf_excite = kExcite;
  o.decay_rate = true;
  o.from_hz = 100;
  o.to_hz = 5000;
  o.noise = 0.2;
  o.seed = 2;
  o.out = (dir.path() / "tdr.csv").string();
  ASSERT_EQ(RunSynthCommand(o), 0);
  std::vector<Free> truths = HammerParameters(0.4);
  truths.resize(2);  // pad stiffness and damping
  CalibrationSpec spec = HammerSpec(truths, kPaperCase.string());
  spec.frfs.clear();
  DecayRateSpec decay;
  decay.file = o.out;
  decay.excite = kExcite;
  decay.noise_sd = 0.2;
  spec.decay_rates = {decay};
  const CalibrationProblem problem(spec);
  EXPECT_EQ(problem.num_residuals(), 18);
  const CalibrationRun run = RunCalibration(problem);
  Report("TwinTdr", problem, run, truths);
  EXPECT_TRUE(run.Successful()) << run.best.termination;
  // 18 bands see the pads less sharply than 400 FRF rows (SEs 3 %): 3 SE only.
  ExpectRecovered(run.analysis, truths, 0.10, kFrfSeMultiple);
}

}  // namespace
}  // namespace wt::calib::twin
