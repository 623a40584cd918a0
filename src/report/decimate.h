// Min/max decimation of time histories for display: no peak disappears.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace wt::report {

// Traces that share one abscissa, decimated together.
struct Decimated {
  std::vector<double> x;               // non-decreasing
  std::vector<std::vector<double>> y;  // one per input trace, each x.size() long
  bool decimated = false;              // false: the input, unchanged
};

// Splits the samples into `buckets` consecutive buckets of (nearly) equal count and keeps two
// points per bucket: at the abscissae of the bucket's first and last samples, each trace gets its
// minimum and its maximum over the bucket, in the order in which they occur. So every trace keeps
// its global minimum and maximum exactly (and every local extremum wider than a bucket), and the
// abscissa of a kept value is off by less than one bucket. NaN samples are ignored (a bucket of
// NaN gives NaN). With at most 2 * buckets samples the input is returned unchanged.
// Requires every y to have x.size() samples and buckets >= 1.
Decimated DecimateMinMax(std::span<const double> x, const std::vector<std::span<const double>>& y,
                         size_t buckets);

// The samples of [from, to) of x (x sorted): the index range [first, last).
void IndexRange(std::span<const double> x, double from, double to, size_t* first, size_t* last);

}  // namespace wt::report
