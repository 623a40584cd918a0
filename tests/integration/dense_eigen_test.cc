#include "integration/dense_eigen.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace wt {
namespace {

// Round-off of a well-conditioned 60 x 60 problem, with room for the conditioning of the
// random matrices (condition numbers ~1e2..1e3).
constexpr double kDenseEigenTolerance = 1e-10;

Eigen::MatrixXd RandomSymmetricPositive(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = uniform(gen);
  return a * a.transpose() + n * Eigen::MatrixXd::Identity(n, n);
}

TEST(GeneralizedSymmetricEigen, MatchesEigenOnTheSelectedRange) {
  const int n = 60;
  const Eigen::MatrixXd k = RandomSymmetricPositive(n, 1), m = RandomSymmetricPositive(n, 2);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> reference(k, m);
  const double upper = reference.eigenvalues()(24) * (1 + 1e-9);  // the lowest 25
  const SymmetricEigenResult result = GeneralizedSymmetricEigen(k, m, upper);
  ASSERT_EQ(result.eigenvalues.size(), 25);
  for (int j = 0; j < 25; ++j) {
    EXPECT_NEAR(result.eigenvalues(j), reference.eigenvalues()(j),
                kDenseEigenTolerance * reference.eigenvalues()(n - 1));
    const Eigen::VectorXd x = result.eigenvectors.col(j);
    EXPECT_NEAR((k * x - result.eigenvalues(j) * m * x).norm(), 0.0,
                kDenseEigenTolerance * k.norm());
    EXPECT_NEAR(x.dot(m * x), 1.0, kDenseEigenTolerance);
  }
  EXPECT_NEAR((result.eigenvectors.transpose() * m * result.eigenvectors -
               Eigen::MatrixXd::Identity(25, 25))
                  .cwiseAbs()
                  .maxCoeff(),
              0.0, kDenseEigenTolerance);
}

TEST(GeneralizedSymmetricEigen, SpringMassChainClosedForm) {
  // Fixed-fixed chain of n unit masses and unit springs: w_j = 4 sin^2(j pi / (2 (n + 1))).
  const int n = 40;
  Eigen::MatrixXd k = 2 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) k(i, i + 1) = k(i + 1, i) = -1;
  const SymmetricEigenResult result =
      GeneralizedSymmetricEigen(k, Eigen::MatrixXd::Identity(n, n), 1.0);
  auto exact = [n](int j) {
    return 4 * std::pow(std::sin(j * std::numbers::pi / (2 * (n + 1))), 2);
  };
  int expected = 0;
  while (exact(expected + 1) <= 1.0) ++expected;
  ASSERT_EQ(result.eigenvalues.size(), expected);
  for (int j = 0; j < expected; ++j) EXPECT_NEAR(result.eigenvalues(j), exact(j + 1), 1e-14);
}

TEST(GeneralizedSymmetricEigen, RejectsAnIndefiniteMass) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(3, 3);
  m(1, 1) = -1;
  EXPECT_ANY_THROW(GeneralizedSymmetricEigen(Eigen::MatrixXd::Identity(3, 3), m, 10.0));
}

TEST(RealEigen, EigenpairsOfADampedStateMatrix) {
  // A damped 30-DOF state matrix: complex pairs and, from strong damping, real eigenvalues.
  const int m = 30;
  const Eigen::MatrixXd damping = RandomSymmetricPositive(m, 3) * 0.2;
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  state.topRightCorner(m, m).setIdentity();
  state.bottomLeftCorner(m, m).diagonal() = -Eigen::VectorXd::LinSpaced(m, 1.0, 400.0);
  state.bottomRightCorner(m, m) = -damping;
  const RealEigenResult result = RealEigen(state);
  const Eigen::MatrixXcd complex_state = state.cast<std::complex<double>>();
  int pairs = 0;
  for (int j = 0; j < 2 * m; ++j) {
    const Eigen::VectorXcd v = result.eigenvectors.col(j);
    EXPECT_NEAR(v.norm(), 1.0, kDenseEigenTolerance);
    EXPECT_NEAR((complex_state * v - result.eigenvalues(j) * v).norm(), 0.0,
                kDenseEigenTolerance * state.norm());
    if (result.eigenvalues(j).imag() > 0) ++pairs;
  }
  // The same spectrum as Eigen's real Schur (an independent implementation).
  const Eigen::EigenSolver<Eigen::MatrixXd> reference(state, false);
  for (int j = 0; j < 2 * m; ++j) {
    double nearest = INFINITY;
    for (int k = 0; k < 2 * m; ++k)
      nearest = std::min(nearest, std::abs(reference.eigenvalues()(k) - result.eigenvalues(j)));
    EXPECT_LT(nearest, kDenseEigenTolerance * state.norm());
  }
  EXPECT_GT(pairs, 0);
}

TEST(RealTimesComplex, MatchesEigensProduct) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(37, 23);
  const Eigen::MatrixXcd b = Eigen::MatrixXcd::Random(23, 11);
  const Eigen::MatrixXcd reference = a.cast<std::complex<double>>() * b;
  EXPECT_LT((RealTimesComplex(a, b) - reference).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(BlasLibrary, NamesTheLibraryThatServesLapack) {
  // The test binary links LAPACK, so some loaded library provides dgemm.
  EXPECT_NE(BlasLibrary(), "");
}

}  // namespace
}  // namespace wt
