// Helpers of the twin experiments (twin_test.cc): the synthetic measurement of the twin-short
// case with known truth, calibration specs built in code, and the checks and the report of a
// fit against the truth.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "run_calibration.h"
#include "cli/calibrate.h"
#include "cli/cli_test_support.h"
#include "core/analysis.h"
#include "core/problem.h"
#include "core/spec.h"
#include "io/trace_csv.h"
#include "run_calibration.h"

namespace wt::calib::twin {

namespace fs = std::filesystem;

inline const fs::path kTwinCase = fs::path(WHEELTRACK_SOURCE_DIR) / "data/cases/twin-short.toml";

// The measurement: a rail accelerometer at sleeper 8 (node 71), sampled at 25.6 kHz, white
// Gaussian noise of 5 % of the signal's RMS (seed 1), and a clock offset of 0.8 ms.
inline constexpr const char* kColumn = "s8";
inline constexpr int kNode = 71;
inline constexpr double kRateHz = 25600;
inline constexpr double kNoiseFraction = 0.05;
inline constexpr double kTrueOffset = 0.0008;  // s: model time = measured time + offset
inline constexpr unsigned kSeed = 1;

// The truth: the values of data/cases/twin-short.toml (the defaults of the paper's track), which
// synthesised the trace. TwinSynth.TruthIsTheBaseCase checks them against the case file.
inline constexpr double kTruePadStiffness = 140e6;      // N/m
inline constexpr double kTruePadDamping = 45e3;         // N s/m
inline constexpr double kTrueBallastStiffness = 180e6;  // N/m, layer 1 (ballast_stiffness[0])
inline constexpr double kTrueBallastDamping3 = 50e3;    // N s/m, bottom layer to ground
inline constexpr double kTrueDepth = 0.001;             // m, flat depth

inline constexpr const char* kPadStiffness = "track.support.pad_stiffness";
inline constexpr const char* kPadDamping = "track.support.pad_damping";
inline constexpr const char* kBallastStiffness = "track.support.ballast_stiffness[0]";
inline constexpr const char* kBallastDamping3 = "track.support.ballast_damping[3]";
inline constexpr const char* kDepth = "wheel.defect.depth";
inline constexpr const char* kOffset = "s8.offset";

// The synthetic trace, written once per test process (two simulations, ~0.5 s).
struct TwinData {
  std::unique_ptr<cli_test::ScratchDir> dir;
  fs::path trace;          // noisy, offset: the "measurement"
  fs::path clean;          // the same without noise
  double noise_sd = 0;     // m/s^2: kNoiseFraction x the RMS of the clean signal
  double measured_sd = 0;  // sample sd of (noisy - clean)
  long samples = 0;
};

inline double Rms(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

inline const TwinData& Data() {
  static const TwinData data = [] {
    TwinData d;
    d.dir = std::make_unique<cli_test::ScratchDir>("twin-data");
    d.trace = d.dir->path() / "trace.csv";
    d.clean = d.dir->path() / "clean.csv";
    SynthOptions o;
    o.case_file = kTwinCase.string();
    o.channels = {std::string(kColumn) + "=rail_accel:node=" + std::to_string(kNode)};
    o.rate_hz = kRateHz;
    o.offset_s = kTrueOffset;
    o.seed = kSeed;
    o.out = d.clean.string();
    if (RunSynthCommand(o) != 0) throw std::runtime_error("synth (clean) failed");
    o.noise_fraction = kNoiseFraction;
    o.out = d.trace.string();
    if (RunSynthCommand(o) != 0) throw std::runtime_error("synth (noisy) failed");
    const Trace clean = ReadTraceCsv(d.clean.string());
    const Trace noisy = ReadTraceCsv(d.trace.string());
    const std::vector<double>& c = clean.Find(kColumn)->values;
    const std::vector<double>& y = noisy.Find(kColumn)->values;
    // synth's sd is kNoiseFraction x the RMS of the clean samples; the CSV keeps 9 digits.
    d.noise_sd = kNoiseFraction * Rms(c);
    std::vector<double> noise(c.size());
    for (size_t i = 0; i < c.size(); ++i) noise[i] = y[i] - c[i];
    d.measured_sd = Rms(noise);
    d.samples = static_cast<long>(c.size());
    return d;
  }();
  return data;
}

// A free parameter with its truth.
struct Free {
  std::string key;
  double truth, initial, lower, upper;
};

// The twin spec: the twin-short case, the trace with noise_sd = the true sd, and the offset
// fitted (or held at `offset_initial` when `fit_offset` is false).
inline CalibrationSpec TwinSpec(const std::string& name, const std::vector<Free>& free,
                                bool fit_offset, double offset_initial,
                                const OptimizerSettings& optimizer) {
  const TwinData& data = Data();
  CalibrationSpec spec;
  spec.name = name;
  spec.base_case = kTwinCase.string();
  spec.source = (data.dir->path() / (name + ".toml")).string();  // only named in messages
  for (const Free& f : free) {
    FreeParameter p;
    p.key = f.key;
    p.initial = f.initial;
    p.lower = f.lower;
    p.upper = f.upper;
    spec.parameters.push_back(p);
  }
  TraceSpec trace;
  trace.file = data.trace.string();
  ChannelMap channel;
  channel.column = kColumn;
  channel.output = OutputKind::kRailAccel;
  channel.node = kNode;
  channel.noise_sd = data.noise_sd;
  channel.offset = Nuisance{offset_initial, -0.002, 0.002, fit_offset};
  trace.channels.push_back(channel);
  spec.traces.push_back(trace);
  spec.optimizer = optimizer;
  return spec;
}

inline const ParameterEstimate* Find(const FitAnalysis& a, const std::string& name) {
  for (const ParameterEstimate& e : a.parameters)
    if (e.name == name) return &e;
  return nullptr;
}

// One line per parameter: truth, start, estimate, error, SE and error / SE; and the run.
inline void Report(const char* test, const CalibrationProblem& problem, const CalibrationRun& run,
                   const std::vector<Free>& truths) {
  std::printf("[%s] %s: %s\n", test, MethodName(problem.spec().optimizer.method).c_str(),
              run.best.termination.c_str());
  std::printf("[%s] cost %.6g, s2 %.4f, lag-1 autocorrelation %.3f, condition number %.4g\n", test,
              run.best.cost, run.analysis.s2, run.analysis.residual_lag1_autocorrelation,
              run.analysis.condition_number);
  std::printf(
      "[%s] %d iterations, %ld evaluations in the solver, %zu in all (%ld failed), "
      "wall time %.1f s\n",
      test, run.best.iterations, run.best.evaluations, problem.evaluations().size(),
      problem.failures(), run.wall_s);
  for (const Free& t : truths) {
    const ParameterEstimate* e = Find(run.analysis, t.key);
    if (!e) continue;
    const double error = e->value - t.truth;
    std::printf(
        "[%s]   %-36s truth %-11.5g start %-11.5g fit %-12.6g error %+7.3f %%  SE %-10.4g "
        "(%5.2f %%)  error/SE %+6.2f%s\n",
        test, t.key.c_str(), t.truth, t.initial, e->value, 100 * error / t.truth, e->standard_error,
        100 * e->relative_error, error / e->standard_error,
        e->well_determined ? "" : "  POORLY DETERMINED");
  }
  for (const std::string& w : run.analysis.warnings)
    std::printf("[%s]   warning: %s\n", test, w.c_str());
  std::fflush(stdout);
}

// Every parameter of `truths` within `relative` of its truth and within `se_multiple` standard
// errors of it, with a finite SE.
inline void ExpectRecovered(const FitAnalysis& a, const std::vector<Free>& truths, double relative,
                            double se_multiple) {
  for (const Free& t : truths) {
    SCOPED_TRACE(t.key);
    const ParameterEstimate* e = Find(a, t.key);
    ASSERT_NE(e, nullptr) << "no estimate for " << t.key;
    EXPECT_NEAR(e->value, t.truth, relative * std::abs(t.truth))
        << "more than " << 100 * relative << " % from the truth";
    ASSERT_TRUE(std::isfinite(e->standard_error) && e->standard_error > 0)
        << "standard error " << e->standard_error;
    EXPECT_LE(std::abs(e->value - t.truth), se_multiple * e->standard_error)
        << "more than " << se_multiple << " standard errors (SE " << e->standard_error
        << ") from the truth";
  }
}

}  // namespace wt::calib::twin
