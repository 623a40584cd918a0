#include "post/filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "base/errors.h"

namespace wt {
namespace {

// Analog Butterworth at pre-warped frequencies: the bilinear transform with pre-warping maps
// the digital frequency f to the analog tan(pi f / fs), so this is the exact one-pass |H|.
double PrewarpedAnalogMagnitude(double f_hz, double fs_hz, double fc_hz, int order) {
  const double ratio =
      std::tan(std::numbers::pi * f_hz / fs_hz) / std::tan(std::numbers::pi * fc_hz / fs_hz);
  return 1.0 / std::sqrt(1.0 + std::pow(ratio, 2.0 * order));
}

std::vector<double> UniformTime(double fs_hz, std::size_t count) {
  std::vector<double> time(count);
  for (std::size_t i = 0; i < count; ++i) time[i] = static_cast<double>(i) / fs_hz;
  return time;
}

std::vector<double> Sine(std::span<const double> time, double f_hz, double phase_rad) {
  std::vector<double> value(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    value[i] = std::sin(2.0 * std::numbers::pi * f_hz * time[i] + phase_rad);
  }
  return value;
}

// Amplitude of the f_hz component over samples [begin, end) (an integer number of periods),
// by projection on sin and cos.
double ToneAmplitude(std::span<const double> time, std::span<const double> value, double f_hz,
                     std::size_t begin, std::size_t end) {
  double sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    sin_sum += value[i] * std::sin(2.0 * std::numbers::pi * f_hz * time[i]);
    cos_sum += value[i] * std::cos(2.0 * std::numbers::pi * f_hz * time[i]);
  }
  const double count = static_cast<double>(end - begin);
  return 2.0 * std::hypot(sin_sum, cos_sum) / count;
}

TEST(FilterButterworthMagnitude, IsHalfPowerAtCutoff) {
  // Pre-warping places the analog cutoff exactly on the digital one: only round-off remains.
  constexpr double kRoundoffTolerance = 1e-12;
  for (int order : {2, 4, 6, 8}) {
    for (double fc_hz : {10.0, 1000.0, 40000.0, 99000.0}) {
      EXPECT_NEAR(ButterworthMagnitude(fc_hz, 200000.0, fc_hz, order), 1.0 / std::sqrt(2.0),
                  kRoundoffTolerance)
          << "order " << order << ", fc " << fc_hz << " Hz";
    }
  }
}

TEST(FilterButterworthMagnitude, MatchesPrewarpedAnalogButterworth) {
  // Product of the designed sections vs the closed form: equal only if the sections carry the
  // Butterworth pole pairs; round-off only (measured worst 1.1e-15 relative).
  constexpr double kRelativeTolerance = 1e-12;
  constexpr double kFs = 200000.0;
  constexpr double kFc = 2000.0;
  for (int order : {2, 4, 6, 8}) {
    for (double f_hz : {0.0, 100.0, 1000.0, 1900.0, 2100.0, 4000.0, 10000.0, 50000.0, 90000.0}) {
      const double expected = PrewarpedAnalogMagnitude(f_hz, kFs, kFc, order);
      EXPECT_NEAR(ButterworthMagnitude(f_hz, kFs, kFc, order), expected,
                  kRelativeTolerance * expected)
          << "order " << order << ", f " << f_hz << " Hz";
    }
  }
}

TEST(FilterButterworthMagnitude, IsZeroAtNyquist) {
  // The bilinear transform maps s = infinity to z = -1, where the zeros (1 + z^-1)^n sit.
  constexpr double kRoundoffTolerance = 1e-12;
  EXPECT_NEAR(ButterworthMagnitude(100000.0, 200000.0, 5000.0, 4), 0.0, kRoundoffTolerance);
}

TEST(FilterLowPassZeroPhase, SineWellBelowCutoffPassesWithoutPhaseShift) {
  constexpr double kFs = 10000.0;
  constexpr double kFc = 500.0;
  constexpr double kF = 20.0;
  constexpr double kPhase = 0.3;  // rad, puts zero crossings between samples
  const std::vector<double> time = UniformTime(kFs, 5000);  // 0.5 s, 10 periods
  const std::vector<double> input = Sine(time, kF, kPhase);
  const std::vector<double> output = LowPassZeroPhase(input, kFs, kFc, 4);
  ASSERT_EQ(output.size(), input.size());

  // Two passes: gain |H(20 Hz)|^2 = 1 - 6.6e-12. Away from the edges (first and last 0.05 s,
  // 25 cutoff periods) the odd-padding disturbance has decayed to round-off.
  constexpr double kSampleTolerance = 1e-9;
  const double gain = std::pow(PrewarpedAnalogMagnitude(kF, kFs, kFc, 4), 2);
  const std::size_t margin = 500;
  for (std::size_t i = margin; i + margin < input.size(); ++i) {
    ASSERT_NEAR(output[i], gain * input[i], kSampleTolerance) << "sample " << i;
  }

  // Zero crossings by linear interpolation vs exact ones at (k pi - phase) / (2 pi f): equal to
  // within the interpolation error of a sine at 500 samples per period (~1e-8 s here).
  constexpr double kCrossingTolerance = 1e-7;  // s
  int crossings = 0;
  for (std::size_t i = margin; i + margin < output.size(); ++i) {
    if ((output[i] < 0.0) == (output[i + 1] < 0.0)) continue;
    const double crossing_s =
        time[i] + (time[i + 1] - time[i]) * output[i] / (output[i] - output[i + 1]);
    const double k =
        std::round((2.0 * std::numbers::pi * kF * crossing_s + kPhase) / std::numbers::pi);
    EXPECT_NEAR(crossing_s, (k * std::numbers::pi - kPhase) / (2.0 * std::numbers::pi * kF),
                kCrossingTolerance);
    ++crossings;
  }
  EXPECT_EQ(crossings, 16);  // 0.4 s of a 20 Hz sine
}

TEST(FilterLowPassZeroPhase, SineAtTwiceCutoffIsAttenuatedByMagnitudeSquared) {
  constexpr double kFs = 200000.0;
  constexpr double kFc = 1000.0;
  constexpr double kF = 2.0 * kFc;
  const std::vector<double> time = UniformTime(kFs, 40000);  // 0.2 s, 400 periods
  const std::vector<double> output = LowPassZeroPhase(Sine(time, kF, 0.0), kFs, kFc, 4);
  // Two passes: |H|^2 = 1/(1 + r^8) ~ 1/257. Amplitude over the middle 0.1 s (200 periods);
  // tolerance: relative 1e-6 covers round-off and the decayed edge transients.
  constexpr double kRelativeTolerance = 1e-6;
  const double expected = std::pow(PrewarpedAnalogMagnitude(kF, kFs, kFc, 4), 2);
  const double amplitude = ToneAmplitude(time, output, kF, 10000, 30000);
  EXPECT_NEAR(amplitude, expected, kRelativeTolerance * expected);
}

TEST(FilterLowPassZeroPhase, ToneGainsFollowTheSquaredButterworthMagnitude) {
  // The running filter against the closed-form prewarped Butterworth, squared (two passes), at
  // tones with whole periods in the middle 0.1 s; round-off of a unit tone after decayed edge
  // transients (measured worst 2.4e-14).
  constexpr double kGainTolerance = 1e-12;
  constexpr double kFs = 200000.0;
  constexpr double kFc = 1000.0;
  const std::vector<double> time = UniformTime(kFs, 40000);
  for (int order : {2, 4, 6, 8}) {
    for (double f_hz : {100.0, 500.0, 1000.0, 1500.0, 3000.0, 10000.0}) {
      const std::vector<double> output = LowPassZeroPhase(Sine(time, f_hz, 0.0), kFs, kFc, order);
      const double expected = std::pow(PrewarpedAnalogMagnitude(f_hz, kFs, kFc, order), 2);
      EXPECT_NEAR(ToneAmplitude(time, output, f_hz, 10000, 30000), expected, kGainTolerance)
          << "order " << order << ", f " << f_hz << " Hz";
    }
  }
}

TEST(FilterLowPassZeroPhase, ConstantIsPreservedEverywhere) {
  // Odd padding of a constant is the same constant, and each pass starts in steady state, so
  // only round-off remains, at the edges too.
  constexpr double kRoundoffTolerance = 1e-12;  // relative to the constant
  constexpr double kValue = 98100.0;            // N
  for (int order : {2, 4, 6, 8}) {
    for (std::size_t count : {2u, 7u, 100u, 20000u}) {
      const std::vector<double> input(count, kValue);
      const std::vector<double> output = LowPassZeroPhase(input, 200000.0, 500.0, order);
      ASSERT_EQ(output.size(), count);
      for (std::size_t i = 0; i < count; ++i) {
        ASSERT_NEAR(output[i], kValue, kRoundoffTolerance * kValue)
            << "order " << order << ", size " << count << ", sample " << i;
      }
    }
  }
}

TEST(FilterLowPassZeroPhase, RampIsPreservedAtTheEdges) {
  // A ramp is extended exactly by odd padding and a zero-phase unit-DC filter passes it; only
  // the start-up transient (steady state for a step, not a ramp) remains, decayed by e^-20
  // over the pad. Measured max error / (rise per cutoff period): 1.8e-10 (order 2), 3.3e-10
  // (4), 1.9e-10 (8); scipy's padlen 3 (order + 1) would give 0.18, 0.34, 0.68.
  constexpr double kEdgeTolerance = 1e-8;  // relative to the rise per cutoff period
  constexpr double kFs = 200000.0;
  constexpr double kFc = 1000.0;
  constexpr double kSlope = 1000.0;  // units/s
  const std::vector<double> time = UniformTime(kFs, 10000);
  std::vector<double> ramp(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) ramp[i] = 5.0 + kSlope * time[i];
  const double rise_per_cutoff_period = kSlope / kFc;
  for (int order : {2, 4, 8}) {
    const std::vector<double> output = LowPassZeroPhase(ramp, kFs, kFc, order);
    double max_error = 0.0;
    for (std::size_t i = 0; i < ramp.size(); ++i) {
      max_error = std::max(max_error, std::abs(output[i] - ramp[i]));
    }
    EXPECT_LT(max_error, kEdgeTolerance * rise_per_cutoff_period) << "order " << order;
  }
}

TEST(FilterLowPassZeroPhase, StepKeepsItsLevelsAndIsAntisymmetric) {
  constexpr double kFs = 10000.0;
  constexpr double kFc = 200.0;
  constexpr std::size_t kCount = 4000;
  constexpr std::size_t kStep = 2000;  // first sample at the high level
  constexpr double kLow = -3.0, kHigh = 7.0;
  std::vector<double> input(kCount, kLow);
  std::fill(input.begin() + kStep, input.end(), kHigh);
  const std::vector<double> output = LowPassZeroPhase(input, kFs, kFc, 4);

  // DC gain |H(0)|^2 = 1: far (> 0.1 s = 20 cutoff periods) from the step, both levels return
  // to round-off, edges included.
  constexpr double kLevelTolerance = 1e-9;
  for (std::size_t i = 0; i < kStep - 1000; ++i) ASSERT_NEAR(output[i], kLow, kLevelTolerance);
  for (std::size_t i = kStep + 1000; i < kCount; ++i) {
    ASSERT_NEAR(output[i], kHigh, kLevelTolerance);
  }
  // Zero phase: the filtfilt kernel is symmetric, so the response is antisymmetric about the
  // step at kStep - 1/2.
  constexpr double kSymmetryTolerance = 1e-9;
  for (std::size_t k = 0; k < 500; ++k) {
    ASSERT_NEAR(output[kStep - 1 - k] + output[kStep + k], kLow + kHigh, kSymmetryTolerance)
        << "offset " << k;
  }
  // Butterworth overshoots: the filtered step must leave the input range somewhere.
  EXPECT_GT(*std::max_element(output.begin(), output.end()), kHigh);
}

TEST(FilterLowPassZeroPhase, EmptyAndSingleSamplePassThrough) {
  EXPECT_TRUE(LowPassZeroPhase({}, 1000.0, 100.0).empty());
  const std::vector<double> one{4.5};
  EXPECT_EQ(LowPassZeroPhase(one, 1000.0, 100.0), one);
}

TEST(FilterLowPassZeroPhase, BadArgumentsThrowInputError) {
  const std::vector<double> signal(100, 1.0);
  try {
    LowPassZeroPhase(signal, 200000.0, 120000.0, 4, "output.rail_accel_lowpass_hz");
    FAIL() << "cutoff above Nyquist accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), "output.rail_accel_lowpass_hz");
    EXPECT_NE(std::string(error.what()).find("120000 Hz"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("100000 Hz"), std::string::npos) << error.what();
  }
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, 100000.0), InputError);  // at Nyquist
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, 0.0), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, -5.0), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, std::nan("")), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 0.0, 100.0), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, 1000.0, 3), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, 1000.0, 10), InputError);
  EXPECT_THROW(LowPassZeroPhase(signal, 200000.0, 1000.0, 0), InputError);
  EXPECT_THROW(ButterworthMagnitude(10.0, 200000.0, 150000.0, 4), InputError);
}

TEST(FilterResampleLinear, InterpolatesNonUniformSamples) {
  // A piecewise-linear reference: the value on each interval is computed by hand.
  constexpr double kTolerance = 1e-12;  // round-off
  const std::vector<double> time{0.0, 0.1, 0.4, 1.0};
  const std::vector<double> value{1.0, 3.0, -3.0, 0.0};
  const std::vector<double> query{0.05, 0.1, 0.25, 0.7, 1.0, 0.0};
  const std::vector<double> expected{2.0, 3.0, 0.0, -1.5, 0.0, 1.0};
  const std::vector<double> result = ResampleLinear(time, value, query);
  ASSERT_EQ(result.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(result[i], expected[i], kTolerance) << "query " << query[i];
  }
}

TEST(FilterResampleLinear, ClampsOutsideTheRecord) {
  const std::vector<double> time{1.0, 2.0, 3.0};
  const std::vector<double> value{10.0, 20.0, 40.0};
  const std::vector<double> query{-5.0, 0.999, 3.001, 1e9};
  EXPECT_EQ(ResampleLinear(time, value, query), (std::vector<double>{10.0, 10.0, 40.0, 40.0}));
}

TEST(FilterResampleLinear, ReproducesALinearFunction) {
  // Linear interpolation is exact for a linear function, on any grid.
  constexpr double kTolerance = 1e-12;
  std::vector<double> time, value;
  for (int i = 0; i < 50; ++i) {
    time.push_back(0.01 * i * i);  // non-uniform
    value.push_back(2.0 - 3.0 * time.back());
  }
  std::vector<double> query;
  for (int i = 0; i <= 100; ++i) query.push_back(0.2401 * i);
  const std::vector<double> result = ResampleLinear(time, value, query);
  for (std::size_t i = 0; i < query.size(); ++i) {
    const double clamped = std::clamp(query[i], time.front(), time.back());
    EXPECT_NEAR(result[i], 2.0 - 3.0 * clamped, kTolerance);
  }
}

TEST(FilterResampleLinearDeathTest, MismatchedLengthsAreAnInternalError) {
  const std::vector<double> time{0.0, 1.0};
  const std::vector<double> value{0.0};
  const std::vector<double> query{0.5};
  EXPECT_DEATH(ResampleLinear(time, value, query), "internal error");
}

}  // namespace
}  // namespace wt
