#include "study/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>

#include "study/sampling.h"

namespace wt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The sums of one estimate over a list of base rows (repeats allowed), reused across the
// bootstrap's resamples.
struct IndexSums {
  explicit IndexSums(size_t d) : jump_times_b(d), jump(d), jump_squared(d) {}
  std::vector<double> jump_times_b;  // sum f_B (f_ABi - f_A)
  std::vector<double> jump;          // sum (f_ABi - f_A)
  std::vector<double> jump_squared;  // sum (f_ABi - f_A)^2
};

// The indices from the base rows `picked` of `rows` (blocks of d + 2 outputs: A, B, AB^(i)).
// Returns the variance of the f_A and f_B values; writes first[i] (Saltelli et al. 2010,
// Table 2 (b)) and total[i] (Jansen 1999, Table 2 (f)), NaN if the variance is not positive.
// The first-order numerator is taken about the rows' mean of f_A and f_B (which makes it
// independent of a shift of the output): mean((f_B - mu)(f_ABi - f_A)).
double Estimate(std::span<const double> rows, size_t d, std::span<const size_t> picked,
                IndexSums& sums, double* first, double* total) {
  std::fill(sums.jump_times_b.begin(), sums.jump_times_b.end(), 0.0);
  std::fill(sums.jump.begin(), sums.jump.end(), 0.0);
  std::fill(sums.jump_squared.begin(), sums.jump_squared.end(), 0.0);
  double sum = 0.0, sum_squared = 0.0;
  for (const size_t row : picked) {
    const double* f = rows.data() + row * (d + 2);
    const double f_a = f[0], f_b = f[1];
    sum += f_a + f_b;
    sum_squared += f_a * f_a + f_b * f_b;
    for (size_t i = 0; i < d; ++i) {
      const double jump = f[2 + i] - f_a;
      sums.jump_times_b[i] += f_b * jump;
      sums.jump[i] += jump;
      sums.jump_squared[i] += jump * jump;
    }
  }
  const auto m = static_cast<double>(picked.size());
  const double mean = sum / (2 * m);
  const double variance = sum_squared / (2 * m) - mean * mean;
  for (size_t i = 0; i < d; ++i) {
    const bool varies = variance > 0.0;
    first[i] = varies ? (sums.jump_times_b[i] - mean * sums.jump[i]) / (m * variance) : kNaN;
    total[i] = varies ? sums.jump_squared[i] / (2 * m * variance) : kNaN;
  }
  return variance;
}

// The usable base rows of `outputs` (every one of their d + 2 values finite), shifted by the
// mean of their f_A and f_B values (the indices do not change; the sums lose less to
// round-off). Counts the rows dropped.
std::vector<double> UsableRows(const std::vector<double>& outputs, size_t d, int* dropped) {
  const size_t block = d + 2;
  std::vector<double> rows;
  rows.reserve(outputs.size());
  *dropped = 0;
  for (size_t start = 0; start < outputs.size(); start += block) {
    const auto first = outputs.begin() + static_cast<std::ptrdiff_t>(start);
    const auto last = first + static_cast<std::ptrdiff_t>(block);
    if (std::all_of(first, last, [](double value) { return std::isfinite(value); })) {
      rows.insert(rows.end(), first, last);
    } else {
      ++*dropped;
    }
  }
  double sum = 0.0;
  for (size_t start = 0; start < rows.size(); start += block) sum += rows[start] + rows[start + 1];
  const double mean = rows.empty() ? 0.0 : sum / static_cast<double>(2 * rows.size() / block);
  for (double& value : rows) value -= mean;
  return rows;
}

// Fills the intervals of `indices` from options.bootstrap resamples of the m base rows.
void Bootstrap(std::span<const double> rows, size_t d, size_t m, const SobolIndexOptions& options,
               SobolIndices& indices) {
  const auto resamples = static_cast<size_t>(options.bootstrap);
  // draws[(i * resamples) + b]: index i of resample b, first orders then totals.
  std::vector<double> draws(2 * d * resamples);
  std::vector<size_t> picked(m);
  std::vector<double> first(d), total(d);
  IndexSums sums(d);
  std::mt19937_64 rng(options.seed);
  for (size_t b = 0; b < resamples; ++b) {
    for (size_t& row : picked) row = UniformBelow(rng, m);
    Estimate(rows, d, picked, sums, first.data(), total.data());
    for (size_t i = 0; i < d; ++i) {
      draws[i * resamples + b] = first[i];
      draws[(d + i) * resamples + b] = total[i];
    }
  }
  const double tail = (1.0 - options.confidence) / 2;
  for (size_t i = 0; i < 2 * d; ++i) {
    const std::span<double> column(draws.data() + i * resamples, resamples);
    const double low = Percentile(column, tail), high = Percentile(column, 1.0 - tail);
    (i < d ? indices.first_low : indices.total_low)[i % d] = low;
    (i < d ? indices.first_high : indices.total_high)[i % d] = high;
  }
}

}  // namespace

// Percentile p of the finite values (linear interpolation between order statistics, type 7
// of Hyndman and Fan 1996); NaN when none is finite. Reorders `values`.
double Percentile(std::span<double> values, double p) {
  const auto finite_end = std::partition(values.begin(), values.end(),
                                         [](double value) { return std::isfinite(value); });
  const auto count = static_cast<size_t>(finite_end - values.begin());
  if (count == 0) return kNaN;
  std::sort(values.begin(), finite_end);
  const double position = p * static_cast<double>(count - 1);
  const auto below = static_cast<size_t>(position);
  if (below + 1 >= count) return values[count - 1];
  const double weight = position - static_cast<double>(below);
  return values[below] + weight * (values[below + 1] - values[below]);
}

// Uniform integer in [0, range) from raw 64-bit draws (Lemire 2019, "Fast random integer
// generation in an interval", ACM TOMACS 29(1)): the high word of draw * range, rejecting the
// few low words that would bias it. The same on every standard library.
size_t UniformBelow(std::mt19937_64& rng, uint64_t range) {
  unsigned __int128 product = static_cast<unsigned __int128>(rng()) * range;
  if (static_cast<uint64_t>(product) < range) {
    const uint64_t threshold = (0 - range) % range;
    while (static_cast<uint64_t>(product) < threshold) {
      product = static_cast<unsigned __int128>(rng()) * range;
    }
  }
  return static_cast<size_t>(product >> 64);
}

std::vector<double> SaltelliPoints(int n, int d, uint64_t seed) {
  if (d < 1) throw std::invalid_argument("SaltelliPoints: d must be >= 1");
  const std::vector<double> base = ScrambledSobol(n, 2 * d, seed);
  const auto rows = static_cast<size_t>(n), cols = static_cast<size_t>(d);
  std::vector<double> points;
  points.reserve(rows * (cols + 2) * cols);
  for (size_t j = 0; j < rows; ++j) {
    const double* a = base.data() + j * 2 * cols;
    const double* b = a + cols;
    points.insert(points.end(), a, a + cols);
    points.insert(points.end(), b, b + cols);
    for (size_t i = 0; i < cols; ++i) {  // AB^(i): A with column i from B
      const size_t start = points.size();
      points.insert(points.end(), a, a + cols);
      points[start + i] = b[i];
    }
  }
  return points;
}

bool SobolIndexOptions::IsValid(std::string* error) const {
  if (bootstrap < 0) {
    *error = "bootstrap must be >= 0 (0: no intervals)";
    return false;
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    *error = "confidence must be in (0, 1)";
    return false;
  }
  return true;
}

SobolIndices EstimateSobolIndices(const std::vector<double>& outputs, int d,
                                  const SobolIndexOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("EstimateSobolIndices: " + error);
  if (d < 1) throw std::invalid_argument("EstimateSobolIndices: d must be >= 1");
  const auto cols = static_cast<size_t>(d);
  if (outputs.size() % (cols + 2) != 0) {
    throw std::invalid_argument(
        "EstimateSobolIndices: the number of outputs is not a multiple of d + 2");
  }
  SobolIndices indices;
  const std::vector<double> rows = UsableRows(outputs, cols, &indices.rows_dropped);
  const size_t m = rows.size() / (cols + 2);
  indices.rows_used = static_cast<int>(m);
  if (m < 2) {
    throw std::invalid_argument(
        "EstimateSobolIndices: fewer than two base rows have every "
        "output finite");
  }
  indices.first.resize(cols);
  indices.total.resize(cols);
  std::vector<size_t> all(m);
  for (size_t j = 0; j < m; ++j) all[j] = j;
  IndexSums sums(cols);
  indices.variance = Estimate(rows, cols, all, sums, indices.first.data(), indices.total.data());
  if (!(indices.variance > 0.0)) {
    throw std::invalid_argument("EstimateSobolIndices: the outputs do not vary");
  }
  indices.first_low.assign(cols, kNaN);
  indices.first_high.assign(cols, kNaN);
  indices.total_low.assign(cols, kNaN);
  indices.total_high.assign(cols, kNaN);
  if (options.bootstrap > 0) Bootstrap(rows, cols, m, options, indices);
  return indices;
}

}  // namespace wt
