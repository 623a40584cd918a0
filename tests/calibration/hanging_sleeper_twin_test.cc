// The hanging-sleeper twin (docs/calibration.md, "Finding a hanging sleeper"): a secret sleeper
// among the five free ones of data/calibration/hanging-sleeper.toml hangs over a secret gap;
// synth writes its traces (the spec's seven channels, 3 % noise, a clock offset of 0.8 ms) and
// the shipped spec, from its neutral start (every gap 0.5 mm), must name the sleeper and the
// gap. Two secrets, drawn with a fixed seed, so that the spec is not tuned to one.
//
// NonlinearSupportRun: ~180-200 simulations of 0.2 s at dt 20 us per secret (13.4 s and 14.7 s,
// 28.6 s in all, measured on the shared 2-core machine, 2026-12-23), over the ~5 s of a plain
// test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "base/format.h"
#include "cli/calibrate.h"
#include "cli/cli_test_support.h"
#include "core/hanging_sleeper.h"
#include "core/problem.h"
#include "core/spec.h"
#include "io/trace_csv.h"
#include "run_calibration.h"

namespace wt::calib {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(WHEELTRACK_SOURCE_DIR) / "data/calibration";
constexpr int kFirstSleeper = 6;  // the spec's gaps are sleepers 6 to 10, in order
constexpr int kCandidates = 5;
constexpr double kMinGap = 0.3e-3, kMaxGap = 2e-3;  // m, the range of secrets
constexpr double kHangingSleeperNoiseFraction = 0.03;
constexpr double kHangingSleeperOffset = 0.0008;  // s
// The criteria: 10 % of the truth, and 3 SE (the linearised 99.7 % interval).
constexpr double kHangingSleeperRelativeTolerance = 0.10;
constexpr double kHangingSleeperSeMultiple = 3.0;
// The budget for one identification on 2 cores.
constexpr double kWallBudgetS = 60.0;

struct Secret {
  int candidate;  // 0-based: sleeper kFirstSleeper + candidate
  double gap;     // m
};

// The traces of `secret` with the shipped spec's channels (the synth command of its comments).
fs::path Synthesise(const Secret& secret, const fs::path& folder) {
  SynthOptions o;
  o.case_file = (kData / "hanging-sleeper-case.toml").string();
  o.overrides = {"track.sleeper_override[" + std::to_string(secret.candidate) + "].ballast_gap=[" +
                 FormatShortest(secret.gap) + ",0,0,0]"};
  for (int s = kFirstSleeper; s < kFirstSleeper + kCandidates; ++s)
    o.channels.push_back("a" + std::to_string(s) + "=sleeper_accel:sleeper=" + std::to_string(s));
  o.channels.push_back("r61=rail_accel:node=61");
  o.channels.push_back("r81=rail_accel:node=81");
  o.rate_hz = 10240;
  o.noise_fraction = kHangingSleeperNoiseFraction;
  o.offset_s = kHangingSleeperOffset;
  o.seed = 7;
  o.out = (folder / "trace.csv").string();
  if (RunSynthCommand(o) != 0) throw std::runtime_error("synth failed");
  return o.out;
}

// The shipped spec on `trace`, each channel's noise_sd the synthesised one: synth's sd is
// f x RMS(clean), and RMS(noisy)^2 = RMS(clean)^2 (1 + f^2) in expectation.
CalibrationSpec SpecOn(const fs::path& trace) {
  CalibrationSpec spec = LoadCalibrationSpec((kData / "hanging-sleeper.toml").string());
  const Trace data = ReadTraceCsv(trace.string());
  spec.traces[0].file = trace.string();
  for (ChannelMap& c : spec.traces[0].channels) {
    const std::vector<double>& v = data.Find(c.column)->values;
    double sum = 0;
    for (double x : v) sum += x * x;
    c.noise_sd = kHangingSleeperNoiseFraction *
                 std::sqrt(sum / v.size() /
                           (1 + kHangingSleeperNoiseFraction * kHangingSleeperNoiseFraction));
  }
  spec.optimizer.threads = 2;
  return spec;
}

TEST(NonlinearSupportRunHangingSleeper, TwoSecretsAreFound) {
  std::mt19937 random(2026);
  std::uniform_int_distribution<int> which(0, kCandidates - 1);
  std::uniform_real_distribution<double> gap(kMinGap, kMaxGap);
  std::vector<Secret> secrets;
  while (secrets.size() < 2) {
    const Secret s{which(random), gap(random)};
    if (secrets.empty() || s.candidate != secrets[0].candidate) secrets.push_back(s);
  }
  for (const Secret& secret : secrets) {
    SCOPED_TRACE("secret sleeper " + std::to_string(kFirstSleeper + secret.candidate) + ", gap " +
                 FormatShortest(secret.gap));
    cli_test::ScratchDir dir("hanging-sleeper");
    const auto start = std::chrono::steady_clock::now();
    const CalibrationProblem problem(SpecOn(Synthesise(secret, dir.path())));
    const CalibrationRun run = RunCalibration(problem);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const HangingSleeper h = DescribeHangingSleeper(problem, run.analysis);
    std::printf("[hanging sleeper] error %+.3g um, %.2f SE\n", (h.gap - secret.gap) * 1e6,
                (h.gap - secret.gap) / h.standard_error);
    std::printf("[hanging sleeper] truth sleeper %d gap %.4g mm; %s; %ld simulations, %.1f s\n",
                kFirstSleeper + secret.candidate, secret.gap * 1e3, h.line.c_str(),
                problem.simulations(), wall);
    ASSERT_TRUE(h.found);
    ASSERT_EQ(h.sleepers, std::vector<int>{kFirstSleeper + secret.candidate});
    EXPECT_FALSE(h.never_closes);
    EXPECT_NEAR(h.gap, secret.gap, kHangingSleeperRelativeTolerance * secret.gap);
    ASSERT_TRUE(std::isfinite(h.standard_error) && h.standard_error > 0);
    EXPECT_LE(std::abs(h.gap - secret.gap), kHangingSleeperSeMultiple * h.standard_error);
    EXPECT_LT(wall, kWallBudgetS);
  }
}

}  // namespace
}  // namespace wt::calib
