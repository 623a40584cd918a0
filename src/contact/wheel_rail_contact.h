// Wheel-rail contact as the local nonlinearity of the coupled system (eqs. 7-11).
//
// Geometry (heights up positive, displacements down positive): rays at angles psi_k from the
// downward vertical through the wheel centre meet the wheel surface at radius R_W(theta_k),
// theta_k = theta_bottom(t) + psi_k, so at x_k = x_w + R_k sin(psi_k). The penetration there
// (eq. 7) is
//   delta_k = z_wheel - w(x_k) + dz_R(x_k) - (R_W0 - R_k cos psi_k),
// positive when the bodies overlap. Three models:
//  * point: one ray, psi = 0 (the paper's bottom-point spring); force of eq. (8).
//  * minimum_gap: the eq. (8) force at the ray of largest penetration (the wheel-centre
//    trajectory of Wu & Thompson 2002).
//  * distributed: a bed over all rays, q_k = k_q delta_k^(n - 1/2) D(delta_dot_k) (eqs. 9-11),
//    with k_q = k / (sqrt(2 R) B(n - 1/2)) so that a round wheel gets exactly eq. (8).
// The contact damper C_bg1 (vehicle.contact_damper = "contact") acts in parallel with the
// spring while in contact, on the force-weighted penetration rate, and never pulls.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "contact/contact_params.h"
#include "contact/hertz_law.h"
#include "integration/second_order_system.h"
#include "track/track_model.h"
#include "track/track_params.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_params.h"
#include "wheel/wheel_profile.h"

namespace wt {

// What the contact was at the accepted state of a step (for recording).
struct ContactState {
  double force = 0.0;             // N, total (eq. 11)
  double penetration = 0.0;       // m, largest delta_k (negative: the smallest gap)
  double penetration_rate = 0.0;  // m/s, at that ray
  double contact_length = 0.0;    // m, extent of rays in contact
  double position = 0.0;          // m, force-weighted x of the contact
  double wheel_position = 0.0;    // m, x of the wheel centre
};

// What the contact needs of the case; the contact keeps its own copy.
struct WheelRailContactParams {
  ContactParams contact;
  WheelParams wheel;
  RailParams rail;               // E_R and nu_R, for the Hertz constant (eq. 8)
  double speed = 0.0;            // m/s, V of the wheel centre
  double start_position = 0.0;   // m, x of the wheel centre at t = 0
  double contact_damping = 0.0;  // N s/m, C_bg1 in parallel with the spring; 0: none
  double duration = 0.0;         // s, of the run: the rail the wheel passes (PotentialDofs)
};

class WheelRailContact final : public LocalNonlinearity {
 public:
  // `track`, `profile` and `irregularity` must outlive the contact.
  WheelRailContact(const WheelRailContactParams& params, const TrackModel& track, int wheel_dof,
                   const WheelProfile& profile, const RailIrregularity& irregularity);

  std::vector<int> PotentialDofs() const override;
  void BeginStep(double t) override;
  std::span<const int> dofs() const override { return {dofs_.data(), dofs_.size()}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override;
  void AcceptStep() override;
  // The excitation is smooth while the defect stays out of reach of the rays (defect half
  // angle + the largest |psi| of the rays that matter + a margin of kSmoothMargin of
  // rotation): the time the defect next comes within that reach, or t while it is there. The
  // rays that matter: for a flat on the distributed bed those in contact in the accepted state
  // (a flat only removes material), otherwise all. A rail irregularity or no ray in contact
  // gives no bound (t); a wheel without a defect never ends it (infinity).
  double SmoothUntil(double t) const override;
  static constexpr double kSmoothMargin = 1e-3;  // s of wheel rotation before the reach

  // Static mode: penetration rates are zero (for the static equilibrium).
  void set_static(bool is_static) { static_ = is_static; }
  int wheel_local_index() const { return wheel_local_; }
  const ContactState& accepted() const { return accepted_; }
  // Ray offsets s_k = R_W0 sin psi_k (m) and the accepted load distribution q_k (N/m).
  const std::vector<double>& ray_offsets() const { return offsets_; }
  const std::vector<double>& load_distribution() const { return accepted_q_; }
  double wheel_position(double t) const { return start_position_ + speed_ * t; }
  // Time at which the defect centre passes the bottom, n-th passage (n = 0, 1, ...).
  double defect_passage_time(int n) const;
  double hertz_constant() const { return hertz_constant_; }  // N/m^n, for a straight rail
  double distributed_bed_constant() const { return bed_constant_; }

 private:
  struct Ray {
    double psi, sin_psi, cos_psi;  // rad
    double weight;                 // m, trapezoid weight along s (bed); 1 for a point force
    // Per step:
    double x, x_rate;      // m, m/s
    double gap, gap_rate;  // geometric part of delta and its time derivative
    double stiffness;      // k of eq. (8) at x (point models) or k_q (bed)
    int local[4];          // local indices of the element DOFs (-1: constrained)
    long stamp = -1;       // the step whose geometry the fields above hold
    double gap_bound;      // m, upper bound of gap over all wheel angles (for culling)
    Eigen::Vector4d shape = Eigen::Vector4d::Zero(), shape_slope = Eigen::Vector4d::Zero();
    // Per evaluation:
    double delta, delta_rate, force, total;  // force: elastic; total: with the damper
    double d_delta, d_rate;                  // of the elastic force (weighted)
  };

  // The deepest ray of an evaluation: its penetration and penetration rate.
  struct Deepest {
    double delta = -1e300, rate = 0.0;
    int ray = 0;
  };
  // Evaluate in its parts: the penetrations of the rays that can touch (culling), the elastic
  // forces of eq. (8), and the assembly of the load and its Jacobians (with the damper).
  Deepest Penetrations(const LocalVector& u, const LocalVector& v);
  double PenetrationRate(const Ray& ray, const LocalVector& u, const LocalVector& v) const;
  double RailDeflectionLowerBound(const LocalVector& u) const;
  // Returns the total elastic force; `weighted_rate` = sum of force x penetration rate.
  double ElasticForces(int deepest_ray, double* weighted_rate);
  void Assemble(double elastic_total, double damper, double scale, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv);

  WheelRailContactParams params_;
  const TrackModel& track_;
  const WheelProfile& profile_;
  const RailIrregularity& irregularity_;
  ContactModel model_;
  ContactLaw law_;
  double power_;
  double hertz_constant_, bed_constant_;
  double speed_, start_position_, initial_bottom_angle_, radius_;
  double contact_damping_;
  double defect_half_angle_ = 0.0;  // rad, the defect's extent either side of its centre
  int wheel_dof_;
  bool static_ = false;
  // Ray geometry of the current step, computed on first use.
  void ComputeGeometry(Ray* ray);
  std::vector<Ray> rays_;
  // Rays by decreasing gap_bound: Evaluate stops at the first ray that can be neither in
  // contact nor the deepest (exact culling; all rays when the rail has an irregularity).
  std::vector<int> order_;
  bool cull_ = false;
  std::vector<int> evaluated_;  // rays of the last Evaluate
  long stamp_ = 0;
  double x_wheel_ = 0.0, theta_bottom_ = 0.0;
  double zone_reach_ = 0.0;  // m, farthest ray from the wheel centre along x
  // The zone's elements and the local indices of their DOFs [w1, theta1, w2, theta2].
  int first_element_ = 0;
  std::vector<std::array<int, 4>> element_local_;
  std::vector<double> offsets_;
  std::vector<int> dofs_;
  int wheel_local_ = 0;
  ContactState current_, accepted_;
  std::vector<double> accepted_q_;
  std::vector<int> accepted_rays_;  // the rays evaluated in the accepted state
};

}  // namespace wt
