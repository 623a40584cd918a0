// First-order sensitivity indices from any sample of the inputs (a Latin hypercube, a Sobol
// sequence, a table of points): no Saltelli design needed, but no total indices either.
//
// For each parameter the rows are sorted by its value and cut into `bins` classes of (nearly)
// equal count; the first-order index is the share of the output's variance explained by the
// class means (Plischke, Borgonovo and Smith 2013, "Global sensitivity measures from given
// data", Eur. J. Oper. Res. 226), corrected for the noise of the class means as Kelley's
// epsilon squared: S_i = (SSB - (M - 1) SSW / (N - M)) / SST.
#pragma once

#include <vector>

#include "study/sensitivity.h"

namespace wt {

struct GivenDataIndices {
  int rows_used = 0;     // rows with a finite output
  int rows_dropped = 0;  // rows with a failed (non-finite) output
  int bins = 0;          // classes per parameter
  // Per parameter. The intervals are bootstrap percentiles shifted by the bootstrap's estimate
  // of its bias (resampling repeats rows within a class, which inflates the index by about
  // bins / rows).
  std::vector<double> first, first_low, first_high;
};

// `inputs`: n x d, row-major; `outputs`: n. bins = 0: the nearest integer to sqrt(n), at least
// 2 and at most 50. Throws std::invalid_argument when the sizes disagree, fewer than 2 bins of
// 2 rows are possible, or the output does not vary.
GivenDataIndices EstimateFirstOrderFromGivenData(const std::vector<double>& inputs, int d,
                                                 const std::vector<double>& outputs, int bins,
                                                 const SobolIndexOptions& options);

}  // namespace wt
