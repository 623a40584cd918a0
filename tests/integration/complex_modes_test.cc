// Complex modes against a closed form (one damped oscillator) and against an independent dense
// solution of the quadratic eigenproblem (a non-proportionally damped chain).
#include "integration/complex_modes.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "integration/chain_assembly.h"  // tests/integration

namespace wt {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

TEST(ComplexModes, DampedOscillatorMatchesClosedForm) {
  // m x'' + c x' + k x = 0: lambda = -zeta w + i w sqrt(1 - zeta^2).
  const double m = 2.0, k = 8.0e6, c = 4.0e3;
  const double w = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  Sparse ms(1, 1), cs(1, 1), ks(1, 1);
  ms.insert(0, 0) = m;
  cs.insert(0, 0) = c;
  ks.insert(0, 0) = k;
  ComplexModesOptions options;
  options.cutoff_hz = 10 * w / (2 * std::numbers::pi);
  const ComplexModes modes(ms, cs, ks, options);
  ASSERT_EQ(modes.size(), 1);
  EXPECT_EQ(modes.weights()(0), 2.0);
  // Round-off of a 2 x 2 eigenproblem.
  constexpr double kTolerance = 1e-12;
  EXPECT_NEAR(modes.eigenvalues()(0).real() / w, -zeta, kTolerance);
  EXPECT_NEAR(modes.eigenvalues()(0).imag() / w, std::sqrt(1 - zeta * zeta), kTolerance);
  // Normalisation phi^T (2 lambda M + C) phi = 1.
  const std::complex<double> phi = modes.shapes()(0, 0), lambda = modes.eigenvalues()(0);
  EXPECT_NEAR(std::abs(phi * (2.0 * lambda * m + c) * phi - 1.0), 0.0, kTolerance);
  // All modes kept: the residual flexibility vanishes (the modes carry the static response).
  EXPECT_NEAR(modes.ResidualFlexibility({0}, {0})(0, 0) * k, 0.0, kTolerance);
}

// A 6-DOF chain to ground with dampers on two springs only (non-proportional).
struct DampedChain {
  Eigen::MatrixXd m, c, k;
};
DampedChain MakeDampedChain() {
  const int n = 6;
  DampedChain s{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n),
                Eigen::MatrixXd::Zero(n, n)};
  for (int i = 0; i < n; ++i) s.m(i, i) = 1.0 + 0.3 * i;
  for (int i = 0; i < n; ++i) test::AddLink(s.k, i, i - 1, 1e6 * (1 + i));
  test::AddLink(s.c, 0, -1, 300.0);
  test::AddLink(s.c, 4, 3, 150.0);
  return s;
}

TEST(ComplexModes, ChainMatchesTheDenseQuadraticEigenproblem) {
  const DampedChain s = MakeDampedChain();
  const int n = static_cast<int>(s.m.rows());
  ComplexModesOptions options;
  options.cutoff_hz = 1e6;  // keep every mode
  options.basis_factor = 1.0;
  const ComplexModes modes(s.m.sparseView(), s.c.sparseView(), s.k.sparseView(), options);
  ASSERT_EQ(modes.size(), n);  // lightly damped: n conjugate pairs
  // Independent: the companion matrix [0 I; -M^-1 K, -M^-1 C].
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  companion.topRightCorner(n, n).setIdentity();
  companion.bottomLeftCorner(n, n) = -s.m.inverse() * s.k;
  companion.bottomRightCorner(n, n) = -s.m.inverse() * s.c;
  Eigen::EigenSolver<Eigen::MatrixXd> reference(companion);
  std::vector<double> expected, got;
  for (int j = 0; j < 2 * n; ++j)
    if (reference.eigenvalues()(j).imag() > 0)
      expected.push_back(reference.eigenvalues()(j).imag());
  for (int j = 0; j < n; ++j) got.push_back(modes.eigenvalues()(j).imag());
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  ASSERT_EQ(expected.size(), got.size());
  // Two dense eigensolvers on a well-conditioned 12 x 12 problem.
  constexpr double kTolerance = 1e-9;
  for (size_t j = 0; j < got.size(); ++j) EXPECT_NEAR(got[j] / expected[j], 1.0, kTolerance);
  // Each (lambda, phi) solves the quadratic eigenproblem.
  for (int j = 0; j < n; ++j) {
    const std::complex<double> lambda = modes.eigenvalues()(j);
    const Eigen::VectorXcd phi = modes.shapes().col(j);
    const Eigen::VectorXcd r =
        (lambda * lambda * s.m + lambda * s.c + s.k).cast<std::complex<double>>() * phi;
    EXPECT_LT(r.norm() / (s.k.norm() * phi.norm()), kTolerance);
  }
  // Static completeness: sum_j weight_j phi phi^T / (-lambda) = K^-1, so no residual is left.
  const Eigen::MatrixXd residual =
      modes.ResidualFlexibility({0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5});
  EXPECT_LT(residual.cwiseAbs().maxCoeff() * 1e6, 1e-9);
}

TEST(ComplexModes, TruncationLeavesThePositiveResidualFlexibility) {
  // Keep the lower modes only: K^-1 - (kept static part) is what the dropped modes carry, a
  // positive semi-definite matrix (undamped limit) with a positive diagonal.
  const DampedChain s = MakeDampedChain();
  ComplexModesOptions options;
  options.cutoff_hz = 150.0;
  options.basis_factor = 10.0;
  const ComplexModes modes(s.m.sparseView(), s.c.sparseView(), s.k.sparseView(), options);
  ASSERT_GT(modes.size(), 0);
  ASSERT_LT(modes.size(), 6);
  const Eigen::MatrixXd r = modes.ResidualFlexibility({0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5});
  for (int i = 0; i < 6; ++i) EXPECT_GT(r(i, i), 0.0);
  EXPECT_LT((r - r.transpose()).cwiseAbs().maxCoeff(), 1e-6 * r.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace wt
