#include "report/decimate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wt::report {

Decimated DecimateMinMax(std::span<const double> x, const std::vector<std::span<const double>>& y,
                         size_t buckets) {
  if (buckets == 0) throw std::invalid_argument("DecimateMinMax: buckets must be >= 1");
  for (const auto& trace : y)
    if (trace.size() != x.size())
      throw std::invalid_argument("DecimateMinMax: a trace and the abscissa differ in length");
  Decimated out;
  const size_t n = x.size();
  out.y.resize(y.size());
  if (n <= 2 * buckets) {
    out.x.assign(x.begin(), x.end());
    for (size_t k = 0; k < y.size(); ++k) out.y[k].assign(y[k].begin(), y[k].end());
    return out;
  }
  out.decimated = true;
  out.x.reserve(2 * buckets);
  for (auto& trace : out.y) trace.reserve(2 * buckets);
  for (size_t b = 0; b < buckets; ++b) {
    const size_t first = b * n / buckets, last = (b + 1) * n / buckets;  // [first, last), >= 2
    out.x.push_back(x[first]);
    out.x.push_back(x[last - 1]);
    for (size_t k = 0; k < y.size(); ++k) {
      const std::span<const double> trace = y[k];
      size_t at_min = last, at_max = last;
      for (size_t i = first; i < last; ++i) {
        const double v = trace[i];
        if (std::isnan(v)) continue;
        if (at_min == last || v < trace[at_min]) at_min = i;
        if (at_max == last || v > trace[at_max]) at_max = i;
      }
      if (at_min == last) {
        out.y[k].push_back(NAN);
        out.y[k].push_back(NAN);
      } else if (at_min <= at_max) {
        out.y[k].push_back(trace[at_min]);
        out.y[k].push_back(trace[at_max]);
      } else {
        out.y[k].push_back(trace[at_max]);
        out.y[k].push_back(trace[at_min]);
      }
    }
  }
  return out;
}

void IndexRange(std::span<const double> x, double from, double to, size_t* first, size_t* last) {
  *first = static_cast<size_t>(std::lower_bound(x.begin(), x.end(), from) - x.begin());
  *last = static_cast<size_t>(std::lower_bound(x.begin(), x.end(), to) - x.begin());
  if (*last < *first) *last = *first;
}

}  // namespace wt::report
