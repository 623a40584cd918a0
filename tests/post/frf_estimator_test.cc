// The H1 estimator against closed forms: a single-DOF oscillator m x'' + c x' + k x = f, whose
// receptance is H(w) = 1 / (k - m w^2 + i c w) and impulse response
// h(t) = exp(-zeta wn t) sin(wd t) / (m wd).
#include "post/frf_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

namespace wt {
namespace {

// The oscillator: 100 Hz, 2 % damping, 10 kg.
constexpr double kMass = 10.0, kNaturalHz = 100.0, kZeta = 0.02;
// 100 kHz sampling: the sampled impulse response aliases by about (pi^2 / 3) (f / fs)^2
// relative (3e-4 at 1 kHz); 1 s holds the response to exp(-zeta wn T) = 3.5e-6 of its peak.
constexpr double kSampleRateHz = 1e5, kRecordS = 1.0;
// Aliasing (3e-4) plus the truncated tail (3.5e-6 of the peak) plus the linear interpolation
// between bins near the 4 Hz wide peak: 1.7e-3 measured with the default 4x zero-padding (bins
// 0.19 Hz apart), 1e-4 with 16x (ClosedFormProcessing).
constexpr double kClosedFormTolerance = 1e-3;
constexpr int kClosedFormPadding = 16;

double Wn() { return 2.0 * std::numbers::pi * kNaturalHz; }

std::complex<double> Receptance(std::complex<double> w) {
  const double k = kMass * Wn() * Wn(), c = 2.0 * kZeta * kMass * Wn();
  return 1.0 / (k - kMass * w * w + std::complex<double>(0.0, 1.0) * c * w);
}

// h(n dt), n = 0 .. samples - 1.
Eigen::VectorXd ImpulseResponse(int samples) {
  const double wd = Wn() * std::sqrt(1.0 - kZeta * kZeta), dt = 1.0 / kSampleRateHz;
  Eigen::VectorXd h(samples);
  for (int n = 0; n < samples; ++n)
    h(n) = std::exp(-kZeta * Wn() * n * dt) * std::sin(wd * n * dt) / (kMass * wd);
  return h;
}

// A unit impulse (area 1 N s: one sample of 1 / dt) and the sampled response to it.
ImpactRecord ImpulseHit() {
  const int samples = static_cast<int>(kRecordS * kSampleRateHz) + 1;
  ImpactRecord hit;
  hit.force = Eigen::VectorXd::Zero(samples);
  hit.force(0) = kSampleRateHz;
  hit.responses = ImpulseResponse(samples);
  return hit;
}

// The response to `force` by discrete convolution with h (x = dt sum h f), so that X = dt H_d F
// holds exactly for the sampled system while the record holds the decayed response.
ImpactRecord HitWith(const Eigen::VectorXd& force) {
  const Eigen::Index samples = force.size();
  const Eigen::VectorXd h = ImpulseResponse(static_cast<int>(samples));
  ImpactRecord hit;
  hit.force = force;
  hit.responses = Eigen::MatrixXd::Zero(samples, 1);
  for (Eigen::Index j = 0; j < samples; ++j)
    if (force(j) != 0.0)
      hit.responses.col(0).tail(samples - j) += force(j) / kSampleRateHz * h.head(samples - j);
  return hit;
}

FrfProcessing Processing() {
  FrfProcessing p;
  p.sample_rate_hz = kSampleRateHz;
  return p;
}

FrfProcessing ClosedFormProcessing() {
  FrfProcessing p = Processing();
  p.zero_padding = kClosedFormPadding;
  return p;
}

std::vector<double> Frequencies() {
  std::vector<double> f;
  for (double x = 10.0; x <= 1000.0; x *= 1.05) f.push_back(x);
  return f;
}

TEST(FrfEstimator, ImpulseOfOscillatorGivesItsReceptance) {
  const ImpactRecord hit = ImpulseHit();
  const FrfEstimate e = EstimateH1(std::span<const ImpactRecord>(&hit, 1), ClosedFormProcessing());
  EXPECT_EQ(e.fft_size, 2097152);  // next power of two >= 16 x 100001
  EXPECT_NEAR(e.resolution_hz(), kSampleRateHz / e.fft_size, 1e-12);
  const std::vector<double> f = Frequencies();
  const Eigen::MatrixXcd h1 = InterpolateFrf(e, f);
  for (size_t i = 0; i < f.size(); ++i) {
    const std::complex<double> exact = Receptance(2.0 * std::numbers::pi * f[i]);
    EXPECT_LT(std::abs(h1(static_cast<Eigen::Index>(i), 0) - exact),
              kClosedFormTolerance * std::abs(exact))
        << f[i] << " Hz";
  }
}

// Multiplying force and response by exp(-sigma t) evaluates H at the complex frequency
// w - i sigma (Ewins sec. 3.10): every mode decays faster by sigma.
TEST(FrfEstimator, ExponentialWindowAddsKnownDamping) {
  const ImpactRecord hit = ImpulseHit();
  FrfProcessing p = ClosedFormProcessing();
  p.exponential_end = 0.01;
  const FrfEstimate e = EstimateH1(std::span<const ImpactRecord>(&hit, 1), p);
  const double sigma = std::log(100.0) / kRecordS;
  EXPECT_NEAR(e.exponential_decay_per_s, sigma, 1e-9 * sigma);
  EXPECT_NEAR(e.AddedDampingRatio(kNaturalHz), sigma / Wn(), 1e-12);
  const std::vector<double> f = Frequencies();
  const Eigen::MatrixXcd h1 = InterpolateFrf(e, f);
  double peak_windowed = 0.0;
  for (size_t i = 0; i < f.size(); ++i) {
    const std::complex<double> shifted(2.0 * std::numbers::pi * f[i], -sigma);
    const std::complex<double> expected = Receptance(shifted);
    EXPECT_LT(std::abs(h1(static_cast<Eigen::Index>(i), 0) - expected),
              kClosedFormTolerance * std::abs(expected))
        << f[i] << " Hz";
    peak_windowed = std::max(peak_windowed, std::abs(h1(static_cast<Eigen::Index>(i), 0)));
  }
  // The added damping is visible: the peak drops below the undamped-window peak 1 / (2 zeta k)
  // by about zeta / (zeta + sigma / wn) (0.80 here), far beyond the tolerance.
  const double true_peak = 1.0 / (2.0 * kZeta * kMass * Wn() * Wn());
  EXPECT_LT(peak_windowed, 0.9 * true_peak);
}

TEST(FrfEstimator, WindowsHaveTheirDocumentedShape) {
  FrfProcessing p = Processing();
  p.exponential_end = 0.05;
  p.force_window_s = 1e-3;
  p.hann = true;
  Eigen::VectorXd force_window, response_window;
  FrfWindows(p, 1001, &force_window, &response_window);
  EXPECT_DOUBLE_EQ(response_window(0), 0.0);                  // Hann starts at 0
  EXPECT_NEAR(response_window(500), std::sqrt(0.05), 1e-12);  // Hann 1 x exp at T / 2
  EXPECT_NEAR(force_window(50), response_window(50), 1e-15);  // inside the force window
  EXPECT_EQ(force_window(100), 0.0);                          // t = 1 ms: outside
  p.hann = false;
  FrfWindows(p, 1001, &force_window, &response_window);
  EXPECT_NEAR(response_window(1000), 0.05, 1e-12);  // the exponential's end value
}

// Several hits of different force shapes on a noise-free linear system: H1 is the receptance and
// the coherence is 1; noise on the response lowers it.
TEST(FrfEstimator, CoherenceIsOneWithoutNoise) {
  const int samples = static_cast<int>(kRecordS * kSampleRateHz) + 1;
  std::vector<ImpactRecord> hits;
  for (int hit = 0; hit < 3; ++hit) {
    Eigen::VectorXd force = Eigen::VectorXd::Zero(samples);
    const int width = 20 + 15 * hit;  // half-sines of 0.2, 0.35 and 0.5 ms
    for (int n = 0; n <= width; ++n)
      force(n) = (1.0 + hit) * std::sin(std::numbers::pi * n / width);
    hits.push_back(HitWith(force));
  }
  const FrfEstimate e = EstimateH1(hits, Processing());
  const std::vector<double> f = Frequencies();
  const Eigen::MatrixXd coherence = InterpolateCoherence(e, f);
  for (size_t i = 0; i < f.size(); ++i)
    EXPECT_NEAR(coherence(static_cast<Eigen::Index>(i), 0), 1.0, 1e-9) << f[i] << " Hz";

  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 1e-7);  // about 3 % of the peak response
  for (ImpactRecord& hit : hits)
    for (Eigen::Index n = 0; n < samples; ++n) hit.responses(n, 0) += noise(random);
  const Eigen::MatrixXd noisy = InterpolateCoherence(EstimateH1(hits, Processing()), f);
  EXPECT_LT(noisy.minCoeff(), 0.9);
}

// 64-bit sizes: 3e9 samples x 4 is past 2^31 (a doubled int overflowed there).
TEST(FrfEstimator, FftSizeIsTheNextPowerOfTwoIn64Bits) {
  EXPECT_EQ(FrfFftSize(100001, 16), Eigen::Index{2097152});
  EXPECT_EQ(FrfFftSize(Eigen::Index{3000000000}, 4), Eigen::Index{1} << 34);
  EXPECT_EQ(FrfFftSize(1024, 1), Eigen::Index{1024});
}

TEST(FrfEstimator, RefusesAVanishingExponentialEnd) {
  FrfProcessing p = Processing();
  std::string error;
  p.exponential_end = 1e-320;  // ln(1 / w_end) = inf: an all-zero FRF
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("1e-6"), std::string::npos) << error;
  p.exponential_end = kMinExponentialEnd;
  EXPECT_TRUE(p.IsValid(&error));
}

// A half-sine of length T_p has |F(f)| proportional to |cos(pi f T_p)| / |1 - (2 f T_p)^2|: 0 dB
// at DC, a zero at 1.5 / T_p. ForceLevelDb follows it (bins of a 0.5 ms pulse, 100 kHz).
TEST(FrfEstimator, ForceLevelFollowsTheHalfSineSpectrum) {
  // Sampled vs continuous pulse at 50 samples per pulse: 0.011 dB measured at 2 kHz.
  constexpr double kLevelToleranceDb = 0.03;
  constexpr double kPulseS = 0.5e-3;
  Eigen::VectorXd force = Eigen::VectorXd::Zero(10001);
  for (int n = 0; n <= 50; ++n) force(n) = std::sin(std::numbers::pi * n / 50.0);
  const FrfEstimate e = EstimateH1(
      std::span<const ImpactRecord>(std::vector<ImpactRecord>{HitWith(force)}), Processing());
  EXPECT_DOUBLE_EQ(e.ForceLevelDb(0), 0.0);
  for (double f : {500.0, 1000.0, 2000.0}) {
    const auto k = static_cast<Eigen::Index>(std::lround(f / e.resolution_hz()));
    const double x = e.frequency_hz(k) * kPulseS;
    const double exact =
        20.0 * std::log10(std::abs(std::cos(std::numbers::pi * x) / (1.0 - 4.0 * x * x)));
    EXPECT_NEAR(e.ForceLevelDb(k), exact, kLevelToleranceDb) << f << " Hz";
  }
  const auto zero = static_cast<Eigen::Index>(std::lround(1.5 / kPulseS / e.resolution_hz()));
  EXPECT_LT(e.ForceLevelDb(zero), -40.0);  // the first zero at 3 kHz
}

}  // namespace
}  // namespace wt
