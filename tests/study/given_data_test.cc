// The given-data estimator's ordering by counting (study/given_data.cc) against the plain
// definition: each resample sorted by (parameter, row) and the classes taken in that order.
// Inputs with many ties and rows with failed outputs, the cases where an order could differ.
// The reference reckons the same classes another way, so the two agree to round-off, kRoundOff
// (sums of ~90 terms of order 1); a wrong order moves an index by ~1e-3.
#include "study/given_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "study/sensitivity.h"

namespace wt {
namespace {

// Kelley's epsilon squared of y over the rows `order`, in `bins` equal classes, from the sum of
// squares within the classes (the estimator sums between them): an independent reckoning.
double ReferenceEpsilonSquared(const std::vector<double>& y, const std::vector<int>& order,
                               int bins) {
  const size_t n = order.size();
  double mean = 0.0, total = 0.0, within = 0.0;
  for (int r : order) mean += y[r] / n;
  for (int r : order) total += (y[r] - mean) * (y[r] - mean);
  for (int b = 0; b < bins; ++b) {
    const size_t from = n * b / bins, to = n * (b + 1) / bins;
    double class_mean = 0.0;
    for (size_t k = from; k < to; ++k) class_mean += y[order[k]] / (to - from);
    for (size_t k = from; k < to; ++k)
      within += (y[order[k]] - class_mean) * (y[order[k]] - class_mean);
  }
  const double between = total - within;
  return (between - (bins - 1) * within / (n - bins)) / total;
}

std::vector<double> ReferenceIndices(const std::vector<double>& x, int d,
                                     const std::vector<double>& y, std::vector<int> sample,
                                     int bins) {
  std::vector<double> first(d);
  for (int i = 0; i < d; ++i) {
    std::sort(sample.begin(), sample.end(), [&](int a, int b) {
      return x[a * d + i] < x[b * d + i] || (x[a * d + i] == x[b * d + i] && a < b);
    });
    first[i] = ReferenceEpsilonSquared(y, sample, bins);
  }
  return first;
}

constexpr double kRoundOff = 1e-12;

TEST(SobolGivenData, CountingOrderEqualsSortingEachResample) {
  constexpr int n = 90, d = 3;
  std::mt19937_64 data(5);
  std::vector<double> x(n * d), y(n);
  for (int r = 0; r < n; ++r) {
    x[r * d + 0] = static_cast<double>(data() % 4);      // 4 values: long runs of ties
    x[r * d + 1] = static_cast<double>(data() % 1000);   // few ties
    x[r * d + 2] = static_cast<double>(data() % 2) - 1;  // 2 values
    y[r] = x[r * d] + 1e-3 * x[r * d + 1] + 0.3 * x[r * d + 2] + 1e-3 * (data() % 97);
  }
  y[7] = NAN;  // failed points are left out
  y[40] = INFINITY;
  SobolIndexOptions options;
  options.bootstrap = 200;
  options.seed = 9;
  const GivenDataIndices got = EstimateFirstOrderFromGivenData(x, d, y, 0, options);

  std::vector<int> rows;
  for (int r = 0; r < n; ++r)
    if (std::isfinite(y[r])) rows.push_back(r);
  const int used = static_cast<int>(rows.size()), bins = got.bins;
  ASSERT_EQ(got.rows_used, used);
  ASSERT_EQ(bins, static_cast<int>(std::lround(std::sqrt(used))));
  const std::vector<double> first = ReferenceIndices(x, d, y, rows, bins);
  // The bootstrap as the estimator documents it: resamples drawn by UniformBelow from one
  // mt19937_64, percentiles shifted by the bootstrap's mean bias.
  std::mt19937_64 rng(options.seed);
  std::vector<std::vector<double>> draws(d);
  std::vector<int> sample(used);
  for (int b = 0; b < options.bootstrap; ++b) {
    for (int& s : sample) s = rows[UniformBelow(rng, used)];
    const std::vector<double> f = ReferenceIndices(x, d, y, sample, bins);
    for (int i = 0; i < d; ++i) draws[i].push_back(f[i]);
  }
  for (int i = 0; i < d; ++i) {
    EXPECT_NEAR(got.first[i], first[i], kRoundOff) << "parameter " << i;
    double mean = 0.0;
    for (double v : draws[i]) mean += v;
    const double bias = mean / draws[i].size() - first[i];
    EXPECT_NEAR(got.first_low[i], Percentile(draws[i], 0.025) - bias, kRoundOff)
        << "parameter " << i;
    EXPECT_NEAR(got.first_high[i], Percentile(draws[i], 0.975) - bias, kRoundOff)
        << "parameter " << i;
  }
}

}  // namespace
}  // namespace wt
