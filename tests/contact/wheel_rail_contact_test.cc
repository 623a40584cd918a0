// The wheel-rail contact built from its own parameters (no case), against eq. (8).
#include "contact/wheel_rail_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "contact/hertz_law.h"

namespace wt {
namespace {

TEST(WheelRailContact, PointContactOfARoundWheelIsHertzAndOutlivesItsParams) {
  const RailParams rail;
  const TrackParams track_params;
  const TrackModel track(rail, track_params);
  const WheelParams wheel;  // round: no defect
  ASSERT_EQ(wheel.defect.type, DefectType::kNone);
  const WheelProfile profile(wheel.radius, wheel.defect, wheel.harmonics);
  const RailIrregularity irregularity{IrregularityParams{}};
  std::unique_ptr<WheelRailContact> contact;
  {
    // A temporary: the contact must keep its own copy.
    WheelRailContactParams params;
    params.contact.model = ContactModel::kPoint;
    params.wheel = wheel;
    params.rail = rail;
    params.speed = 60 / 3.6;
    params.start_position = 4.0;
    params.duration = 0.01;
    contact =
        std::make_unique<WheelRailContact>(params, track, track.dof_count(), profile, irregularity);
  }
  contact->set_static(true);
  contact->BeginStep(0.0);
  const auto dofs = contact->dofs();
  const auto m = static_cast<Eigen::Index>(dofs.size());
  const int w = contact->wheel_local_index();
  EXPECT_EQ(dofs[w], track.dof_count());

  // The wheel pressed 0.1 mm into a straight, undeflected rail: F = k delta^1.5 (eq. 8).
  const double delta = 1e-4;
  LocalNonlinearity::LocalVector u = LocalNonlinearity::LocalVector::Zero(m), v = u, force;
  u(w) = delta;
  LocalNonlinearity::LocalMatrix dforce_du;
  contact->Evaluate(u, v, &force, &dforce_du, nullptr);
  const double k = HertzConstant(rail.youngs_modulus, rail.poisson_ratio, wheel.youngs_modulus,
                                 wheel.poisson_ratio, wheel.radius);
  const double expected = k * delta * std::sqrt(delta);
  // The round profile's radius at the bottom is R to round-off (~1e-16 m against 1e-4 m).
  constexpr double kProfileRoundOff = 1e-10;
  // On the wheel the force pushes up (negative, f_const's sign); the dforce_du convention of
  // second_order_system.h: d force(w) / d u(w) = -dF/d delta.
  EXPECT_NEAR(force(w), -expected, kProfileRoundOff * expected);
  EXPECT_NEAR(dforce_du(w, w), -1.5 * k * std::sqrt(delta), kProfileRoundOff * k);
  // The rail carries the same load downwards: the deflection DOFs' shape values sum to 1.
  double rail_load = 0.0;
  for (Eigen::Index i = 0; i < m; ++i)
    for (int node = 0; node < track.rail_nodes(); ++node)
      if (dofs[i] == track.rail_deflection_dof(node)) rail_load += force(i);
  EXPECT_NEAR(rail_load, expected, kProfileRoundOff * expected);
  EXPECT_EQ(contact->accepted().force, 0.0);  // nothing accepted yet
  contact->AcceptStep();
  EXPECT_NEAR(contact->accepted().force, expected, kProfileRoundOff * expected);
}

}  // namespace
}  // namespace wt
