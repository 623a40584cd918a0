#include "study/given_data.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace wt {
namespace {

// Kelley's epsilon squared of `y` classed by the order `order` (row indices sorted by the
// parameter) into `bins` classes.
double EpsilonSquared(const std::vector<double>& y, const std::vector<int>& order, int bins) {
  const int n = static_cast<int>(order.size());
  double mean = 0.0;
  for (int r : order) mean += y[r];
  mean /= n;
  double sst = 0.0, ssb = 0.0;
  for (int b = 0; b < bins; ++b) {
    const int from = static_cast<int>(static_cast<long>(n) * b / bins);
    const int to = static_cast<int>(static_cast<long>(n) * (b + 1) / bins);
    double class_mean = 0.0;
    for (int k = from; k < to; ++k) class_mean += y[order[k]];
    class_mean /= (to - from);
    ssb += (to - from) * (class_mean - mean) * (class_mean - mean);
  }
  for (int r : order) sst += (y[r] - mean) * (y[r] - mean);
  if (sst <= 0.0) return NAN;
  const double ssw = sst - ssb;
  return (ssb - (bins - 1) * ssw / (n - bins)) / sst;
}

}  // namespace

GivenDataIndices EstimateFirstOrderFromGivenData(const std::vector<double>& inputs, int d,
                                                 const std::vector<double>& outputs, int bins,
                                                 const SobolIndexOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (d < 1 || inputs.size() != outputs.size() * static_cast<size_t>(d))
    throw std::invalid_argument("the inputs are not n x d for n outputs");
  std::vector<int> rows;
  for (size_t r = 0; r < outputs.size(); ++r)
    if (std::isfinite(outputs[r])) rows.push_back(static_cast<int>(r));
  GivenDataIndices result;
  result.rows_used = static_cast<int>(rows.size());
  result.rows_dropped = static_cast<int>(outputs.size() - rows.size());
  const int n = result.rows_used;
  result.bins = bins > 0 ? bins : std::clamp(static_cast<int>(std::lround(std::sqrt(n))), 2, 50);
  if (n < 2 * result.bins || result.bins < 2)
    throw std::invalid_argument("too few usable rows for " + std::to_string(result.bins) +
                                " classes of at least 2");
  // sorted[i]: the rows in the order of parameter i (ties by row); place[i][r]: where row r
  // is in it. A resample is put in that order by counting its rows per place, O(n) instead of
  // a sort per resample and parameter, and gives the order the sort gave: the same indices.
  std::vector<std::vector<int>> sorted(d, rows);
  std::vector<std::vector<int>> place(d, std::vector<int>(outputs.size(), 0));
  for (int i = 0; i < d; ++i) {
    std::sort(sorted[i].begin(), sorted[i].end(), [&](int a, int b) {
      const double xa = inputs[static_cast<size_t>(a) * d + i];
      const double xb = inputs[static_cast<size_t>(b) * d + i];
      return xa < xb || (xa == xb && a < b);
    });
    for (int k = 0; k < n; ++k) place[i][sorted[i][k]] = k;
  }
  std::vector<int> count(n), order(n);
  auto indices = [&](const std::vector<int>& sample, std::vector<double>* first) {
    for (int i = 0; i < d; ++i) {
      std::fill(count.begin(), count.end(), 0);
      for (int r : sample) ++count[place[i][r]];
      int k = 0;
      for (int at = 0; at < n; ++at)
        for (int c = 0; c < count[at]; ++c) order[k++] = sorted[i][at];
      (*first)[i] = EpsilonSquared(outputs, order, result.bins);
    }
  };
  result.first.assign(d, NAN);
  indices(rows, &result.first);
  if (std::isnan(result.first[0])) throw std::invalid_argument("the outputs do not vary");
  result.first_low.assign(d, NAN);
  result.first_high.assign(d, NAN);
  if (options.bootstrap == 0) return result;
  std::mt19937_64 rng(options.seed);
  std::vector<int> sample(n);
  std::vector<double> first(d);
  std::vector<std::vector<double>> draws(d);
  for (int b = 0; b < options.bootstrap; ++b) {
    for (int k = 0; k < n; ++k) sample[k] = rows[UniformBelow(rng, static_cast<uint64_t>(n))];
    indices(sample, &first);
    for (int i = 0; i < d; ++i)
      if (std::isfinite(first[i])) draws[i].push_back(first[i]);
  }
  const double tail = (1.0 - options.confidence) / 2.0;
  for (int i = 0; i < d; ++i) {
    std::vector<double>& v = draws[i];
    if (v.empty()) continue;
    // Resampling repeats rows within a class, which inflates the index by about bins / rows:
    // the percentiles are shifted by the bootstrap's own estimate of that bias.
    double mean = 0.0;
    for (double x : v) mean += x;
    const double bias = mean / v.size() - result.first[i];
    result.first_low[i] = Percentile(v, tail) - bias;
    result.first_high[i] = Percentile(v, 1.0 - tail) - bias;
  }
  return result;
}

}  // namespace wt
