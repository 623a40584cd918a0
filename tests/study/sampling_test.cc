#include "study/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace wt {
namespace {

// Boost's default Joe-Kuo table (boost/random/detail/sobol_table.hpp).
constexpr int kBoostSobolMaxDimension = 3667;

// Which stratum of width 1/cells the value falls in.
int Cell(double value, int cells) { return static_cast<int>(std::floor(value * cells)); }

// True if column `column` of the n x d design has exactly one value in each of its n strata:
// its sorted stratum numbers are 0, 1, ..., n - 1.
bool OneValuePerStratum(const std::vector<double>& points, int n, int d, int column) {
  std::vector<int> cells;
  for (int k = 0; k < n; ++k) cells.push_back(Cell(points[k * d + column], n));
  std::sort(cells.begin(), cells.end());
  for (int k = 0; k < n; ++k) {
    if (cells[k] != k) return false;
  }
  return true;
}

bool AllInsideOpenUnitInterval(const std::vector<double>& points) {
  for (const double value : points) {
    if (!(value > 0.0 && value < 1.0)) return false;
  }
  return true;
}

TEST(SamplingLatinHypercube, EachColumnHasOneValueInEachStratum) {
  for (const int n : {1, 7, 100, 1000}) {
    const int d = 5;
    const std::vector<double> points = LatinHypercube(n, d, 42);
    ASSERT_EQ(points.size(), static_cast<size_t>(n * d));
    EXPECT_TRUE(AllInsideOpenUnitInterval(points)) << "n = " << n;
    for (int column = 0; column < d; ++column) {
      EXPECT_TRUE(OneValuePerStratum(points, n, d, column)) << "n = " << n << ", column " << column;
    }
  }
}

TEST(SamplingLatinHypercube, ReproducibleFromTheSeed) {
  EXPECT_EQ(LatinHypercube(50, 4, 7), LatinHypercube(50, 4, 7));
  EXPECT_NE(LatinHypercube(50, 4, 7), LatinHypercube(50, 4, 8));
}

TEST(SamplingLatinHypercube, ColumnsArePermutedIndependently) {
  // Two columns with the same stratum order in every row would make the design a diagonal.
  const int n = 64, d = 2;
  const std::vector<double> points = LatinHypercube(n, d, 3);
  int same = 0;
  for (int k = 0; k < n; ++k) same += Cell(points[2 * k], n) == Cell(points[2 * k + 1], n);
  EXPECT_LT(same, n / 4);  // expected about 1 for independent random permutations
}

TEST(SamplingLatinHypercube, BadSizesThrow) {
  EXPECT_THROW(LatinHypercube(0, 2, 1), std::invalid_argument);
  EXPECT_THROW(LatinHypercube(5, 0, 1), std::invalid_argument);
}

TEST(SobolScrambled, EachCoordinateHasOnePointPerStratumAtPowersOfTwo) {
  const int d = 20;
  for (const int m : {6, 10}) {
    const int n = 1 << m;
    const std::vector<double> points = ScrambledSobol(n, d, 2026);
    ASSERT_EQ(points.size(), static_cast<size_t>(n * d));
    for (int column = 0; column < d; ++column) {
      EXPECT_TRUE(OneValuePerStratum(points, n, d, column)) << "m = " << m << ", dim " << column;
    }
  }
}

// Sobol's first two coordinates are a (0, m, 2)-net in base 2 (Sobol 1967), a property that
// Owen scrambling keeps (Owen 1995): each elementary interval of area 2^-m (shape
// 2^-k x 2^-(m-k), k = 0..m) holds exactly one of the first 2^m points.
TEST(SobolScrambled, FirstTwoDimensionsAreAZeroMTwoNet) {
  const int d = 3;
  for (const int m : {6, 10}) {
    const int n = 1 << m;
    const std::vector<double> points = ScrambledSobol(n, d, 99);
    for (int k = 0; k <= m; ++k) {
      const int columns = 1 << k, rows = 1 << (m - k);
      std::vector<int> count(n, 0);
      for (int j = 0; j < n; ++j) {
        ++count[Cell(points[j * d], columns) * rows + Cell(points[j * d + 1], rows)];
      }
      int empty = 0;
      for (const int c : count) empty += c == 0;
      EXPECT_EQ(empty, 0) << "m = " << m << ", intervals 2^-" << k << " x 2^-" << m - k;
    }
  }
}

// The integral of prod_i (1 + (x_i - 1/2)) over the unit cube is 1; its variance is
// (13/12)^d - 1, so Monte Carlo's RMS error is sqrt(((13/12)^d - 1) / n). A scrambled net's
// error decays as n^-3/2 (log n)^((d-1)/2) for smooth integrands (Owen 1997): measured RMS
// 9e-4 over these seeds at d = 5, n = 2^10, against Monte Carlo's 2.2e-2.
TEST(SobolScrambled, SmoothIntegrandMuchBetterThanMonteCarlo) {
  const int d = 5, n = 1 << 10, seeds = 16;
  const double monte_carlo_rms = std::sqrt((std::pow(13.0 / 12.0, d) - 1.0) / n);
  // A tenth of Monte Carlo's RMS error: an iid sample's RMS over 16 seeds is within ~20% of
  // its expectation, so it could not pass.
  const double tolerance = monte_carlo_rms / 10;
  double sum_squared_error = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::vector<double> points = ScrambledSobol(n, d, seed);
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      double f = 1.0;
      for (int i = 0; i < d; ++i) f *= 1.0 + (points[k * d + i] - 0.5);
      sum += f;
    }
    sum_squared_error += std::pow(sum / n - 1.0, 2);
  }
  EXPECT_LT(std::sqrt(sum_squared_error / seeds), tolerance);
}

// Owen scrambling makes each point uniform on the cube over the scrambles (Owen 1995): the
// first point's first coordinate, over many seeds, has mean 1/2 and variance 1/12.
TEST(SobolScrambled, EachPointIsUniformOverTheSeeds) {
  const int seeds = 2000;
  double sum = 0.0, sum_squared = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    const double x = ScrambledSobol(1, 1, seed)[0];
    sum += x;
    sum_squared += x * x;
  }
  const double mean = sum / seeds, variance = sum_squared / seeds - mean * mean;
  // 5 standard errors of the mean of 2000 uniforms (sqrt(1/12 / 2000) = 0.0065).
  const double kMeanTolerance = 5 * std::sqrt(1.0 / 12 / seeds);
  EXPECT_NEAR(mean, 0.5, kMeanTolerance);
  // 5 standard errors of the sample variance (sd of (x - 1/2)^2 is 1/sqrt(180)).
  const double kVarianceTolerance = 5 * std::sqrt(1.0 / 180 / seeds);
  EXPECT_NEAR(variance, 1.0 / 12, kVarianceTolerance);
}

TEST(SobolScrambled, ReproducibleFromTheSeedAndInsideTheOpenCube) {
  const std::vector<double> points = ScrambledSobol(1000, 6, 5);
  EXPECT_EQ(points, ScrambledSobol(1000, 6, 5));
  EXPECT_NE(points, ScrambledSobol(1000, 6, 6));
  EXPECT_TRUE(AllInsideOpenUnitInterval(points));
  // The scramble differs between dimensions: the first point has distinct coordinates.
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) EXPECT_NE(points[i], points[j]) << i << ", " << j;
  }
}

TEST(SobolScrambled, BadSizesThrow) {
  EXPECT_THROW(ScrambledSobol(0, 2, 1), std::invalid_argument);
  EXPECT_THROW(ScrambledSobol(8, 0, 1), std::invalid_argument);
  EXPECT_THROW(ScrambledSobol(8, kBoostSobolMaxDimension + 1, 1), std::invalid_argument);
  EXPECT_EQ(ScrambledSobol(2, kBoostSobolMaxDimension, 1).size(),
            static_cast<size_t>(2 * kBoostSobolMaxDimension));
}

}  // namespace
}  // namespace wt
