// Variance-based global sensitivity: first-order and total Sobol indices from a Saltelli
// design, with bootstrap confidence intervals.
//
// Saltelli design of n base points in d parameters: a (n x 2d) base sample (ScrambledSobol or
// LatinHypercube) gives the matrices A (its first d columns) and B (its last d). The design's
// points come in blocks of d + 2 per base row j, in this order:
//   A_j, B_j, AB_j^(1), ..., AB_j^(d)
// where AB^(i) is A with column i taken from B. Point index = j * (d + 2) + k.
//
// The documented sample size: n = 2^13 base rows estimate every first-order and total index of
// the Ishigami function (d = 3) within 0.02 of the closed form (measured over seeds 1..20:
// 0.0042 first order, 0.0012 total; tests/study/sensitivity_test.cc).
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace wt {

// The n (d + 2) points of the Saltelli design (row-major, d values each, in (0, 1)), from
// ScrambledSobol(n, 2d, seed). Throws std::invalid_argument unless n >= 1 and
// 1 <= d <= 1833 (2d within Boost's Sobol table).
std::vector<double> SaltelliPoints(int n, int d, uint64_t seed);

struct SobolIndexOptions {
  int bootstrap = 1000;      // resamples of the base rows for the intervals (0: no intervals)
  double confidence = 0.95;  // two-sided level of the percentile intervals, in (0, 1)
  uint64_t seed = 1;         // of the bootstrap resampling
  // Returns true if the options are usable; otherwise fills *error.
  bool IsValid(std::string* error) const;
};

struct SobolIndices {
  int rows_used = 0;      // base rows with every one of their d + 2 outputs finite
  int rows_dropped = 0;   // base rows with a failed (non-finite) output
  double variance = 0.0;  // of the 2 * rows_used outputs at A and B (mean squared deviation)
  // Per parameter: first order S_i = mean((f_B - mu)(f_ABi - f_A)) / V (Saltelli et al. 2010,
  // Comput. Phys. Commun. 181, Table 2 (b); taken about the mean mu of the f_A and f_B values,
  // which makes it independent of a shift of the output) and total ST_i =
  // mean((f_A - f_ABi)^2) / (2 V) (Jansen 1999, Table 2 (f)). The intervals are percentiles
  // (Hyndman and Fan type 7) of the indices, V included, recomputed on `bootstrap` resamples of
  // the usable base rows with replacement (a resample whose V is 0 is left out); NaN when
  // options.bootstrap = 0.
  std::vector<double> first, first_low, first_high;
  std::vector<double> total, total_low, total_high;
};

// The indices of one output from its values at the n (d + 2) points of SaltelliPoints, in the
// same order; NaN (or an infinity) marks a point that failed, and drops its base row. Throws
// std::invalid_argument when d < 1, the options are not valid, the size is not a multiple of
// d + 2, fewer than two base rows are usable, or the outputs at A and B do not vary.
SobolIndices EstimateSobolIndices(const std::vector<double>& outputs, int d,
                                  const SobolIndexOptions& options);

// The bootstraps' helpers, shared with study/given_data.h.
// Percentile p of the finite values (linear interpolation between order statistics, type 7
// of Hyndman and Fan 1996); NaN when none is finite. Reorders `values`.
double Percentile(std::span<double> values, double p);
// Uniform integer in [0, range) from raw 64-bit draws (Lemire 2019), the same on every
// standard library.
size_t UniformBelow(std::mt19937_64& rng, uint64_t range);

}  // namespace wt
