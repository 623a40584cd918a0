// Two-node Euler-Bernoulli (Hermite) beam element, DOFs [w1, theta1, w2, theta2] with
// theta = dw/dx. Element matrices of the energy terms of eq. (3) and the shape functions of
// eq. (1). Reference: Przemieniecki, "Theory of Matrix Structural Analysis" (1968), ch. 5, 11.
#pragma once

#include <Eigen/Dense>

namespace wt {

struct HermiteShape {
  Eigen::Vector4d value;  // N(xi): w = value . q_e
  Eigen::Vector4d slope;  // dN/dx (1/m): dw/dx = slope . q_e
};

// xi = local coordinate in [0, 1], length = element length (m).
HermiteShape EvaluateHermite(double xi, double length);

// Bending: integral of EI (w'')^2 / 2 (eq. 3, first term).
Eigen::Matrix4d BendingStiffness(double bending_stiffness, double length);
// Axial force F_a: integral of F_a (w')^2 / 2 (eq. 3, second term); tension positive.
Eigen::Matrix4d GeometricStiffness(double axial_force, double length);
// Consistent matrix of integral of c w^2 / 2: mass (c = m) and Winkler foundation (c = k_S,
// eq. 3, third term).
Eigen::Matrix4d ConsistentMatrix(double per_length, double length);

}  // namespace wt
