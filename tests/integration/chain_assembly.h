// Assembly of small lumped chains for the integrator tests.
#pragma once

#include <Eigen/Dense>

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

}  // namespace wt::test
