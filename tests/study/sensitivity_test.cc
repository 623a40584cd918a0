#include "study/sensitivity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/given_data.h"
#include "study/sampling.h"

namespace wt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

// The model's output at each of the design's points (d coordinates each).
std::vector<double> Evaluate(const std::vector<double>& points, int d,
                             const std::function<double(const double*)>& model) {
  std::vector<double> outputs(points.size() / d);
  for (size_t k = 0; k < outputs.size(); ++k) outputs[k] = model(points.data() + k * d);
  return outputs;
}

SobolIndexOptions NoBootstrap() {
  SobolIndexOptions options;
  options.bootstrap = 0;
  return options;
}

// Ishigami and Homma 1990 with a = 7, b = 0.1, x_i uniform on [-pi, pi]; its partial
// variances by direct integration of the ANOVA terms.
struct Ishigami {
  static constexpr double a = 7.0, b = 0.1;
  static double Model(const double* u) {
    const double x1 = -kPi + 2 * kPi * u[0], x2 = -kPi + 2 * kPi * u[1];
    const double x3 = -kPi + 2 * kPi * u[2];
    return std::sin(x1) + a * std::pow(std::sin(x2), 2) + b * std::pow(x3, 4) * std::sin(x1);
  }
  static double Variance() {
    return a * a / 8 + b * std::pow(kPi, 4) / 5 + b * b * std::pow(kPi, 8) / 18 + 0.5;
  }
  static double V1() { return 0.5 * std::pow(1 + b * std::pow(kPi, 4) / 5, 2); }
  static double V2() { return a * a / 8; }
  static double V13() { return b * b * std::pow(kPi, 8) * (1.0 / 18 - 1.0 / 50); }
  static std::vector<double> First() { return {V1() / Variance(), V2() / Variance(), 0.0}; }
  static std::vector<double> Total() {
    return {(V1() + V13()) / Variance(), V2() / Variance(), V13() / Variance()};
  }
};

// The documented sample size: n = 2^13 base rows (8192 * 5 = 40960 model runs). Measured
// over seeds 1..20: max |error| 0.0042 (first order), 0.0012 (total); at 2^12 it is 0.017, too
// close.
constexpr int kIshigamiBaseRows = 1 << 13;
// The accuracy asked of the estimator at the documented sample size.
constexpr double kIshigamiTolerance = 0.02;
// Relative error of the variance of the 2n outputs at A and B: measured <= 5e-4 (seeds 1..3).
constexpr double kIshigamiVarianceTolerance = 2e-3;
// Widest 95 % bootstrap interval at the documented size: measured 0.061; an estimator whose
// resamples scatter more than this has lost the design's precision.
constexpr double kIshigamiIntervalWidth = 0.1;

std::vector<double> IshigamiOutputs(uint64_t seed) {
  return Evaluate(SaltelliPoints(kIshigamiBaseRows, 3, seed), 3, Ishigami::Model);
}

TEST(SaltelliDesign, BlocksOfAThenBThenAWithOneColumnOfB) {
  const int n = 16, d = 3;
  const std::vector<double> base = ScrambledSobol(n, 2 * d, 11);
  const std::vector<double> points = SaltelliPoints(n, d, 11);
  ASSERT_EQ(points.size(), static_cast<size_t>(n * (d + 2) * d));
  for (int j = 0; j < n; ++j) {
    const double* a = &base[j * 2 * d];
    const double* b = a + d;
    for (int k = 0; k < d + 2; ++k) {
      for (int c = 0; c < d; ++c) {
        const double expected = k == 0 ? a[c] : k == 1 ? b[c] : (c == k - 2 ? b[c] : a[c]);
        EXPECT_EQ(points[(j * (d + 2) + k) * d + c], expected) << j << ", " << k << ", " << c;
      }
    }
  }
}

TEST(SaltelliDesign, BadSizesThrow) {
  EXPECT_THROW(SaltelliPoints(0, 2, 1), std::invalid_argument);
  EXPECT_THROW(SaltelliPoints(8, 0, 1), std::invalid_argument);
  EXPECT_THROW(SaltelliPoints(8, 1834, 1), std::invalid_argument);  // 2d > 3667 (Boost)
}

TEST(IshigamiSobolIndices, WithinTheToleranceOfTheClosedFormAtTheDocumentedSampleSize) {
  const std::vector<double> first = Ishigami::First(), total = Ishigami::Total();
  for (const uint64_t seed : {1, 2, 3}) {
    const SobolIndices indices = EstimateSobolIndices(IshigamiOutputs(seed), 3, NoBootstrap());
    EXPECT_EQ(indices.rows_used, kIshigamiBaseRows);
    EXPECT_EQ(indices.rows_dropped, 0);
    EXPECT_NEAR(indices.variance, Ishigami::Variance(),
                kIshigamiVarianceTolerance * Ishigami::Variance());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(indices.first[i], first[i], kIshigamiTolerance) << "S" << i + 1 << ", " << seed;
      EXPECT_NEAR(indices.total[i], total[i], kIshigamiTolerance) << "ST" << i + 1 << ", " << seed;
      EXPECT_TRUE(std::isnan(indices.first_low[i]) && std::isnan(indices.total_high[i]));
    }
  }
}

TEST(IshigamiSobolIndices, BootstrapIntervalsContainTheClosedForm) {
  const std::vector<double> first = Ishigami::First(), total = Ishigami::Total();
  SobolIndexOptions options;  // 1000 resamples, 95 %
  for (const uint64_t seed : {1, 2, 3}) {
    options.seed = seed;
    const SobolIndices indices = EstimateSobolIndices(IshigamiOutputs(seed), 3, options);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(indices.first_low[i], first[i]) << "S" << i + 1 << ", seed " << seed;
      EXPECT_GE(indices.first_high[i], first[i]) << "S" << i + 1 << ", seed " << seed;
      EXPECT_LE(indices.total_low[i], total[i]) << "ST" << i + 1 << ", seed " << seed;
      EXPECT_GE(indices.total_high[i], total[i]) << "ST" << i + 1 << ", seed " << seed;
      // The interval brackets the estimate and is narrow.
      EXPECT_LE(indices.first_low[i], indices.first[i]);
      EXPECT_GE(indices.first_high[i], indices.first[i]);
      EXPECT_LE(indices.total_low[i], indices.total[i]);
      EXPECT_GE(indices.total_high[i], indices.total[i]);
      EXPECT_LT(indices.first_high[i] - indices.first_low[i], kIshigamiIntervalWidth);
      EXPECT_LT(indices.total_high[i] - indices.total_low[i], kIshigamiIntervalWidth);
    }
  }
}

// Y = sum a_i X_i, X_i uniform: V_i = a_i^2 / 12 and no interactions, so S_i = ST_i =
// a_i^2 / sum a_j^2. A parameter with a_i = 0 leaves every output unchanged, bit for bit.
TEST(SobolIndexEstimator, LinearModelHasTheSquaredCoefficientShares) {
  const std::vector<double> a = {1.0, 2.0, 3.0, 0.0};
  const int d = 4, n = 1 << 10;
  const auto model = [&a](const double* x) {
    return a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + a[3] * x[3];
  };
  const SobolIndices indices =
      EstimateSobolIndices(Evaluate(SaltelliPoints(n, d, 4), d, model), d, NoBootstrap());
  // Measured max error at n = 2^10 over seeds 1..8: 1.3e-3. The bootstrap (iid) standard
  // error at this n is about 0.03, so an estimate without the design's precision would fail.
  constexpr double kLinearTolerance = 5e-3;
  const double sum_squares = 14.0;
  for (int i = 0; i < d; ++i) {
    EXPECT_NEAR(indices.first[i], a[i] * a[i] / sum_squares, kLinearTolerance) << i;
    EXPECT_NEAR(indices.total[i], a[i] * a[i] / sum_squares, kLinearTolerance) << i;
  }
  EXPECT_EQ(indices.first[3], 0.0);
  EXPECT_EQ(indices.total[3], 0.0);
}

// Two base rows of d = 1, computed by hand: f_A = (1, 3), f_B = (2, 0), f_AB = (4, 1).
// mu = 1.5, V = mean of the squared deviations of {1, 3, 2, 0} = 1.25;
// S = mean((f_B - mu)(f_AB - f_A)) / V = ((0.5)(3) + (-1.5)(-2)) / 2 / 1.25 = 1.8
// (without the centring it would be 2.4); ST = mean((f_A - f_AB)^2) / (2 V) = 6.5 / 2.5 = 2.6.
TEST(SobolIndexEstimator, HandComputedTwoRows) {
  const SobolIndices indices = EstimateSobolIndices({1, 2, 4, 3, 0, 1}, 1, NoBootstrap());
  constexpr double kRoundOff = 1e-14;
  EXPECT_NEAR(indices.variance, 1.25, kRoundOff);
  EXPECT_NEAR(indices.first[0], 1.8, kRoundOff);
  EXPECT_NEAR(indices.total[0], 2.6, kRoundOff);
}

// Sobol indices are those of Y - c for any c; so are the estimates, up to round-off.
TEST(SobolIndexEstimator, IndependentOfAShiftOfTheOutput) {
  const int d = 3, n = 512;
  std::vector<double> outputs = Evaluate(SaltelliPoints(n, d, 6), d, Ishigami::Model);
  SobolIndexOptions options;
  options.bootstrap = 100;
  const SobolIndices plain = EstimateSobolIndices(outputs, d, options);
  for (double& value : outputs) value += 1000.0;
  const SobolIndices shifted = EstimateSobolIndices(outputs, d, options);
  // Outputs near 1000 keep about 13 digits of outputs of size 10.
  constexpr double kShiftRoundOff = 1e-9;
  EXPECT_NEAR(shifted.variance, plain.variance, kShiftRoundOff * plain.variance);
  for (int i = 0; i < d; ++i) {
    EXPECT_NEAR(shifted.first[i], plain.first[i], kShiftRoundOff) << i;
    EXPECT_NEAR(shifted.total[i], plain.total[i], kShiftRoundOff) << i;
    EXPECT_NEAR(shifted.first_low[i], plain.first_low[i], kShiftRoundOff) << i;
    EXPECT_NEAR(shifted.total_high[i], plain.total_high[i], kShiftRoundOff) << i;
  }
}

TEST(SobolIndexEstimator, DropsExactlyTheRowsWithAFailedOutput) {
  const int d = 3, n = 256, block = d + 2;
  std::vector<double> outputs = Evaluate(SaltelliPoints(n, d, 8), d, Ishigami::Model);
  std::vector<double> kept;
  const std::vector<int> failed_rows = {3, 50, 51, 200, 255};
  outputs[3 * block + 0] = kNaN;   // f_A
  outputs[50 * block + 1] = kNaN;  // f_B
  outputs[51 * block + 4] = kNaN;  // f_AB^(3)
  outputs[200 * block + 2] = kNaN;
  outputs[200 * block + 3] = std::numeric_limits<double>::infinity();
  outputs[255 * block + 1] = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    if (std::find(failed_rows.begin(), failed_rows.end(), j) != failed_rows.end()) continue;
    kept.insert(kept.end(), outputs.begin() + j * block, outputs.begin() + (j + 1) * block);
  }
  SobolIndexOptions options;
  options.bootstrap = 200;
  const SobolIndices with_failures = EstimateSobolIndices(outputs, d, options);
  const SobolIndices without = EstimateSobolIndices(kept, d, options);
  EXPECT_EQ(with_failures.rows_dropped, 5);
  EXPECT_EQ(with_failures.rows_used, n - 5);
  EXPECT_EQ(without.rows_dropped, 0);
  // The same rows in the same order: the same numbers, bit for bit.
  EXPECT_EQ(with_failures.variance, without.variance);
  EXPECT_EQ(with_failures.first, without.first);
  EXPECT_EQ(with_failures.total, without.total);
  EXPECT_EQ(with_failures.first_low, without.first_low);
  EXPECT_EQ(with_failures.total_high, without.total_high);
}

TEST(SobolIndexEstimator, BadInputsThrow) {
  const SobolIndexOptions options = NoBootstrap();
  EXPECT_THROW(EstimateSobolIndices({1, 2, 3, 4}, 1, options), std::invalid_argument);  // 4 % 3
  EXPECT_THROW(EstimateSobolIndices({1, 2, 3}, 0, options), std::invalid_argument);
  EXPECT_THROW(EstimateSobolIndices({1, 2, 3}, 1, options), std::invalid_argument);  // 1 row
  EXPECT_THROW(EstimateSobolIndices({}, 1, options), std::invalid_argument);
  EXPECT_THROW(EstimateSobolIndices({1, 2, 3, kNaN, 0, 1}, 1, options),  // 1 usable row
               std::invalid_argument);
  EXPECT_THROW(EstimateSobolIndices({5, 5, 5, 5, 5, 5}, 1, options),  // constant
               std::invalid_argument);
  const std::vector<double> fine = {1, 2, 4, 3, 0, 1};
  for (const auto& [bootstrap, confidence] : std::vector<std::pair<int, double>>{
           {-1, 0.95}, {100, 0.0}, {100, 1.0}, {100, -0.5}, {100, kNaN}}) {
    SobolIndexOptions bad;
    bad.bootstrap = bootstrap;
    bad.confidence = confidence;
    std::string error;
    EXPECT_FALSE(bad.IsValid(&error)) << bootstrap << ", " << confidence;
    EXPECT_FALSE(error.empty());
    EXPECT_THROW(EstimateSobolIndices(fine, 1, bad), std::invalid_argument);
  }
  std::string error;
  EXPECT_TRUE(SobolIndexOptions().IsValid(&error));
  EXPECT_NO_THROW(EstimateSobolIndices(fine, 1, options));
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

// The first-order indices from given data (study/given_data.h) on a Latin hypercube of the
// Ishigami function: the binning estimator carries a resolution error of a few thousandths at
// 2^13 rows and 50 classes (sin x1 over a class of width 2 pi / 50), and its sampling error is
// about 0.01, so 0.03 holds with margin; 0.02 is the Saltelli estimator's target above.
constexpr double kGivenDataTolerance = 0.03;

double Ishigami(double x1, double x2, double x3) {
  constexpr double a = 7.0, b = 0.1;
  return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
}

TEST(SobolGivenData, IshigamiFirstOrderFromALatinHypercube) {
  constexpr int n = 1 << 13;
  const std::vector<double> unit = LatinHypercube(n, 3, 5);
  std::vector<double> x(unit.size()), y(n);
  for (size_t k = 0; k < unit.size(); ++k) x[k] = M_PI * (2.0 * unit[k] - 1.0);
  for (int r = 0; r < n; ++r) y[r] = Ishigami(x[3 * r], x[3 * r + 1], x[3 * r + 2]);
  SobolIndexOptions options;
  options.bootstrap = 200;
  const GivenDataIndices s = EstimateFirstOrderFromGivenData(x, 3, y, 0, options);
  EXPECT_EQ(s.bins, 50);  // sqrt(n) = 91, capped
  const double pi4 = std::pow(M_PI, 4), pi8 = pi4 * pi4;
  const double v = 49.0 / 8 + 0.1 * pi4 / 5 + 0.01 * pi8 / 18 + 0.5;
  const double expected[3] = {0.5 * std::pow(1 + 0.1 * pi4 / 5, 2) / v, 49.0 / 8 / v, 0.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.first[i], expected[i], kGivenDataTolerance) << "x" << i + 1;
    // The bias-shifted percentile interval holds the estimate and lies within the tolerance of
    // the analytic index.
    EXPECT_LE(s.first_low[i], s.first[i]) << "x" << i + 1;
    EXPECT_GE(s.first_high[i], s.first[i]) << "x" << i + 1;
    EXPECT_GT(s.first_high[i], expected[i] - kGivenDataTolerance) << "x" << i + 1;
    EXPECT_LT(s.first_low[i], expected[i] + kGivenDataTolerance) << "x" << i + 1;
    EXPECT_LT(s.first_high[i] - s.first_low[i], 0.1) << "x" << i + 1;
  }
}

// A linear function's class means miss only its variation within a class (1/64 of the range at
// 64 classes, 1/4096 of the variance) and the Latin hypercube's sampling error is below 0.01.
constexpr double kLinearGivenDataTolerance = 0.02;

TEST(SobolGivenData, LinearModelAndFailedRows) {
  // Y = x1 + 2 x2 + 3 x3 on the unit cube: S_i = a_i^2 / 14.
  constexpr int n = 4096;
  const std::vector<double> x = LatinHypercube(n, 3, 9);
  std::vector<double> y(n);
  for (int r = 0; r < n; ++r) y[r] = x[3 * r] + 2 * x[3 * r + 1] + 3 * x[3 * r + 2];
  y[7] = NAN;
  SobolIndexOptions options;
  options.bootstrap = 0;
  const GivenDataIndices s = EstimateFirstOrderFromGivenData(x, 3, y, 0, options);
  EXPECT_EQ(s.rows_dropped, 1);
  EXPECT_EQ(s.rows_used, n - 1);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(s.first[i], (i + 1) * (i + 1) / 14.0, kLinearGivenDataTolerance);
  EXPECT_TRUE(std::isnan(s.first_low[0]));
  EXPECT_THROW(EstimateFirstOrderFromGivenData(x, 3, std::vector<double>(n, 1.0), 0, options),
               std::invalid_argument);
  EXPECT_THROW(EstimateFirstOrderFromGivenData(x, 2, y, 0, options), std::invalid_argument);
}

}  // namespace
}  // namespace wt
