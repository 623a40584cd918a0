#include "wheel/rail_irregularity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "base/errors.h"

namespace wt {
namespace {

IrregularityParams Harmonic(double amplitude, double wavelength, double phase) {
  IrregularityParams params;
  params.type = IrregularityType::kHarmonic;
  params.amplitude = amplitude;
  params.wavelength = wavelength;
  params.phase = phase;
  return params;
}

IrregularityParams Table(std::vector<double> x, std::vector<double> dz) {
  IrregularityParams params;
  params.type = IrregularityType::kTable;
  params.table_x = std::move(x);
  params.table_dz = std::move(dz);
  return params;
}

TEST(RailIrregularityTest, NoneIsAStraightRail) {
  const RailIrregularity rail{IrregularityParams{}};
  EXPECT_TRUE(rail.is_none());
  for (double x : {-3.0, 0.0, 8.1}) {
    const IrregularitySample sample = rail.Evaluate(x);
    EXPECT_EQ(sample.height, 0.0);
    EXPECT_EQ(sample.slope, 0.0);
    EXPECT_EQ(sample.curvature, 0.0);
    EXPECT_EQ(rail.InverseRadius(x), 0.0);
  }
}

TEST(RailIrregularityTest, HarmonicMatchesAnalyticAndFiniteDifferenceDerivatives) {
  constexpr double kAmplitude = 0.5e-3, kWavelength = 1.2, kPhase = 0.3;  // m, m, rad
  const double wavenumber = 2.0 * std::numbers::pi / kWavelength;
  // Analytic values: only rounding of ~1e-3 sized products.
  constexpr double kRoundingTolerance = 1e-17;
  // Central differences with step h: truncation h^2/6 * A k^3 (slope) and h^2/12 * A k^4
  // (curvature); rounding 2 eps A / h and 4 eps A / h^2.
  constexpr double kStep = 1e-4;  // m
  const double slope_tolerance = kStep * kStep / 6.0 * kAmplitude * std::pow(wavenumber, 3) +
                                 2.0 * 2.2e-16 * kAmplitude / kStep;
  const double curvature_tolerance = kStep * kStep / 12.0 * kAmplitude * std::pow(wavenumber, 4) +
                                     4.0 * 2.2e-16 * kAmplitude / (kStep * kStep);
  const RailIrregularity rail(Harmonic(kAmplitude, kWavelength, kPhase));
  EXPECT_FALSE(rail.is_none());
  for (double x : {-2.0, 0.0, 0.17, 0.9, 5.3}) {
    const IrregularitySample sample = rail.Evaluate(x);
    const double phase = wavenumber * x + kPhase;
    EXPECT_NEAR(sample.height, kAmplitude * std::sin(phase), kRoundingTolerance);
    EXPECT_NEAR(sample.slope, kAmplitude * wavenumber * std::cos(phase), kRoundingTolerance);
    EXPECT_NEAR(sample.curvature, -kAmplitude * wavenumber * wavenumber * std::sin(phase),
                kRoundingTolerance);
    const double above = rail.Evaluate(x + kStep).height, below = rail.Evaluate(x - kStep).height;
    EXPECT_NEAR(sample.slope, (above - below) / (2.0 * kStep), slope_tolerance);
    EXPECT_NEAR(sample.curvature, (above - 2.0 * sample.height + below) / (kStep * kStep),
                curvature_tolerance);
  }
}

TEST(RailIrregularityTest, InverseRadiusIsPositiveOnACrest) {
  constexpr double kAmplitude = 1e-3, kWavelength = 2.0;  // m
  const double wavenumber = 2.0 * std::numbers::pi / kWavelength;
  const RailIrregularity rail(Harmonic(kAmplitude, kWavelength, 0.0));
  // Crest at x = lambda/4 (dz = +A, dz' = 0): 1/R_R = A k^2 exactly; trough: -A k^2.
  constexpr double kRoundingTolerance = 1e-15;  // 1/m, rounding of A k^2 ~ 1e-2
  EXPECT_NEAR(rail.InverseRadius(0.25 * kWavelength), kAmplitude * wavenumber * wavenumber,
              kRoundingTolerance);
  EXPECT_NEAR(rail.InverseRadius(0.75 * kWavelength), -kAmplitude * wavenumber * wavenumber,
              kRoundingTolerance);
  // Elsewhere: -dz'' / (1 + dz'^2)^(3/2), eq. (8).
  const double x = 0.1;
  const double slope = kAmplitude * wavenumber * std::cos(wavenumber * x);
  const double second = -kAmplitude * wavenumber * wavenumber * std::sin(wavenumber * x);
  EXPECT_NEAR(rail.InverseRadius(x), -second / std::pow(1.0 + slope * slope, 1.5),
              kRoundingTolerance);
  EXPECT_GT(rail.InverseRadius(x), 0.0);  // rising flank of the crest, still convex
  // A table bump is a crest at its top.
  const RailIrregularity bump(Table({0.0, 1.0, 2.0, 3.0, 4.0}, {0.0, 0.0, 1e-3, 0.0, 0.0}));
  EXPECT_GT(bump.InverseRadius(2.0), 0.0);
}

TEST(RailIrregularityTest, SplinePassesThroughTheTablePoints) {
  const std::vector<double> x = {-1.0, -0.4, 0.0, 0.25, 1.1, 1.5, 3.0};
  const std::vector<double> dz = {0.0, 2e-4, -1e-4, 3e-4, 0.0, -2e-4, 1e-4};
  const RailIrregularity rail(Table(x, dz));
  constexpr double kRoundingTolerance = 1e-19;  // m: rounding of ~1e-4 m values
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(rail.Evaluate(x[i]).height, dz[i], kRoundingTolerance) << "x = " << x[i];
  }
  // Natural end conditions: zero curvature at both ends.
  EXPECT_NEAR(rail.Evaluate(x.front()).curvature, 0.0, 1e-15);
  EXPECT_NEAR(rail.Evaluate(x.back()).curvature, 0.0, 1e-15);
  // C2 at an interior knot: curvature from both sides agrees (continuity of the moments).
  EXPECT_NEAR(rail.Evaluate(0.25 - 1e-12).curvature, rail.Evaluate(0.25 + 1e-12).curvature, 1e-12);
}

TEST(RailIrregularityTest, SplineReproducesAStraightLineExactly) {
  // Linear data: the natural spline is the line itself (all moments 0).
  constexpr double kOffset = 2e-4, kGradient = -1.5e-4;  // m, -
  std::vector<double> x = {0.0, 0.3, 0.35, 1.0, 2.2, 4.0}, dz;
  for (double xi : x) dz.push_back(kOffset + kGradient * xi);
  const RailIrregularity rail(Table(x, dz));
  constexpr double kRoundingTolerance = 1e-18;  // m and - : rounding of ~1e-4 values
  for (double xi = 0.0; xi <= 4.0; xi += 0.0371) {
    const IrregularitySample sample = rail.Evaluate(xi);
    EXPECT_NEAR(sample.height, kOffset + kGradient * xi, kRoundingTolerance);
    EXPECT_NEAR(sample.slope, kGradient, 1e-15);      // divided differences of ~1e-4 / 0.05
    EXPECT_NEAR(sample.curvature, 0.0, 1e-13);        // moments solve to rounding
    EXPECT_NEAR(rail.InverseRadius(xi), 0.0, 1e-13);  // straight rail
  }
}

TEST(RailIrregularityTest, SplineOfACubicIsExactUpToTheDecayingEndError) {
  // For f = c x^3 the true moments f''(x_i) satisfy every interior spline equation, so the
  // moment error e_i = M_i - f''(x_i) solves e_{i-1} + 4 e_i + e_{i+1} = 0 (uniform h) with
  // e_0 = -f''(x_0), e_N = -f''(x_N): |e_i| <= E (|l|^i + |l|^(N-i)) / (1 - |l|^N), l = 2 - sqrt 3.
  // On a segment the spline minus f is (h^2/6)[((1-t)^3-(1-t)) e_i + (t^3-t) e_i+1], so
  // |s - f| <= h^2/8 max|e|, |s' - f'| <= h/3 max|e|, |s'' - f''| <= max|e|.
  constexpr double kScale = 1e-3;  // m, f = kScale x^3 on [-1, 1]
  constexpr int kSegments = 40;
  const double h = 2.0 / kSegments;
  std::vector<double> x, dz;
  for (int i = 0; i <= kSegments; ++i) {
    x.push_back(-1.0 + i * h);
    dz.push_back(kScale * std::pow(x.back(), 3));
  }
  const RailIrregularity rail(Table(x, dz));
  const double end_error = 6.0 * kScale;  // |f''(+-1)|
  const double decay = 2.0 - std::sqrt(3.0);
  auto moment_error_bound = [&](int i) {
    return end_error * (std::pow(decay, i) + std::pow(decay, kSegments - i)) /
           (1.0 - std::pow(decay, kSegments));
  };
  constexpr double kRounding = 1e-15;  // spline arithmetic on ~1e-3 values / h^2
  for (int i = 0; i < kSegments; ++i) {
    const double bound = std::max(moment_error_bound(i), moment_error_bound(i + 1));
    for (double t : {0.0, 0.3, 0.5, 0.8}) {
      const double xi = x[i] + t * h;
      const IrregularitySample sample = rail.Evaluate(xi);
      EXPECT_LE(std::abs(sample.height - kScale * std::pow(xi, 3)),
                h * h / 8.0 * bound + kRounding);
      EXPECT_LE(std::abs(sample.slope - 3.0 * kScale * xi * xi), h / 3.0 * bound + kRounding);
      EXPECT_LE(std::abs(sample.curvature - 6.0 * kScale * xi), bound + 1e-12);
    }
  }
  // In the middle the end error has decayed by (2 - sqrt 3)^20 ~ 4e-12: the cubic is exact.
  EXPECT_NEAR(rail.Evaluate(0.013).height, kScale * std::pow(0.013, 3), 1e-17);
}

TEST(RailIrregularityTest, SplineOfASineConvergesAtFourthOrder) {
  // sin on [0, pi] has f'' = 0 at both ends, so the natural end conditions are exact and the
  // spline error is O(h^4): halving h divides the max error by ~16 (allow 12..20).
  auto max_error = [](int segments) {
    std::vector<double> x, dz;
    for (int i = 0; i <= segments; ++i) {
      x.push_back(std::numbers::pi * i / segments);
      dz.push_back(1e-3 * std::sin(x.back()));
    }
    const RailIrregularity rail(Table(x, dz));
    double worst = 0.0;
    for (int j = 0; j <= 2000; ++j) {
      const double xj = std::numbers::pi * j / 2000.0;
      worst = std::max(worst, std::abs(rail.Evaluate(xj).height - 1e-3 * std::sin(xj)));
    }
    return worst;
  };
  const double coarse = max_error(16), fine = max_error(32);
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(coarse / fine, 20.0);
  // And the level: below the clamped-spline bound 5/384 h^4 max|f''''| (Hall and Meyer, 1976),
  // which a spline with exact end moments also meets (0.2 of it measured).
  const double h = std::numbers::pi / 32.0;
  EXPECT_LT(fine, 5.0 / 384.0 * std::pow(h, 4) * 1e-3);
}

TEST(RailIrregularityTest, OutsideTheTableTheEndValueIsHeld) {
  const RailIrregularity rail(Table({1.0, 2.0, 3.0}, {1e-4, -2e-4, 3e-4}));
  for (double x : {-5.0, 0.999}) {
    const IrregularitySample sample = rail.Evaluate(x);
    EXPECT_EQ(sample.height, 1e-4);
    EXPECT_EQ(sample.slope, 0.0);
    EXPECT_EQ(sample.curvature, 0.0);
  }
  for (double x : {3.001, 40.0}) {
    const IrregularitySample sample = rail.Evaluate(x);
    EXPECT_EQ(sample.height, 3e-4);
    EXPECT_EQ(sample.slope, 0.0);
    EXPECT_EQ(sample.curvature, 0.0);
    EXPECT_EQ(rail.InverseRadius(x), 0.0);
  }
}

void ExpectInputError(const std::function<void()>& build, const std::string& key) {
  try {
    build();
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "case");
    EXPECT_EQ(error.where(), key) << error.what();
  }
}

TEST(RailIrregularityTest, BadInputsThrowInputErrorNamingTheKey) {
  ExpectInputError([] { RailIrregularity(Harmonic(1e-3, 0.0, 0.0)); }, "irregularity.wavelength");
  ExpectInputError([] { RailIrregularity(Harmonic(1e-3, -1.0, 0.0)); }, "irregularity.wavelength");
  ExpectInputError([] { RailIrregularity(Harmonic(NAN, 1.0, 0.0)); }, "irregularity.amplitude");
  ExpectInputError([] { RailIrregularity(Harmonic(1e-3, 1.0, INFINITY)); }, "irregularity.phase");
  ExpectInputError([] { RailIrregularity(Table({0.0, 1.0}, {0.0, 0.0})); }, "irregularity.table_x");
  ExpectInputError(
      [] {
        RailIrregularity(Table({0.0, 2.0, 1.0}, {0.0, 0.0, 0.0}));
      },
      "irregularity.table_x");
  ExpectInputError(
      [] {
        RailIrregularity(Table({0.0, 1.0, 1.0}, {0.0, 0.0, 0.0}));
      },
      "irregularity.table_x");
  ExpectInputError(
      [] {
        RailIrregularity(Table({0.0, 1.0, 2.0}, {0.0, 0.0}));
      },
      "irregularity.table_dz");
  ExpectInputError(
      [] {
        RailIrregularity(Table({0.0, 1.0, 2.0}, {0.0, NAN, 0.0}));
      },
      "irregularity.table_dz");
}

}  // namespace
}  // namespace wt
