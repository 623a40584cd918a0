// The offset alignment of core/alignment.h on closed-form signals: a ringing burst (a decaying
// sinusoid after an impact) measured with a known clock offset, against a "model" whose
// ringing has the wrong frequency, damping and amplitude, as at a start 40 % off.
#include "core/alignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace wt::calib {
namespace {

// A burst at t0: a(t) = amplitude (1 - exp(-s / rise)) exp(-s / tau) sin(2 pi f s + phase),
// s = t - t0 >= 0, plus a slow quasi-static bowl that the envelope's trend removal must not
// confuse with the event. The rise (0.3 ms, about an impact's contact time) and the phase make
// the onset smooth, as in a measured impact, so that no zero crossing marks the event.
std::vector<double> Burst(const std::vector<double>& t, double t0, double f, double tau,
                          double amplitude, double phase = 0.0) {
  constexpr double kRise = 3e-4;  // s
  std::vector<double> y(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    const double s = t[i] - t0;
    y[i] = 0.05 * amplitude * std::cos(2 * std::numbers::pi * 20 * t[i]);
    if (s >= 0)
      y[i] += amplitude * (1 - std::exp(-s / kRise)) * std::exp(-s / tau) *
              std::sin(2 * std::numbers::pi * f * s + phase);
  }
  return y;
}

std::vector<double> Times(double rate, double duration) {
  std::vector<double> t;
  for (int i = 0; i * (1 / rate) <= duration + 1e-12; ++i) t.push_back(i / rate);
  return t;
}

// The measured burst is the model's "true" burst at model time 0.015 s; model time =
// measured time + offset, so it appears at measured time 0.015 - offset.
constexpr double kImpact = 0.015;       // s, model time
constexpr double kTrueOffset = 0.0013;  // s, the truth
constexpr double kModelRate = 1e5;      // Hz
constexpr double kMeasuredRate = 2e4;

struct Pair {
  std::vector<double> model_time, model, measured_time, measured;
};

Pair MakePair(double model_frequency, double model_tau, double model_amplitude,
              double model_phase = 0.0) {
  Pair p;
  p.model_time = Times(kModelRate, 0.035);
  p.model = Burst(p.model_time, kImpact, model_frequency, model_tau, model_amplitude, model_phase);
  p.measured_time = Times(kMeasuredRate, 0.035);
  p.measured = Burst(p.measured_time, kImpact - kTrueOffset, 2000, 0.002, 300);
  return p;
}

TEST(EnergyEnvelope, IsOneBumpAtTheImpactAndIgnoresAConstantAndATrend) {
  const std::vector<double> t = Times(kModelRate, 0.035);
  std::vector<double> y = Burst(t, kImpact, 2000, 0.002, 1.0);
  const std::vector<double> e = EnergyEnvelope(y, kModelRate, 200);
  // A constant and a straight line added to the signal: the trend removal takes them out
  // exactly (a least-squares line of the same samples), so the envelope does not change.
  for (size_t i = 0; i < y.size(); ++i) y[i] += 7.0 + 300.0 * t[i];
  const std::vector<double> shifted = EnergyEnvelope(y, kModelRate, 200);
  ASSERT_EQ(e.size(), t.size());
  for (size_t i = 0; i < e.size(); ++i) ASSERT_NEAR(shifted[i], e[i], 1e-9);
  // Its maximum lies just after the impact (within the ringing's decay time, 2 ms), not on a
  // cycle of the 2 kHz ringing and not on the 20 Hz bowl.
  size_t arg = 0;
  for (size_t i = 0; i < e.size(); ++i)
    if (e[i] > e[arg]) arg = i;
  EXPECT_GT(t[arg], kImpact);
  EXPECT_LT(t[arg], kImpact + 0.002);
}

EnvelopeAlignment AlignPair(const Pair& p, bool envelopes) {
  if (!envelopes)
    return AlignEnvelopes(p.model_time, p.model, p.measured_time, p.measured, -0.02, 0.02, 1e-5);
  return AlignEnvelopes(p.model_time, EnergyEnvelope(p.model, kModelRate, 200), p.measured_time,
                        EnergyEnvelope(p.measured, kMeasuredRate, 200), -0.02, 0.02, 1e-5);
}

// The envelopes do not see the ringing's frequency or phase: with the model's ringing 20-25 %
// off in frequency and at any phase (the decay right), every alignment is within 0.02 ms of
// the truth (measured: within 0.007 ms), over +-20 ms on a 10 us grid. The raw signals'
// correlation, over the same range, moves with the phase and the frequency (measured: -0.35 to
// +0.3 ms, about a period of the ringing): their spread is more than ten times the envelopes'.
TEST(AlignEnvelopes, DoNotDependOnTheRingingsFrequencyOrPhase) {
  double envelope_min = 1, envelope_max = -1, raw_min = 1, raw_max = -1;
  for (double frequency : {1600.0, 2000.0, 2500.0}) {
    for (double phase : {0.0, 1.0, 2.5}) {
      const Pair p = MakePair(frequency, 0.002, 150, phase);
      const EnvelopeAlignment a = AlignPair(p, true);
      EXPECT_NEAR(a.offset, kTrueOffset, 2e-5) << frequency << " Hz, phase " << phase;
      EXPECT_GT(a.correlation, 0.9);
      EXPECT_EQ(a.candidates, 4001);  // +-20 ms at 10 us
      envelope_min = std::min(envelope_min, a.offset - kTrueOffset);
      envelope_max = std::max(envelope_max, a.offset - kTrueOffset);
      const EnvelopeAlignment raw = AlignPair(p, false);
      raw_min = std::min(raw_min, raw.offset - kTrueOffset);
      raw_max = std::max(raw_max, raw.offset - kTrueOffset);
    }
  }
  EXPECT_GT(raw_max - raw_min, 10 * (envelope_max - envelope_min));
  EXPECT_GT(raw_max - raw_min, 2e-4);
}

// What the envelopes do see is the decay: a model ringing that decays 40 % faster or slower
// puts its envelope's weight earlier or later. The bias is bounded by 0.35 ms (measured: -0.32
// and +0.23 ms), whatever the frequency; the full-band fit that follows moves the offset the
// rest of the way (the twins of twin_staged_test.cc and scripts/calibration-benchmark.py).
TEST(AlignEnvelopes, ADecayFortyPercentOffBiasesTheOffsetByLessThanAThirdOfAMillisecond) {
  for (double frequency : {1600.0, 2500.0}) {
    for (double tau : {0.0012, 0.0028}) {
      const EnvelopeAlignment a = AlignPair(MakePair(frequency, tau, 150, 1.0), true);
      EXPECT_NEAR(a.offset, kTrueOffset, 3.5e-4) << frequency << " Hz, decay " << tau << " s";
    }
  }
}

TEST(AlignEnvelopes, StaysWithinTheBoundsAndClampsTheRefinement) {
  const Pair p = MakePair(2000, 0.002, 300);  // the model is exact
  const std::vector<double> model_envelope = EnergyEnvelope(p.model, kModelRate, 200);
  const std::vector<double> measured_envelope = EnergyEnvelope(p.measured, kMeasuredRate, 200);
  // The exact model: the offset to within the grid and the sampling (10 us).
  const EnvelopeAlignment exact = AlignEnvelopes(p.model_time, model_envelope, p.measured_time,
                                                 measured_envelope, -0.002, 0.002, 1e-5);
  EXPECT_NEAR(exact.offset, kTrueOffset, 1e-5);
  EXPECT_NEAR(exact.correlation, 1.0, 1e-3);
  // The truth outside the bounds: the best offset is the nearer bound.
  const EnvelopeAlignment bounded = AlignEnvelopes(p.model_time, model_envelope, p.measured_time,
                                                   measured_envelope, -0.002, 0.0005, 1e-5);
  EXPECT_DOUBLE_EQ(bounded.offset, 0.0005);
  // A degenerate range is its one point.
  const EnvelopeAlignment point = AlignEnvelopes(p.model_time, model_envelope, p.measured_time,
                                                 measured_envelope, 0.001, 0.001, 1e-5);
  EXPECT_EQ(point.offset, 0.001);
  EXPECT_EQ(point.candidates, 1);
}

TEST(AlignEnvelopes, AConstantEnvelopeHasNoCorrelationAndKeepsZero) {
  const Pair p = MakePair(2000, 0.002, 300);
  const std::vector<double> flat(p.measured_time.size(), 1.0);
  const std::vector<double> model_envelope = EnergyEnvelope(p.model, kModelRate, 200);
  const EnvelopeAlignment a =
      AlignEnvelopes(p.model_time, model_envelope, p.measured_time, flat, -0.002, 0.002, 1e-5);
  EXPECT_TRUE(std::isnan(a.correlation));
  EXPECT_EQ(a.offset, 0.0);
}

}  // namespace
}  // namespace wt::calib
