// SupportLaw (track/support_law.h) against its definition: each law's force and derivatives
// against central finite differences away from the kinks, the gap's dead zone, the one-sided
// damper that never pulls, the table's interpolation and extrapolation, the bilinear knee.
#include "track/support_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace wt {
namespace {

// The laws are piecewise linear in compression and rate, so a central difference away from a
// kink is exact but for round-off: eps |N| / h ~ 2e-16 * 1e6 N / 1e-9 m ~ 0.2 N/m against
// slopes ~1e8 N/m (2e-6 N s/m against 45e3 N s/m with the rate step), i.e. <= 1e-9 relative;
// 1e-7 leaves room and still catches a wrong slope.
constexpr double kLawStep = 1e-9;      // m, the compression step (the kinks are >= 5e-5 m away)
constexpr double kLawRateStep = 1e-4;  // m/s, the rate step (k s + c r stays far from 0)
constexpr double kDerivativeTolerance = 1e-7;  // relative to the slope's scale
// Values computed by the same few products in another order: a few ulps of forces <= 1e6 N.
constexpr double kForceTolerance = 1e-8;  // N

constexpr double kStiffness = 140e6;  // N/m, the paper's pad
constexpr double kDamping = 45e3;     // N s/m

SupportLaw Law(SupportLawKind kind, double gap = 0.0) {
  SupportLaw law;
  law.kind = kind;
  law.stiffness = kStiffness;
  law.damping = kDamping;
  law.gap = gap;
  if (kind == SupportLawKind::kBilinear) {
    law.knee = 0.5e-3;
    law.stiffness_beyond_knee = 3 * kStiffness;
  }
  if (kind == SupportLawKind::kTable) {
    law.table_compression = {0.2e-3, 0.5e-3, 1.0e-3};
    law.table_force = {20e3, 80e3, 250e3};
  }
  return law;
}

// dN/dcompression and dN/drate of `law` at (d, r) against central differences.
void ExpectDerivativesMatchDifferences(const SupportLaw& law, double d, double r) {
  double dn_dd = 0.0, dn_dr = 0.0;
  law.Force(d, r, &dn_dd, &dn_dr);
  const double fd_dd = (law.Force(d + kLawStep, r, nullptr, nullptr) -
                        law.Force(d - kLawStep, r, nullptr, nullptr)) /
                       (2 * kLawStep);
  const double fd_dr = (law.Force(d, r + kLawRateStep, nullptr, nullptr) -
                        law.Force(d, r - kLawRateStep, nullptr, nullptr)) /
                       (2 * kLawRateStep);
  EXPECT_NEAR(dn_dd, fd_dd, kDerivativeTolerance * kStiffness) << "d = " << d << ", rate = " << r;
  EXPECT_NEAR(dn_dr, fd_dr, kDerivativeTolerance * kDamping) << "d = " << d << ", rate = " << r;
}

TEST(SupportLaw, DerivativesMatchFiniteDifferencesAwayFromKinks) {
  struct Point {
    double compression, rate;
  };
  // Compressions inside segments for both gaps (kinks at s = 0, 0.2, 0.5, 1 mm; s = d - gap),
  // rates of both signs.
  const std::vector<Point> points = {{-0.3e-3, 0.01}, {0.1e-3, -0.02}, {0.3e-3, 0.05},
                                     {0.7e-3, -0.01}, {1.4e-3, 0.03},  {2.5e-3, 0.0}};
  for (SupportLawKind kind : {SupportLawKind::kLinear, SupportLawKind::kTensionless,
                              SupportLawKind::kBilinear, SupportLawKind::kTable}) {
    for (double gap : {0.0, 0.15e-3}) {
      SCOPED_TRACE(testing::Message() << "kind " << static_cast<int>(kind) << ", gap " << gap);
      const SupportLaw law = Law(kind, gap);
      for (const Point& p : points) ExpectDerivativesMatchDifferences(law, p.compression, p.rate);
    }
  }
}

TEST(SupportLaw, LinearIsThePapersSpringAndDamperBothWays) {
  const SupportLaw law = Law(SupportLawKind::kLinear);
  EXPECT_FALSE(law.nonlinear());
  EXPECT_FALSE(law.one_sided());
  for (double d : {-1e-3, 0.0, 2e-3})
    for (double r : {-0.1, 0.2})
      EXPECT_NEAR(law.Force(d, r, nullptr, nullptr), kStiffness * d + kDamping * r,
                  kForceTolerance);
}

TEST(SupportLaw, GapGivesNoForceWhileCompressionIsWithinIt) {
  const double gap = 0.4e-3;
  for (SupportLawKind kind : {SupportLawKind::kLinear, SupportLawKind::kTensionless}) {
    const SupportLaw law = Law(kind, gap);
    EXPECT_TRUE(law.one_sided());
    EXPECT_TRUE(law.nonlinear());
    // Open, up to and including the closing point, whatever the rate: exactly zero.
    for (double d : {-1e-3, 0.0, 0.2e-3, gap}) {
      for (double r : {-0.5, 0.0, 0.5}) {
        double dn_dd = 1.0, dn_dr = 1.0;
        EXPECT_EQ(law.Force(d, r, &dn_dd, &dn_dr), 0.0) << d;
        EXPECT_EQ(dn_dd, 0.0);
        EXPECT_EQ(dn_dr, 0.0);
      }
    }
    // Closed: the linear element on the compression beyond the gap.
    const double d = gap + 0.3e-3, r = 0.01;
    EXPECT_NEAR(law.Force(d, r, nullptr, nullptr), kStiffness * (d - gap) + kDamping * r,
                kForceTolerance);
  }
}

TEST(SupportLaw, OneSidedDamperNeverPulls) {
  // In contact (s > 0) but separating fast enough that k s + c ds/dt < 0: the element lets go.
  const SupportLaw law = Law(SupportLawKind::kTensionless);
  const double d = 0.1e-3;
  const double pulling_rate = -2.0 * kStiffness * d / kDamping;  // k s + c r = -k s
  double dn_dd = 1.0, dn_dr = 1.0;
  EXPECT_EQ(law.Force(d, pulling_rate, &dn_dd, &dn_dr), 0.0);
  EXPECT_EQ(dn_dd, 0.0);
  EXPECT_EQ(dn_dr, 0.0);
  // The same state with a slower separation still pushes, with the damper's share.
  const double slow_rate = -0.5 * kStiffness * d / kDamping;
  EXPECT_NEAR(law.Force(d, slow_rate, &dn_dd, &dn_dr), 0.5 * kStiffness * d, kForceTolerance);
  EXPECT_EQ(dn_dd, kStiffness);
  EXPECT_EQ(dn_dr, kDamping);
  // Tensionless without gap: nothing in tension even with a closing rate.
  EXPECT_EQ(law.Force(-0.1e-3, 1.0, nullptr, nullptr), 0.0);
  // The two-sided linear law does pull there.
  EXPECT_LT(Law(SupportLawKind::kLinear).Force(d, pulling_rate, nullptr, nullptr), 0.0);
}

TEST(SupportLaw, TableInterpolatesThroughOriginAndPoints) {
  const SupportLaw law = Law(SupportLawKind::kTable);
  EXPECT_TRUE(law.nonlinear());
  EXPECT_FALSE(law.one_sided());  // no gap: the table extends into tension
  double slope = 0.0;
  EXPECT_EQ(law.Spring(0.0, &slope), 0.0);
  EXPECT_NEAR(slope, 20e3 / 0.2e-3, kDerivativeTolerance * kStiffness);
  for (size_t i = 0; i < law.table_compression.size(); ++i)
    EXPECT_NEAR(law.Spring(law.table_compression[i], nullptr), law.table_force[i], kForceTolerance);
  // Midpoints of the segments: the mean of their ends.
  EXPECT_NEAR(law.Spring(0.1e-3, nullptr), 10e3, kForceTolerance);
  EXPECT_NEAR(law.Spring(0.35e-3, &slope), 50e3, kForceTolerance);
  EXPECT_NEAR(slope, 60e3 / 0.3e-3, kDerivativeTolerance * kStiffness);
  EXPECT_NEAR(law.Spring(0.75e-3, nullptr), 165e3, kForceTolerance);
  // Below 0 by the first segment's slope, beyond the last point by the last segment's.
  EXPECT_NEAR(law.Spring(-0.1e-3, &slope), -10e3, kForceTolerance);
  EXPECT_NEAR(slope, 20e3 / 0.2e-3, kDerivativeTolerance * kStiffness);
  const double last_slope = 170e3 / 0.5e-3;
  EXPECT_NEAR(law.Spring(3e-3, &slope), 250e3 + last_slope * 2e-3, kForceTolerance);
  EXPECT_NEAR(slope, last_slope, kDerivativeTolerance * kStiffness);
  // Force adds the damper.
  EXPECT_NEAR(law.Force(0.35e-3, 0.1, nullptr, nullptr), 50e3 + kDamping * 0.1, kForceTolerance);
}

TEST(SupportLaw, TableWithOnePointIsLinearThroughIt) {
  SupportLaw law = Law(SupportLawKind::kTable);
  law.table_compression = {1e-3};
  law.table_force = {90e3};
  double slope = 0.0;
  EXPECT_NEAR(law.Spring(2.5e-3, &slope), 225e3, kForceTolerance);
  EXPECT_NEAR(slope, 90e6, kDerivativeTolerance * kStiffness);
  EXPECT_NEAR(law.Spring(0.4e-3, nullptr), 36e3, kForceTolerance);
}

TEST(SupportLaw, BilinearIsContinuousAtTheKnee) {
  const SupportLaw law = Law(SupportLawKind::kBilinear);
  const double knee = law.knee;
  double below = 0.0, above = 0.0;
  const double left = law.Spring(knee - kLawStep, &below);
  const double right = law.Spring(knee + kLawStep, &above);
  EXPECT_EQ(below, kStiffness);
  EXPECT_EQ(above, 3 * kStiffness);
  // The jump across 2 kLawStep is the slopes' share alone: no step in the force.
  EXPECT_NEAR(right - left, (below + above) * kLawStep, kForceTolerance);
  EXPECT_NEAR(law.Spring(knee, nullptr), kStiffness * knee, kForceTolerance);
  EXPECT_NEAR(law.Spring(2 * knee, nullptr), kStiffness * knee + 3 * kStiffness * knee,
              kForceTolerance);
  // Two-sided: linear in tension.
  EXPECT_NEAR(law.Force(-knee, 0.0, nullptr, nullptr), -kStiffness * knee, kForceTolerance);
}

TEST(SupportLaw, OfSupportParamsPicksTheLayersValues) {
  SupportParams p;
  p.pad_gap = 1e-4;
  p.pad_law = SupportLawKind::kBilinear;
  p.pad_knee = 2e-4;
  p.pad_stiffness_beyond_knee = 5e8;
  p.ballast_gap = {0.0, 2e-4, 0.0, 3e-4};
  p.ballast_law = {SupportLawKind::kLinear, SupportLawKind::kLinear, SupportLawKind::kTensionless,
                   SupportLawKind::kLinear};
  const SupportLaw pad = SupportLawOf(p, -1);
  EXPECT_EQ(pad.kind, SupportLawKind::kBilinear);
  EXPECT_EQ(pad.stiffness, p.pad_stiffness);
  EXPECT_EQ(pad.damping, p.pad_damping);
  EXPECT_EQ(pad.gap, 1e-4);
  EXPECT_EQ(pad.knee, 2e-4);
  EXPECT_EQ(pad.stiffness_beyond_knee, 5e8);
  const int layers = 3;
  for (int layer = 0; layer <= layers; ++layer) {
    const SupportLaw law = SupportLawOf(p, layer);
    EXPECT_EQ(law.stiffness, p.ballast_stiffness[layer]);
    EXPECT_EQ(law.damping, p.ballast_damping[layer]);
    EXPECT_EQ(law.gap, p.ballast_gap[layer]);
    EXPECT_EQ(law.kind, p.ballast_law[layer]);
  }
  EXPECT_FALSE(SupportLawOf(p, 0).nonlinear());
  EXPECT_TRUE(SupportLawOf(p, 1).nonlinear());
  EXPECT_TRUE(SupportLawOf(p, 2).nonlinear());
  EXPECT_TRUE(SupportLawOf(p, 3).nonlinear());
  // Empty ballast lists: the paper's linear springs.
  EXPECT_FALSE(SupportLawOf(SupportParams{}, 0).nonlinear());
  EXPECT_EQ(SupportElementName(-1, layers), "pad");
  EXPECT_EQ(SupportElementName(0, layers), "ballast1");
  EXPECT_EQ(SupportElementName(2, layers), "ballast3");
  EXPECT_EQ(SupportElementName(3, layers), "subgrade");
}

}  // namespace
}  // namespace wt
