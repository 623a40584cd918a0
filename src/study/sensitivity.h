// Variance-based global sensitivity: first-order and total Sobol indices from a Saltelli
// design, with bootstrap confidence intervals.
//
// Saltelli design of n base points in d parameters: a (n x 2d) base sample (ScrambledSobol or
// LatinHypercube) gives the matrices A (its first d columns) and B (its last d). The design's
// points come in blocks of d + 2 per base row j, in this order:
//   A_j, B_j, AB_j^(1), ..., AB_j^(d)
// where AB^(i) is A with column i taken from B. Point index = j * (d + 2) + k.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wt {

// The n (d + 2) points of the Saltelli design (row-major, d values each, in (0, 1)).
std::vector<double> SaltelliPoints(int n, int d, uint64_t seed);

struct SobolIndexOptions {
  int bootstrap = 1000;      // resamples of the base rows for the confidence intervals
  double confidence = 0.95;  // two-sided level of the percentile intervals
  uint64_t seed = 1;         // of the bootstrap resampling
  // Returns true if the options are usable; otherwise fills *error.
  bool IsValid(std::string* error) const;
};

struct SobolIndices {
  int rows_used = 0;      // base rows with every one of their d + 2 outputs finite
  int rows_dropped = 0;   // base rows with a failed (NaN) output
  double variance = 0.0;  // of the outputs at A and B
  // Per parameter: first order (Saltelli et al. 2010, Eq. (b) of Table 2) and total (Jansen
  // 1999, Eq. (f)), and the bootstrap percentile intervals.
  std::vector<double> first, first_low, first_high;
  std::vector<double> total, total_low, total_high;
};

// The indices of one output from its values at the n (d + 2) points of SaltelliPoints, in the
// same order; NaN marks a point that failed. Throws std::invalid_argument when the size is not
// a multiple of d + 2, or fewer than two base rows are usable, or the outputs do not vary.
SobolIndices EstimateSobolIndices(const std::vector<double>& outputs, int d,
                                  const SobolIndexOptions& options);

}  // namespace wt
