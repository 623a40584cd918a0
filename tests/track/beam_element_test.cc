// Element-level checks of the Hermite beam element against exact integrals of polynomial
// fields: the element interpolates cubics exactly, so every energy of a field of degree <= 3 is
// reproduced to round-off.
#include "track/beam_element.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace wt {
namespace {

constexpr double kLength = 0.05435;  // m, one element of the paper mesh
constexpr double kEi = 206e9 * 3.54e-5;
constexpr double kMassPerLength = 65.0;
constexpr double kAxialForce = 1.3e6;  // N, a tension of the size of a thermal load
// Matrices are sums of ~4 products of O(1) entries scaled once: round-off of a few ulps of the
// largest entry.
constexpr double kRoundOff = 1e-13;

// Nodal DOFs [w1, theta1, w2, theta2] of a polynomial field w(x) = sum c_i x^i on [0, l].
Eigen::Vector4d Nodal(const std::array<double, 4>& c, double l) {
  auto w = [&](double x) { return c[0] + c[1] * x + c[2] * x * x + c[3] * x * x * x; };
  auto dw = [&](double x) { return c[1] + 2 * c[2] * x + 3 * c[3] * x * x; };
  return Eigen::Vector4d(w(0), dw(0), w(l), dw(l));
}

double Scale(const Eigen::Matrix4d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(TrackBeamElement, MatricesAreSymmetric) {
  for (const Eigen::Matrix4d& m :
       {BendingStiffness(kEi, kLength), GeometricStiffness(kAxialForce, kLength),
        ConsistentMatrix(kMassPerLength, kLength)}) {
    EXPECT_LE((m - m.transpose()).cwiseAbs().maxCoeff(), kRoundOff * Scale(m));
  }
}

TEST(TrackBeamElement, RigidBodyModesHaveNoBendingEnergy) {
  const Eigen::Matrix4d k = BendingStiffness(kEi, kLength);
  const Eigen::Vector4d translation = Nodal({1, 0, 0, 0}, kLength);          // [1, 0, 1, 0]
  const Eigen::Vector4d rotation = Nodal({-kLength / 2, 1, 0, 0}, kLength);  // [-l/2, 1, l/2, 1]
  const double scale = Scale(k);
  EXPECT_LE((k * translation).cwiseAbs().maxCoeff(), kRoundOff * scale);
  EXPECT_LE((k * rotation).cwiseAbs().maxCoeff(), kRoundOff * scale);
  // The geometric stiffness sees slope, not translation.
  const Eigen::Matrix4d g = GeometricStiffness(kAxialForce, kLength);
  EXPECT_LE((g * translation).cwiseAbs().maxCoeff(), kRoundOff * Scale(g));
}

TEST(TrackBeamElement, EnergiesOfPolynomialFieldsAreExact) {
  const double l = kLength;
  // Bending: w = x^2/2 -> w'' = 1, integral EI (w'')^2 = EI l; w = x^3 -> integral 36 EI x^2 =
  // 12 EI l^3.
  const Eigen::Matrix4d k = BendingStiffness(kEi, l);
  const Eigen::Vector4d curvature = Nodal({0, 0, 0.5, 0}, l), cubic = Nodal({0, 0, 0, 1}, l);
  EXPECT_NEAR(curvature.dot(k * curvature), kEi * l, kRoundOff * kEi * l);
  EXPECT_NEAR(cubic.dot(k * cubic), 12 * kEi * l * l * l, kRoundOff * 12 * kEi * l * l * l);
  // Axial force: w = x -> integral F (w')^2 = F l; w = x^2 -> integral 4 F x^2 = 4 F l^3 / 3.
  const Eigen::Matrix4d g = GeometricStiffness(kAxialForce, l);
  const Eigen::Vector4d slope = Nodal({0, 1, 0, 0}, l), square = Nodal({0, 0, 1, 0}, l);
  EXPECT_NEAR(slope.dot(g * slope), kAxialForce * l, kRoundOff * kAxialForce * l);
  EXPECT_NEAR(square.dot(g * square), 4 * kAxialForce * l * l * l / 3,
              kRoundOff * kAxialForce * l * l * l);
  // Consistent mass: translation -> m l (the element's mass); w = x -> m l^3 / 3;
  // w = x^3 -> m l^7 / 7.
  const Eigen::Matrix4d m = ConsistentMatrix(kMassPerLength, l);
  const Eigen::Vector4d translation = Nodal({1, 0, 0, 0}, l);
  EXPECT_NEAR(translation.dot(m * translation), kMassPerLength * l, kRoundOff * kMassPerLength * l);
  EXPECT_NEAR(slope.dot(m * slope), kMassPerLength * l * l * l / 3,
              kRoundOff * kMassPerLength * l * l * l);
  EXPECT_NEAR(cubic.dot(m * cubic), kMassPerLength * std::pow(l, 7) / 7,
              kRoundOff * kMassPerLength * std::pow(l, 7));
  // Mixed term (translation against x): integral m x = m l^2 / 2.
  EXPECT_NEAR(translation.dot(m * slope), kMassPerLength * l * l / 2,
              kRoundOff * kMassPerLength * l * l);
}

TEST(TrackBeamElement, HermiteShapesInterpolateNodalValuesAndSlopes) {
  const HermiteShape start = EvaluateHermite(0.0, kLength), end = EvaluateHermite(1.0, kLength);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(start.value[i], i == 0 ? 1.0 : 0.0, kRoundOff) << i;
    EXPECT_NEAR(start.slope[i], i == 1 ? 1.0 : 0.0, kRoundOff / kLength) << i;
    EXPECT_NEAR(end.value[i], i == 2 ? 1.0 : 0.0, kRoundOff) << i;
    EXPECT_NEAR(end.slope[i], i == 3 ? 1.0 : 0.0, kRoundOff / kLength) << i;
  }
}

TEST(TrackBeamElement, HermiteShapesReproduceACubic) {
  const std::array<double, 4> c = {2e-4, -3e-3, 0.7, -4.1};  // m, -, 1/m, 1/m^2
  const Eigen::Vector4d q = Nodal(c, kLength);
  for (double xi : {0.0, 0.137, 0.5, 0.81, 1.0}) {
    const double x = xi * kLength;
    const HermiteShape s = EvaluateHermite(xi, kLength);
    const double w = c[0] + c[1] * x + c[2] * x * x + c[3] * x * x * x;
    const double dw = c[1] + 2 * c[2] * x + 3 * c[3] * x * x;
    // Products of O(1) shapes with the nodal values: round-off relative to max |q|.
    EXPECT_NEAR(s.value.dot(q), w, kRoundOff * q.cwiseAbs().maxCoeff()) << xi;
    EXPECT_NEAR(s.slope.dot(q), dw, kRoundOff * q.cwiseAbs().maxCoeff() / kLength) << xi;
  }
}

}  // namespace
}  // namespace wt
