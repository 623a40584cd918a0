#include "contact/wheel_rail_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "base/errors.h"
#include "track/track_schema.h"

namespace wt {

WheelRailContact::WheelRailContact(const WheelRailContactParams& params, const TrackModel& track,
                                   int wheel_dof, const WheelProfile& profile,
                                   const RailIrregularity& irregularity)
    : params_(params),
      track_(track),
      profile_(profile),
      irregularity_(irregularity),
      model_(params.contact.model),
      wheel_dof_(wheel_dof) {
  const ContactParams& p = params_.contact;
  const WheelParams& wheel = params_.wheel;
  radius_ = wheel.radius;
  law_.exponent = p.exponent;
  law_.damping_slope = 0.75 * (1 - p.restitution * p.restitution) / p.max_penetration_rate;
  hertz_constant_ = p.hertz_constant_mode == HertzConstantMode::kFixed
                        ? p.hertz_constant
                        : HertzConstant(params_.rail.youngs_modulus, params_.rail.poisson_ratio,
                                        wheel.youngs_modulus, wheel.poisson_ratio, radius_);
  const double bed_power = p.exponent - 0.5;
  bed_constant_ = hertz_constant_ / (std::sqrt(2 * radius_) * BedIntegral(bed_power));
  power_ = model_ == ContactModel::kDistributed ? bed_power : p.exponent;
  speed_ = params_.speed;
  start_position_ = params_.start_position;
  initial_bottom_angle_ = -wheel.defect_angle;
  contact_damping_ = params_.contact_damping;

  const int count = model_ == ContactModel::kPoint ? 1 : p.points;
  const double half_width = p.zone_half_width;
  for (int k = 0; k < count; ++k) {
    const double s = count == 1 ? 0.0 : -half_width + 2 * half_width * k / (count - 1);
    Ray ray{};
    ray.psi = std::asin(s / radius_);
    ray.sin_psi = std::sin(ray.psi);
    ray.cos_psi = std::cos(ray.psi);
    // Trapezoid weight along s for the bed; a point force for the single-point models.
    ray.weight = model_ != ContactModel::kDistributed
                     ? 1.0
                     : 2 * half_width / (count - 1) * ((k == 0 || k == count - 1) ? 0.5 : 1.0);
    rays_.push_back(ray);
    offsets_.push_back(s);
  }
  accepted_q_.assign(rays_.size(), 0.0);
  evaluated_.reserve(rays_.size());
  accepted_rays_.reserve(rays_.size());
  dofs_.reserve(kMaxDofs);
  // gap = dz - (R_W0 - R cos psi) <= -(R_W0 - R_max cos psi) without an irregularity.
  const double max_radius = profile_.max_radius(wheel.profile);
  for (Ray& ray : rays_) ray.gap_bound = -(radius_ - max_radius * ray.cos_psi);
  order_.resize(rays_.size());
  for (size_t k = 0; k < rays_.size(); ++k) order_[k] = static_cast<int>(k);
  std::stable_sort(order_.begin(), order_.end(),
                   [this](int a, int b) { return rays_[a].gap_bound > rays_[b].gap_bound; });
  cull_ = irregularity_.is_none();
  zone_reach_ = half_width * std::max(1.0, max_radius / radius_);
  const WheelDefect& defect = wheel.defect;
  switch (defect.type) {
    case DefectType::kNone:
      defect_half_angle_ = 0.0;
      break;
    case DefectType::kChordFlat:
      defect_half_angle_ = std::asin(std::min(1.0, defect.length / (2 * radius_)));
      break;
    case DefectType::kHaversineFlat:
      defect_half_angle_ = defect.length / (2 * radius_);
      break;
    case DefectType::kTable:
      // A table whose ends do not return to the round wheel wraps around: everywhere.
      defect_half_angle_ =
          defect.table_deviation.front() != 0.0 || defect.table_deviation.back() != 0.0
              ? std::numbers::pi
              : std::max(std::abs(defect.table_angle.front()), std::abs(defect.table_angle.back()));
      break;
  }
}

double WheelRailContact::SmoothUntil(double t) const {
  if (!irregularity_.is_none() || static_ || !(speed_ > 0)) return t;
  if (params_.wheel.defect.type == DefectType::kNone)
    return std::numeric_limits<double>::infinity();
  // Ray k meets material angle theta_bottom(t) + psi_k; the defect covers |theta| <
  // defect_half_angle_ (mod 2 pi), so it is within reach while |theta_bottom| < reach.
  const double rate = speed_ / radius_;
  // A flat only removes material: on the distributed bed a ray out of contact stays out as the
  // flat comes, so the reach is that of the rays in contact; otherwise (the deepest ray of
  // minimum_gap, a table that may add material) every ray's.
  const bool removes_only = params_.wheel.defect.type == DefectType::kChordFlat ||
                            params_.wheel.defect.type == DefectType::kHaversineFlat;
  const bool contact_rays = removes_only && model_ == ContactModel::kDistributed;
  double zone = 0.0;
  bool touching = !contact_rays;
  for (size_t k = 0; k < rays_.size(); ++k)
    if (!contact_rays || accepted_q_[k] > 0.0) {
      zone = std::max(zone, std::abs(rays_[k].psi));
      touching = true;
    }
  if (!touching) return t;  // contact lost: no bound
  const double reach = defect_half_angle_ + zone + rate * kSmoothMargin;
  const double two_pi = 2 * std::numbers::pi;
  if (reach >= std::numbers::pi) return t;
  const double phase = std::remainder(initial_bottom_angle_ + rate * t, two_pi);  // [-pi, pi]
  if (std::abs(phase) < reach) return t;
  const double to_go = phase < -reach ? -reach - phase : two_pi - reach - phase;
  return t + to_go / rate;
}

std::vector<int> WheelRailContact::PotentialDofs() const {
  const double margin = params_.contact.zone_half_width + track_.element_length();
  const double x_min = start_position_ - margin;
  const double x_max = wheel_position(params_.duration) + margin;
  std::vector<int> result{wheel_dof_};
  int first, last;
  double xi;
  track_.Locate(std::max(x_min, 0.0), &first, &xi);
  track_.Locate(std::min(x_max, track_.rail_length()), &last, &xi);
  for (int e = first; e <= last; ++e)
    for (int dof : track_.element_dofs(e))
      if (dof >= 0) result.push_back(dof);
  std::sort(result.begin(), result.end());
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

double WheelRailContact::defect_passage_time(int n) const {
  // theta_bottom(t) = initial + V t / R reaches 2 pi n.
  return (2 * std::numbers::pi * n - initial_bottom_angle_) * radius_ / speed_;
}

void WheelRailContact::BeginStep(double t) {
  x_wheel_ = wheel_position(t);
  theta_bottom_ = initial_bottom_angle_ + speed_ * t / radius_;
  ++stamp_;
  for (int k : evaluated_) rays_[k].force = rays_[k].total = 0.0;
  evaluated_.clear();
  // The local DOFs: the wheel, then the DOFs of the elements the rays can reach, in order.
  dofs_.clear();
  dofs_.push_back(wheel_dof_);
  wheel_local_ = 0;
  auto local_index = [this](int dof) {
    if (dof < 0) return -1;
    for (size_t i = 0; i < dofs_.size(); ++i)
      if (dofs_[i] == dof) return static_cast<int>(i);
    WT_CHECK(dofs_.size() < static_cast<size_t>(kContactDofBudget),
             "contact zone spans too many DOFs");
    dofs_.push_back(dof);
    return static_cast<int>(dofs_.size() - 1);
  };
  int first, last;
  double xi;
  const bool single = rays_.size() == 1;
  track_.Locate(single ? x_wheel_ : x_wheel_ - zone_reach_, &first, &xi);
  track_.Locate(single ? x_wheel_ : x_wheel_ + zone_reach_, &last, &xi);
  first_element_ = first;
  element_local_.resize(last - first + 1);
  for (int e = first; e <= last; ++e) {
    const auto element_dofs = track_.element_dofs(e);
    for (int i = 0; i < 4; ++i) element_local_[e - first][i] = local_index(element_dofs[i]);
  }
  current_.wheel_position = x_wheel_;
  if (!cull_)
    for (Ray& ray : rays_) ComputeGeometry(&ray);
}

void WheelRailContact::ComputeGeometry(Ray* ray_pointer) {
  Ray& ray = *ray_pointer;
  if (ray.stamp == stamp_) return;
  ray.stamp = stamp_;
  const double angular_rate = speed_ / radius_;
  const bool point_law = model_ != ContactModel::kDistributed;
  double r, r_slope;
  profile_.Evaluate(params_.wheel.profile, theta_bottom_ + ray.psi, &r, &r_slope);
  const double sin_psi = ray.sin_psi, cos_psi = ray.cos_psi;
  ray.x = x_wheel_ + r * sin_psi;
  ray.x_rate = speed_ + r_slope * angular_rate * sin_psi;
  double height = 0.0, slope = 0.0;
  double stiffness = point_law ? hertz_constant_ : bed_constant_;
  if (!irregularity_.is_none()) {
    const IrregularitySample sample = irregularity_.Evaluate(ray.x);
    height = sample.height;
    slope = sample.slope;
    if (point_law && params_.contact.hertz_constant_mode == HertzConstantMode::kFromRadius) {
      // 1/R = 1/R_R + 1/R_W (eq. 8), kept within [R_W/10, 10 R_W] (conformal dips).
      const double inverse =
          std::clamp(irregularity_.InverseRadius(ray.x) + 1 / radius_, 0.1 / radius_, 10 / radius_);
      stiffness =
          HertzConstant(params_.rail.youngs_modulus, params_.rail.poisson_ratio,
                        params_.wheel.youngs_modulus, params_.wheel.poisson_ratio, 1 / inverse);
    }
  }
  ray.stiffness = stiffness;
  ray.gap = height - (radius_ - r * cos_psi);
  ray.gap_rate = slope * ray.x_rate + r_slope * angular_rate * cos_psi;
  int element;
  double xi;
  track_.Locate(ray.x, &element, &xi);
  const HermiteShape shape = EvaluateHermite(xi, track_.element_length());
  ray.shape = shape.value;
  ray.shape_slope = shape.slope;
  const int slot = element - first_element_;
  WT_CHECK(slot >= 0 && slot < static_cast<int>(element_local_.size()),
           "a contact ray left the contact zone");
  for (int i = 0; i < 4; ++i) ray.local[i] = element_local_[slot][i];
}

double WheelRailContact::PenetrationRate(const Ray& ray, const LocalVector& u,
                                         const LocalVector& v) const {
  if (static_) return 0.0;
  double w_rate = 0.0, w_slope = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (ray.local[i] < 0) continue;
    w_rate += ray.shape[i] * v(ray.local[i]);
    w_slope += ray.shape_slope[i] * u(ray.local[i]);
  }
  return v(wheel_local_) - w_rate - ray.x_rate * w_slope + ray.gap_rate;
}

double WheelRailContact::RailDeflectionLowerBound(const LocalVector& u) const {
  // On a Hermite element |w - (the nodal values' hull)| <= 4/27 l (|theta_1| + |theta_2|).
  double w_min = 1e300, theta_max = 0.0;
  for (const auto& local : element_local_) {
    for (int i : {0, 2}) w_min = std::min(w_min, local[i] >= 0 ? u(local[i]) : 0.0);
    for (int i : {1, 3})
      theta_max = std::max(theta_max, local[i] >= 0 ? std::abs(u(local[i])) : 0.0);
  }
  return w_min - 8.0 / 27.0 * track_.element_length() * theta_max;
}

WheelRailContact::Deepest WheelRailContact::Penetrations(const LocalVector& u,
                                                         const LocalVector& v) {
  const double z = u(wheel_local_);
  Deepest deepest;
  // A lower bound of the rail deflection over the zone, for the culling.
  const double w_low = cull_ ? RailDeflectionLowerBound(u) : 0.0;
  for (int k : evaluated_) rays_[k].force = rays_[k].total = 0.0;
  evaluated_.clear();
  // Penetrations (eq. 7) first; the rates only where they are used (active rays and the
  // deepest).
  for (const int k : order_) {
    Ray& ray = rays_[k];
    // delta_k <= z - w_low + gap_bound: stop when no ray left can touch or be the deepest.
    if (cull_ && z - w_low + ray.gap_bound <= std::min(0.0, deepest.delta)) break;
    ComputeGeometry(&ray);
    evaluated_.push_back(k);
    double w = 0.0;
    for (int i = 0; i < 4; ++i)
      if (ray.local[i] >= 0) w += ray.shape[i] * u(ray.local[i]);
    ray.delta = z - w + ray.gap;
    if (ray.delta > deepest.delta) {
      deepest.delta = ray.delta;
      deepest.ray = k;
    }
    ray.delta_rate = ray.delta > 0.0 ? PenetrationRate(ray, u, v) : 0.0;
  }
  if (!rays_.empty()) {
    Ray& ray = rays_[deepest.ray];
    if (ray.delta <= 0.0) ray.delta_rate = PenetrationRate(ray, u, v);
    deepest.rate = ray.delta_rate;
  }
  return deepest;
}

double WheelRailContact::ElasticForces(int deepest_ray, double* weighted_rate) {
  // Elastic (eq. 8 with D) force of each active ray, and the force-weighted rate.
  double elastic_total = 0.0;
  *weighted_rate = 0.0;
  const bool single = model_ != ContactModel::kDistributed;
  for (const int k : evaluated_) {
    Ray& ray = rays_[k];
    ray.force = 0.0;
    ray.total = 0.0;
    if (single && k != deepest_ray) continue;
    if (ray.delta <= 0.0) continue;
    double d_delta, d_rate;
    ray.force = ray.weight *
                law_.Force(ray.stiffness, power_, ray.delta, ray.delta_rate, &d_delta, &d_rate);
    ray.d_delta = ray.weight * d_delta;
    ray.d_rate = static_ ? 0.0 : ray.weight * d_rate;
    elastic_total += ray.force;
    *weighted_rate += ray.force * ray.delta_rate;
  }
  return elastic_total;
}

void WheelRailContact::Assemble(double elastic_total, double damper, double scale,
                                LocalVector* force, LocalMatrix* dforce_du,
                                LocalMatrix* dforce_dv) {
  const int m = static_cast<int>(dofs_.size());
  double extent_min = 1e300, extent_max = -1e300, moment = 0.0;
  // Local load vector b_k of a ray: +N on the rail DOFs, -1 on the wheel; delta = -b.u + gap.
  // Each b_k and d_k (d rate / du = -d) has at most five non-zeros: the Jacobians are assembled
  // entry by entry, not as m x m outer products.
  LocalVector weighted_b(m), weighted_d(m);
  weighted_b.setZero(m);
  weighted_d.setZero(m);
  for (const int k : evaluated_) {
    Ray& ray = rays_[k];
    if (ray.force <= 0.0) continue;
    const double share = ray.force / elastic_total;
    const double total = scale * (ray.force + share * damper);
    ray.total = total;
    int index[5];
    double b[5], d[5];
    int count = 0;
    for (int i = 0; i < 4; ++i) {
      if (ray.local[i] < 0) continue;
      index[count] = ray.local[i];
      b[count] = ray.shape[i];
      d[count] = ray.x_rate * ray.shape_slope[i];
      ++count;
    }
    index[count] = wheel_local_;
    b[count] = -1.0;
    d[count] = 0.0;
    ++count;
    if (force)
      for (int r = 0; r < count; ++r) (*force)(index[r]) += total * b[r];
    if (scale > 0.0) {
      // d delta / du = -b, d rate / du = -d, d rate / dv = -b.
      const double d_delta = ray.d_delta, d_rate = ray.d_rate;
      for (int r = 0; r < count; ++r) {
        for (int c = 0; c < count; ++c) {
          if (dforce_du)
            (*dforce_du)(index[r], index[c]) -= b[r] * (d_delta * b[c] + d_rate * d[c]);
          if (dforce_dv) (*dforce_dv)(index[r], index[c]) -= d_rate * b[r] * b[c];
        }
        weighted_b(index[r]) += share * b[r];
        weighted_d(index[r]) += share * d[r];
      }
    }
    current_.force += total;
    extent_min = std::min(extent_min, ray.x);
    extent_max = std::max(extent_max, ray.x);
    moment += total * ray.x;
  }
  if (damper != 0.0 && scale > 0.0) {
    // Damper C * sum_j w_j rate_j distributed with weights w_k (weights frozen).
    if (dforce_du) dforce_du->noalias() -= contact_damping_ * weighted_b * weighted_d.transpose();
    if (dforce_dv) dforce_dv->noalias() -= contact_damping_ * weighted_b * weighted_b.transpose();
  }
  current_.contact_length = current_.force > 0.0 ? extent_max - extent_min : 0.0;
  current_.position = current_.force > 0.0 ? moment / current_.force : current_.wheel_position;
}

void WheelRailContact::Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) {
  const int m = static_cast<int>(dofs_.size());
  const Deepest deepest = Penetrations(u, v);
  if (force) force->setZero(m);
  if (dforce_du) dforce_du->setZero(m, m);
  if (dforce_dv) dforce_dv->setZero(m, m);
  double weighted_rate;
  const double elastic_total = ElasticForces(deepest.ray, &weighted_rate);
  double damper = 0.0, scale = 1.0;
  if (elastic_total > 0.0 && contact_damping_ > 0.0 && !static_) {
    weighted_rate /= elastic_total;
    damper = contact_damping_ * weighted_rate;
    if (elastic_total + damper <= 0.0) scale = 0.0;  // the damper would pull: no force
  }
  current_.force = 0.0;
  current_.penetration = deepest.delta;
  current_.penetration_rate = deepest.rate;
  Assemble(elastic_total, damper, scale, force, dforce_du, dforce_dv);
  if (scale == 0.0) current_.force = 0.0;
}

void WheelRailContact::AcceptStep() {
  accepted_ = current_;
  // Rays outside evaluated_ carry no force: only the last accepted and the new rays change.
  for (const int k : accepted_rays_) accepted_q_[k] = 0.0;
  for (const int k : evaluated_) accepted_q_[k] = rays_[k].total / rays_[k].weight;
  accepted_rays_.assign(evaluated_.begin(), evaluated_.end());
}

}  // namespace wt
