// Assembly of small lumped chains for the integrator tests.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace wt::test {

// Adds an element of the given value (a spring or a damper) between DOFs i and j of a, or
// between DOF i and the ground when j < 0.
inline void AddLink(Eigen::MatrixXd& a, int i, int j, double value) {
  a(i, i) += value;
  if (j >= 0) {
    a(j, j) += value;
    a(i, j) -= value;
    a(j, i) -= value;
  }
}

// max |a - b| over max |a|: the difference of two histories relative to the first's peak.
inline double MaxRelative(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 0.0, diff = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(a[i]));
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  return diff / scale;
}

}  // namespace wt::test
