#include "wheel/wheel_profile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "base/errors.h"
#include "wheel/defects.h"  // tests/wheel

namespace wt {
namespace {

// The paper case: R_W = 0.495 m, a 100 mm flat, NH = 201.
constexpr double kPaperRadius = 0.495;      // m
constexpr double kPaperFlatLength = 0.100;  // m
constexpr int kPaperHarmonics = 201;

// Rounding of a few operations on values ~0.5 m (eps * R ~ 1e-16 m, times a few).
constexpr double kRoundingTolerance = 1e-15;  // m

double PaperHalfAngle() { return std::asin(kPaperFlatLength / (2.0 * kPaperRadius)); }

TEST(WheelProfileTest, ChordDepthMatchesClosedForm) {
  // The notes quote 2.53 mm: a 3-digit value, so +-5e-6 m.
  constexpr double kQuotedDepth = 2.53e-3, kQuotedDepthTolerance = 5e-6;
  const double direct = kPaperRadius - std::sqrt(kPaperRadius * kPaperRadius -
                                                 kPaperFlatLength * kPaperFlatLength / 4.0);
  // The direct formula loses ~eps * R / d ~ 1e-13 relative to cancellation, so 1e-15 m.
  EXPECT_NEAR(WheelProfile::ChordDepth(kPaperRadius, kPaperFlatLength), direct, kRoundingTolerance);
  EXPECT_NEAR(direct, kQuotedDepth, kQuotedDepthTolerance);
  const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  EXPECT_NEAR(profile.exact_depth(), direct, kRoundingTolerance);
  // The deepest point is the flat's centre: R - R cos(phi0).
  EXPECT_NEAR(kPaperRadius - profile.ExactRadius(0.0), profile.exact_depth(), kRoundingTolerance);
}

TEST(WheelProfileTest, ChordExactRadiusIsPolarLineInsideAndNominalOutside) {
  const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  const double phi0 = PaperHalfAngle();
  const double apothem = kPaperRadius * std::cos(phi0);  // R cos(phi0)
  EXPECT_NEAR(profile.ExactRadius(0.0), apothem, kRoundingTolerance);
  // A straight chord in polar form: r = R cos(phi0) / cos(theta).
  EXPECT_NEAR(profile.ExactRadius(0.5 * phi0), apothem / std::cos(0.5 * phi0), kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(-0.9 * phi0), apothem / std::cos(0.9 * phi0), kRoundingTolerance);
  // Outside the flat: the undamaged tread.
  EXPECT_EQ(profile.ExactRadius(phi0 + 1e-9), kPaperRadius);
  EXPECT_EQ(profile.ExactRadius(-phi0 - 1e-9), kPaperRadius);
  EXPECT_EQ(profile.ExactRadius(std::numbers::pi), kPaperRadius);
  // Periodic in theta (wrapping loses ~eps * 20 rad in the angle).
  EXPECT_NEAR(profile.ExactRadius(6.0 * std::numbers::pi), apothem, kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(-4.0 * std::numbers::pi + 0.5 * phi0),
              apothem / std::cos(0.5 * phi0), kRoundingTolerance);
  // The chord's corners are on the circle: continuous at |theta| = phi0.
  EXPECT_NEAR(profile.ExactRadius(phi0 * (1.0 - 1e-12)), kPaperRadius, 1e-12);
}

TEST(WheelProfileTest, ChordCoefficientsMatchAnalyticRecurrence) {
  // Independent closed form: a_ck = (1/pi)[R cos(phi0) I_k - 2 R sin(k phi0)/k], with
  // I_k = int_{-phi0}^{phi0} cos(k t)/cos(t) dt obeying I_{k+1} = 4 sin(k phi0)/k - I_{k-1}
  // (from cos((k+1)t) + cos((k-1)t) = 2 cos(kt) cos(t)), I_0 = 2 ln(sec phi0 + tan phi0),
  // I_1 = 2 phi0. The code integrates by Gauss-Legendre panels instead.
  // Spectral quadrature: ~1e-17 m measured; 1e-13 m leaves room for other compilers.
  constexpr double kCoefficientTolerance = 1e-13;
  const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  const double phi0 = PaperHalfAngle(), apothem = kPaperRadius * std::cos(phi0);
  double integral_previous = 2.0 * std::log(1.0 / std::cos(phi0) + std::tan(phi0));  // I_0
  double integral = 2.0 * phi0;                                                      // I_1
  ASSERT_EQ(profile.cosine_coefficients().size(), kPaperHarmonics + 1);
  ASSERT_EQ(profile.sine_coefficients().size(), kPaperHarmonics + 1);
  for (int k = 1; k <= kPaperHarmonics; ++k) {
    const double expected =
        (apothem * integral - 2.0 * kPaperRadius * std::sin(k * phi0) / k) / std::numbers::pi;
    EXPECT_NEAR(profile.cosine_coefficients()(k), expected, kCoefficientTolerance) << "k = " << k;
    // A flat symmetric about theta = 0 has no sine terms.
    EXPECT_NEAR(profile.sine_coefficients()(k), 0.0, kCoefficientTolerance) << "k = " << k;
    const double integral_next = 4.0 * std::sin(k * phi0) / k - integral_previous;
    integral_previous = integral;
    integral = integral_next;
  }
  EXPECT_EQ(profile.sine_coefficients()(0), 0.0);
}

TEST(WheelProfileTest, ChordMeanRadiusMatchesAnalyticMean) {
  // a_0 = (1/2 pi) int R(theta) = R + (R/pi)[cos(phi0) ln(sec phi0 + tan phi0) - phi0]
  // (int sec = ln(sec + tan)). Quadrature is spectral; 1e-14 m is rounding of ~0.5 m values.
  constexpr double kMeanTolerance = 1e-14;
  const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  const double phi0 = PaperHalfAngle();
  const double expected =
      kPaperRadius + kPaperRadius / std::numbers::pi *
                         (std::cos(phi0) * std::log(1.0 / std::cos(phi0) + std::tan(phi0)) - phi0);
  EXPECT_NEAR(profile.cosine_coefficients()(0), expected, kMeanTolerance);
  // Cross-check of the magnitude: mean change ~ (2/3) d phi0 / pi for a shallow flat
  // (the mean of a parabola-shaped dip of depth d over 2 phi0); the difference is of
  // relative order phi0^2 ~ 1e-2 times a small factor (8.5e-4 measured): allow 1 %.
  const double depth = profile.exact_depth();
  EXPECT_NEAR(kPaperRadius - expected, 2.0 / 3.0 * depth * phi0 / std::numbers::pi,
              0.01 * (kPaperRadius - expected));
}

TEST(WheelProfileTest, NoDefectHasOnlyTheMeanRadius) {
  const WheelProfile profile(kPaperRadius, WheelDefect{}, 50);
  EXPECT_EQ(profile.cosine_coefficients()(0), kPaperRadius);
  for (int k = 1; k <= 50; ++k) {
    EXPECT_EQ(profile.cosine_coefficients()(k), 0.0);
    EXPECT_EQ(profile.sine_coefficients()(k), 0.0);
  }
  EXPECT_EQ(profile.exact_depth(), 0.0);
  EXPECT_EQ(profile.ReconstructionMaxError(), 0.0);
  for (double theta : {-7.0, -1.0, 0.0, 0.3, 3.0, 100.0}) {
    double radius, slope;
    profile.Evaluate(ProfileKind::kFourier, theta, &radius, &slope);
    EXPECT_NEAR(radius, kPaperRadius, kRoundingTolerance);  // FFT rounding only
    EXPECT_NEAR(slope, 0.0, 1e-12);  // rounding divided by the grid step ~1e-4 rad
    profile.Evaluate(ProfileKind::kExact, theta, &radius, &slope);
    EXPECT_EQ(radius, kPaperRadius);
    EXPECT_EQ(slope, 0.0);
    EXPECT_EQ(profile.FourierRadius(theta), kPaperRadius);
  }
}

TEST(WheelProfileTest, TableOfSampledHarmonicsGivesSincSquaredCoefficients) {
  // The linear interpolant of N uniform samples of cos(m theta) is a sum of hat functions;
  // its Fourier coefficient is sinc^2(k h / 2) times the DFT of the samples, so exactly
  // a_cm = eps sinc^2(m h / 2) and 0 for every other k < N - m (no aliasing below N - m).
  // The code integrates each linear segment in closed form, a different route.
  constexpr int kPoints = 64, kHarmonics = 40;  // 40 < 64 - 5: no alias in range
  constexpr int kCosineOrder = 3, kSineOrder = 5;
  constexpr double kCosineAmplitude = -1e-3, kSineAmplitude = 4e-4;  // m
  constexpr double kTableCoefficientTolerance = 1e-16;               // m: rounding of ~1e-3 m terms
  const double step = 2.0 * std::numbers::pi / kPoints;
  std::vector<double> angle, deviation;
  for (int j = 0; j < kPoints; ++j) {
    const double theta = -std::numbers::pi + j * step;  // last point pi - h < pi
    angle.push_back(theta);
    deviation.push_back(kCosineAmplitude * std::cos(kCosineOrder * theta) +
                        kSineAmplitude * std::sin(kSineOrder * theta));
  }
  const WheelProfile profile(kPaperRadius, test::DefectTable(angle, deviation), kHarmonics);
  auto sinc_squared = [&](int k) {
    const double x = 0.5 * k * step;
    return std::pow(std::sin(x) / x, 2);
  };
  EXPECT_NEAR(profile.cosine_coefficients()(0), kPaperRadius, kRoundingTolerance);
  for (int k = 1; k <= kHarmonics; ++k) {
    const double cosine = k == kCosineOrder ? kCosineAmplitude * sinc_squared(k) : 0.0;
    const double sine = k == kSineOrder ? kSineAmplitude * sinc_squared(k) : 0.0;
    EXPECT_NEAR(profile.cosine_coefficients()(k), cosine, kTableCoefficientTolerance) << k;
    EXPECT_NEAR(profile.sine_coefficients()(k), sine, kTableCoefficientTolerance) << k;
  }
  // ExactRadius interpolates linearly between the samples, the wrap segment included.
  EXPECT_NEAR(profile.ExactRadius(angle[10]), kPaperRadius + deviation[10], kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(0.5 * (angle[10] + angle[11])),
              kPaperRadius + 0.5 * (deviation[10] + deviation[11]), kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(std::numbers::pi - 0.5 * step),
              kPaperRadius + 0.5 * (deviation.back() + deviation.front()), kRoundingTolerance);
}

TEST(WheelProfileTest, TableWrapsFromTheLastPointToTheFirst) {
  // Two points: the wrap segment runs from theta = 1 (2 mm) to -1 + 2 pi (0 mm), so at
  // theta = pi, its midpoint, the deviation is 1 mm; the "inner" segment -1..1 rises 0..2 mm.
  const WheelProfile profile(kPaperRadius, test::DefectTable({-1.0, 1.0}, {0.0, 2e-3}), 100);
  EXPECT_NEAR(profile.ExactRadius(std::numbers::pi), kPaperRadius + 1e-3, kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(-std::numbers::pi), kPaperRadius + 1e-3, kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(0.0), kPaperRadius + 1e-3, kRoundingTolerance);
  EXPECT_NEAR(profile.ExactRadius(0.5), kPaperRadius + 1.5e-3, kRoundingTolerance);
  double radius, slope;
  profile.Evaluate(ProfileKind::kExact, 0.5, &radius, &slope);
  EXPECT_NEAR(slope, 1e-3, 1e-18);  // 2 mm over 2 rad
  profile.Evaluate(ProfileKind::kExact, std::numbers::pi, &radius, &slope);
  EXPECT_NEAR(slope, -2e-3 / (2.0 * std::numbers::pi - 2.0), 1e-18);
  // No material removed: the depth, max of (R - r), is 0 (at theta = -1).
  EXPECT_EQ(profile.exact_depth(), 0.0);
  // a_0: mean of the piecewise-linear deviation = 1 mm (both segments average 1 mm).
  EXPECT_NEAR(profile.cosine_coefficients()(0), kPaperRadius + 1e-3, kRoundingTolerance);
}

TEST(WheelProfileTest, ReconstructionErrorFallsAsHarmonicsGrow) {
  double previous_rms = 1.0, previous_max = 1.0;
  for (int harmonics : {25, 50, 100, 201, 400}) {
    const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), harmonics);
    std::printf("[ chord L = 0.1 m, R = 0.495 m ] NH = %3d: RMS error %.3e m, max error %.3e m\n",
                harmonics, profile.ReconstructionRmsError(), profile.ReconstructionMaxError());
    EXPECT_LT(profile.ReconstructionRmsError(), previous_rms) << "NH = " << harmonics;
    EXPECT_LT(profile.ReconstructionMaxError(), previous_max) << "NH = " << harmonics;
    previous_rms = profile.ReconstructionRmsError();
    previous_max = profile.ReconstructionMaxError();
  }
}

TEST(WheelProfileTest, PaperCaseReconstructionErrorIsTheKinkTruncationError) {
  // A slope jump J leaves a truncation error of J / (pi NH) at the kink: |theta| (jump 2)
  // has the series pi/2 - (4/pi) sum_{odd k} cos(k theta)/k^2, whose tail at theta = 0 is
  // (4/pi) sum_{odd k > NH} 1/k^2 ~ 2/(pi NH). The chord's corners have J = R tan(phi0).
  // The other corner adds O(1/(NH^2 phi0)), measured < 1 % at NH >= 100: allow 10 %.
  constexpr double kKinkBoundMargin = 1.10;
  const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  const double slope_jump = kPaperRadius * std::tan(PaperHalfAngle());
  const double kink_error = slope_jump / (std::numbers::pi * kPaperHarmonics);
  std::printf("[ paper case NH = 201 ] RMS %.4e m, max %.4e m, kink estimate J/(pi NH) %.4e m\n",
              profile.ReconstructionRmsError(), profile.ReconstructionMaxError(), kink_error);
  EXPECT_LT(profile.ReconstructionMaxError(), kKinkBoundMargin * kink_error);
  EXPECT_GT(profile.ReconstructionMaxError(), kink_error / kKinkBoundMargin);
  // The error is concentrated at the corners: the RMS is far below the max.
  EXPECT_LT(profile.ReconstructionRmsError(), 0.1 * profile.ReconstructionMaxError());
  // Direct check at the corner with the slow sum.
  EXPECT_NEAR(std::abs(profile.FourierRadius(PaperHalfAngle()) - kPaperRadius),
              profile.ReconstructionMaxError(), 0.02 * profile.ReconstructionMaxError());
}

TEST(WheelProfileTest, FastFourierEvaluationMatchesDirectSum) {
  // The spec: the tabulated series must agree with the direct sum of eq. (6) to 1e-9 m.
  constexpr double kInterpolationTolerance = 1e-9;  // m
  constexpr double kDifferenceStep = 1e-5;          // rad
  for (const WheelDefect& defect :
       {test::ChordFlat(kPaperFlatLength), test::HaversineFlat(0.2, 1.5e-3),
        test::DefectTable({-0.05, -0.01, 0.0, 0.03}, {0.0, -1e-3, -1.2e-3, 0.0})}) {
    const WheelProfile profile(kPaperRadius, defect, kPaperHarmonics);
    // Slope check against a central difference of the direct sum: truncation
    // h^2/6 max|R'''| <= h^2/6 sum k^3 |c_k|, plus rounding 2 eps R / h.
    double third_derivative_bound = 0.0;
    for (int k = 1; k <= kPaperHarmonics; ++k) {
      third_derivative_bound += std::pow(k, 3) * std::hypot(profile.cosine_coefficients()(k),
                                                            profile.sine_coefficients()(k));
    }
    const double slope_tolerance =
        kDifferenceStep * kDifferenceStep / 6.0 * third_derivative_bound +
        4.0 * 2.2e-16 * kPaperRadius / kDifferenceStep + 1e-9;
    double worst_radius = 0.0, worst_slope = 0.0;
    for (int i = 0; i < 3000; ++i) {
      // Dense near the defect, a few laps either way, off-grid.
      const double theta = (i % 3 == 0) ? -0.12 + 0.24 * i / 3000.0 : -20.0 + 40.0 * i / 2999.0;
      double radius, slope;
      profile.Evaluate(ProfileKind::kFourier, theta, &radius, &slope);
      worst_radius = std::max(worst_radius, std::abs(radius - profile.FourierRadius(theta)));
      const double difference = (profile.FourierRadius(theta + kDifferenceStep) -
                                 profile.FourierRadius(theta - kDifferenceStep)) /
                                (2.0 * kDifferenceStep);
      worst_slope = std::max(worst_slope, std::abs(slope - difference));
    }
    EXPECT_LT(worst_radius, kInterpolationTolerance);
    EXPECT_LT(worst_slope, slope_tolerance);
    std::printf("[ defect type %d ] interpolation error %.2e m, slope vs FD %.2e (bound %.2e)\n",
                static_cast<int>(profile.defect_type()), worst_radius, worst_slope,
                slope_tolerance);
  }
}

TEST(WheelProfileTest, ExactSlopeMatchesFiniteDifference) {
  // Central difference of a smooth function: h^2/6 |r'''|, |r'''| < 10 m/rad^3 on these
  // flats, h = 1e-6 rad -> 2e-12; rounding 2 eps R / h ~ 2e-10 m/rad.
  constexpr double kDifferenceStep = 1e-6, kSlopeTolerance = 1e-9;
  for (const WheelDefect& defect :
       {test::ChordFlat(kPaperFlatLength), test::HaversineFlat(0.2, 1.5e-3)}) {
    const WheelProfile profile(kPaperRadius, defect, 10);
    for (double theta : {-0.09, -0.05, -0.01, 0.02, 0.07, 0.5, 2.0}) {
      double radius, slope;
      profile.Evaluate(ProfileKind::kExact, theta, &radius, &slope);
      EXPECT_EQ(radius, profile.ExactRadius(theta));
      const double difference = (profile.ExactRadius(theta + kDifferenceStep) -
                                 profile.ExactRadius(theta - kDifferenceStep)) /
                                (2.0 * kDifferenceStep);
      EXPECT_NEAR(slope, difference, kSlopeTolerance) << "theta = " << theta;
    }
  }
  // At the chord corner the slope is the undamaged side's, 0; just inside, R tan(phi0).
  const WheelProfile chord(kPaperRadius, test::ChordFlat(kPaperFlatLength), 10);
  double radius, slope;
  chord.Evaluate(ProfileKind::kExact, PaperHalfAngle(), &radius, &slope);
  EXPECT_EQ(slope, 0.0);
  chord.Evaluate(ProfileKind::kExact, PaperHalfAngle() * (1.0 - 1e-12), &radius, &slope);
  EXPECT_NEAR(slope, kPaperRadius * std::tan(PaperHalfAngle()), 1e-12);
}

TEST(WheelProfileTest, HaversineDepthAtCentreAndContinuousAtEnds) {
  // Worn flat of the same depth as the paper's chord, with d ~ L^2/16R: L ~ 0.1415 m.
  const double depth = WheelProfile::ChordDepth(kPaperRadius, kPaperFlatLength);
  const double length = std::sqrt(16.0 * kPaperRadius * depth);
  const WheelProfile profile(kPaperRadius, test::HaversineFlat(length, depth), kPaperHarmonics);
  EXPECT_NEAR(profile.ExactRadius(0.0), kPaperRadius - depth, kRoundingTolerance);
  EXPECT_EQ(profile.exact_depth(), depth);
  // Half-way down the side: s = L/4 gives R - d/2.
  const double quarter = 0.25 * length / kPaperRadius;
  EXPECT_NEAR(profile.ExactRadius(quarter), kPaperRadius - 0.5 * depth, kRoundingTolerance);
  // Ends at s = +-L/2: r -> R with zero slope (the deviation ~ d (pi ds / L)^2 nearby).
  const double half_angle = 0.5 * length / kPaperRadius;
  const double inset = 1e-7;  // rad
  const double expected_gap =
      depth * std::pow(std::numbers::pi * inset * kPaperRadius / length, 2);  // ~1e-15
  for (double side : {-1.0, 1.0}) {
    EXPECT_NEAR(profile.ExactRadius(side * (half_angle - inset)), kPaperRadius,
                expected_gap + kRoundingTolerance);
    EXPECT_EQ(profile.ExactRadius(side * (half_angle + inset)), kPaperRadius);
    double radius, slope;
    profile.Evaluate(ProfileKind::kExact, side * (half_angle - inset), &radius, &slope);
    // Slope (d/2) w sin(w theta), w = 2 pi R / L, vanishes linearly: (d/2) w^2 inset at
    // the inset (6e-8 m/rad); 1e-6 relative covers sin x ~ x and rounding of w theta near pi.
    const double frequency = 2.0 * std::numbers::pi * kPaperRadius / length;
    const double expected_slope = side * 0.5 * depth * frequency * frequency * inset;
    EXPECT_NEAR(slope, expected_slope, 1e-6 * std::abs(expected_slope));
  }
  // Mean: the cosine part integrates to zero over its period, so a_0 = R - d L / (4 pi R).
  EXPECT_NEAR(profile.cosine_coefficients()(0),
              kPaperRadius - depth * length / (4.0 * std::numbers::pi * kPaperRadius), 1e-14);
  // A smooth (C1) dip needs few harmonics: NH = 201 is far more accurate than for the chord.
  const WheelProfile chord(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
  EXPECT_LT(profile.ReconstructionMaxError(), 0.1 * chord.ReconstructionMaxError());
}

TEST(WheelProfileTest, PaperCaseBuildTime) {
  // Budget from the spec: building the NH = 201 profile must stay below ~50 ms (optimised
  // build; not asserted under sanitizers or without NDEBUG). Best of 3 to reduce noise.
  [[maybe_unused]] constexpr double kBuildBudgetMs = 50.0;
  double best_ms = 1e9;
  for (int run = 0; run < 3; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const WheelProfile profile(kPaperRadius, test::ChordFlat(kPaperFlatLength), kPaperHarmonics);
    const auto stop = std::chrono::steady_clock::now();
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(stop - start).count());
    EXPECT_GT(profile.ReconstructionMaxError(), 0.0);
  }
  std::printf("[ paper case NH = 201 ] WheelProfile build time %.2f ms\n", best_ms);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_LT(best_ms, kBuildBudgetMs);
#endif
}

// Expects `build` to throw InputError from the case file at `key`, with `phrase` in it.
void ExpectInputError(const std::function<void()>& build, const std::string& key,
                      const std::string& phrase) {
  try {
    build();
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "case");
    EXPECT_EQ(error.where(), key) << error.what();
    EXPECT_NE(std::string(error.what()).find(phrase), std::string::npos) << error.what();
  }
}

TEST(WheelProfileTest, BadInputsThrowInputErrorNamingTheKey) {
  const double r = kPaperRadius;
  // Chord longer than a quarter of the circumference (limit 2 R sin(pi/4) = 0.7 m).
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(0.8), 201); }, "wheel.defect.length",
                   "impossible flat");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(1.2), 201); }, "wheel.defect.length",
                   "flat length 1.2 m exceeds the wheel diameter 0.99 m");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(-0.1), 201); }, "wheel.defect.length",
                   "positive");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(0.0), 201); }, "wheel.defect.length",
                   "positive");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(NAN), 201); }, "wheel.defect.length",
                   "positive");
  // Just inside the limit is fine.
  EXPECT_NO_THROW(WheelProfile(r, test::ChordFlat(0.69), 201));
  // Haversine: length below pi R / 2 = 0.778 m, 0 < depth < R/10.
  ExpectInputError([&] { WheelProfile(r, test::HaversineFlat(0.8, 1e-3), 201); },
                   "wheel.defect.length", "impossible flat");
  ExpectInputError([&] { WheelProfile(r, test::HaversineFlat(-0.1, 1e-3), 201); },
                   "wheel.defect.length", "positive");
  ExpectInputError([&] { WheelProfile(r, test::HaversineFlat(0.1, 0.0), 201); },
                   "wheel.defect.depth", "positive");
  ExpectInputError([&] { WheelProfile(r, test::HaversineFlat(0.1, 0.06), 201); },
                   "wheel.defect.depth", "R/10");
  // Tables.
  ExpectInputError(
      [&] {
        WheelProfile(r, test::DefectTable({0.1, 0.0, 0.2}, {0, -1e-3, 0}), 50);
      },
      "wheel.defect.table_angle", "strictly increasing");
  ExpectInputError(
      [&] {
        WheelProfile(r, test::DefectTable({0.0, 0.1, 0.1}, {0, -1e-3, 0}), 50);
      },
      "wheel.defect.table_angle", "strictly increasing");
  ExpectInputError([&] { WheelProfile(r, test::DefectTable({0.0}, {0.0}), 50); },
                   "wheel.defect.table_angle", "at least 2");
  ExpectInputError(
      [&] {
        WheelProfile(r, test::DefectTable({-0.1, 0.0, std::numbers::pi}, {0, -1e-3, 0}), 50);
      },
      "wheel.defect.table_angle", "outside [-pi, pi)");
  ExpectInputError(
      [&] {
        WheelProfile(r, test::DefectTable({-0.1, 0.0, 0.1}, {0, -1e-3}), 50);
      },
      "wheel.defect.table_deviation", "has 2 values");
  ExpectInputError(
      [&] {
        WheelProfile(r, test::DefectTable({-0.1, 0.0, 0.1}, {0, -0.05, 0}), 50);
      },
      "wheel.defect.table_deviation", "R/10");
  // Radius and harmonics.
  ExpectInputError([&] { WheelProfile(0.0, test::ChordFlat(0.1), 201); }, "wheel.radius",
                   "positive");
  ExpectInputError([&] { WheelProfile(-0.5, test::ChordFlat(0.1), 201); }, "wheel.radius",
                   "positive");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(0.1), 0); }, "wheel.harmonics", "1..5000");
  ExpectInputError([&] { WheelProfile(r, test::ChordFlat(0.1), 5001); }, "wheel.harmonics",
                   "1..5000");
  ExpectInputError([&] { WheelProfile::ChordDepth(r, 1.0); }, "wheel.defect.length", "diameter");
}

}  // namespace
}  // namespace wt
