#include "integration/modal_trapezoidal.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/errors.h"
#include "integration/modal_kernels.h"

namespace wt {
bool ModalTrapezoidalOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(time_step > 0) || !std::isfinite(time_step)) return fail("time_step must be > 0");
  if (max_step_factor < 1 || max_step_factor > 64) return fail("max_step_factor must be 1..64");
  if (!(force_tolerance > 0)) return fail("force_tolerance must be > 0");
  if (!(ringing_threshold > 0)) return fail("ringing_threshold must be > 0");
  if (!(ringing_tolerance > 0)) return fail("ringing_tolerance must be > 0");
  if (!(dwell >= 0)) return fail("dwell must be >= 0");
  return newton.IsValid(error);
}

ModalTrapezoidal::ModalTrapezoidal(const SecondOrderSystem& system, int modal_dofs,
                                   std::shared_ptr<const ComplexModes> modes,
                                   std::span<LocalNonlinearity* const> nonlinearities,
                                   const ModalTrapezoidalOptions& options)
    : system_(system),
      modal_dofs_(modal_dofs),
      modes_(std::move(modes)),
      local_set_(nonlinearities),
      nonlinearity_(local_set_.empty() ? nullptr : &local_set_),
      options_(options),
      newton_(options.newton) {
  std::string error;
  WT_CHECK(options_.IsValid(&error), error);
  const int n = system_.size();
  WT_CHECK(modes_ && modes_->dofs() == modal_dofs_ && modal_dofs_ <= n,
           "the modes do not match the modal block");
  // The blocks may couple only through the nonlinearity.
  for (const SparseMatrix* matrix : {&system_.mass, &system_.damping, &system_.stiffness})
    for (int col = 0; col < matrix->outerSize(); ++col)
      for (SparseMatrix::InnerIterator it(*matrix, col); it; ++it)
        WT_CHECK(it.value() == 0.0 || (it.row() < modal_dofs_) == (it.col() < modal_dofs_),
                 "the modal and physical blocks are coupled by the linear system");

  mode_count_ = modes_->size();
  for (auto* v :
       {&decay_re_, &decay_im_, &input_re_, &input_im_, &lambda_re_, &lambda_im_, &weight_,
        &state_re_, &state_im_, &state_rate_re_, &state_rate_im_, &eta_re_, &eta_im_, &eta_rate_re_,
        &eta_rate_im_, &accel_re_, &accel_im_, &energy_scale_, &lambda_abs_})
    v->assign(mode_count_, 0.0);
  for (int j = 0; j < mode_count_; ++j) {
    const std::complex<double> lambda = modes_->eigenvalues()(j);
    lambda_re_[j] = lambda.real();
    lambda_im_[j] = lambda.imag();
    weight_[j] = modes_->weights()(j);
    lambda_abs_[j] = std::abs(lambda);
    energy_scale_[j] = 1.0 / (std::pow(lambda_abs_[j], 3) * std::abs(modes_->weights()(j)));
  }
  for (LocalNonlinearity* member : nonlinearities)
    if (member) members_.push_back(member);
  static_offset_ = modes_->SolveStatic(system_.constant_load.head(modal_dofs_));

  // Physical block.
  const int np = n - modal_dofs_;
  physical_index_.assign(n, -1);
  for (int i = 0; i < np; ++i) {
    physical_.push_back(modal_dofs_ + i);
    physical_index_[modal_dofs_ + i] = i;
  }
  physical_mass_ = Eigen::MatrixXd(system_.mass).bottomRightCorner(np, np);
  physical_damping_ = Eigen::MatrixXd(system_.damping).bottomRightCorner(np, np);
  physical_stiffness_ = Eigen::MatrixXd(system_.stiffness).bottomRightCorner(np, np);
  for (int span = 1; span <= options_.max_step_factor; span *= 2) {
    levels_.emplace_back();
    BuildLevel(span, &levels_.back());
  }
  SwitchLevel(0, true);
  physical_load_ = system_.constant_load.tail(np);
  for (auto* v : {&physical_u_, &physical_v_, &physical_a_, &physical_pred_, &physical_abar_,
                  &physical_vbar_, &physical_rhs_, &physical_force_})
    v->setZero(np);
  for (Eigen::VectorXd* v : {&u_, &v_, &a_}) v->setZero(n);
}

void ModalTrapezoidal::BuildLevel(int span, StepLevel* level) const {
  const double h = span * options_.time_step;  // exactly time_step at span 1
  level->span = span;
  level->h = h;
  for (auto* v : {&level->decay_re, &level->decay_im, &level->input_re, &level->input_im})
    v->assign(mode_count_, 0.0);
  for (int j = 0; j < mode_count_; ++j) {
    const std::complex<double> lambda = modes_->eigenvalues()(j);
    const std::complex<double> denominator = 1.0 - 0.5 * h * lambda;
    const std::complex<double> decay = (1.0 + 0.5 * h * lambda) / denominator;
    const std::complex<double> input = modes_->weights()(j) * 0.5 * h / denominator;
    level->decay_re[j] = decay.real();
    level->decay_im[j] = decay.imag();
    level->input_re[j] = input.real();
    level->input_im[j] = input.imag();
  }
  const double c0 = 4.0 / (h * h), c1 = 2.0 / h;
  if (physical_mass_.rows() > 0) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(c0 * physical_mass_ + c1 * physical_damping_ +
                                            physical_stiffness_);
    level->physical_flexibility = lu.inverse();
    WT_CHECK(level->physical_flexibility.allFinite(), "the physical block is not factorable");
  }
}

std::string ModalTrapezoidal::name() const {
  std::ostringstream s;
  s << "modal trapezoidal (" << mode_count_ << " complex modes up to "
    << modes_->highest_frequency_hz() << " Hz, Ritz basis " << modes_->basis_size()
    << ", residual flexibility";
  if (options_.max_step_factor > 1)
    s << ", variable step up to " << levels_.back().span << " x, " << stats_.steps_taken
      << " steps taken of " << stats_.steps;
  s << ")";
  return s.str();
}

void ModalTrapezoidal::Gather(Rows* rows) const {
  const int m = mode_count_;
  const size_t size = rows->dofs.size() * m;
  rows->shape_re.assign(size, 0.0);
  rows->shape_im.assign(size, 0.0);
  for (size_t r = 0; r < rows->dofs.size(); ++r)
    for (int j = 0; j < m; ++j) {
      const std::complex<double> phi = modes_->shapes()(rows->dofs[r], j);
      rows->shape_re[r * m + j] = phi.real();
      rows->shape_im[r * m + j] = phi.imag();
    }
}

void ModalTrapezoidal::Observe(std::span<const int> displacement_dofs,
                               std::span<const int> motion_dofs) {
  auto modal_only = [this](std::span<const int> dofs) {
    std::vector<int> out;
    for (int dof : dofs) {
      WT_CHECK(dof >= 0 && dof < system_.size(), "observed DOF out of range");
      if (dof < modal_dofs_) out.push_back(dof);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  motion_rows_.dofs = modal_only(motion_dofs);
  displacement_rows_.dofs.clear();
  for (int dof : modal_only(displacement_dofs))
    if (!std::binary_search(motion_rows_.dofs.begin(), motion_rows_.dofs.end(), dof))
      displacement_rows_.dofs.push_back(dof);
  Gather(&displacement_rows_);
  Gather(&motion_rows_);
  displacement_work_.setZero(static_cast<Eigen::Index>(displacement_rows_.dofs.size()));
  const auto motion = static_cast<Eigen::Index>(motion_rows_.dofs.size());
  for (auto* v : {&motion_u_, &motion_v_, &motion_a_, &residual_u_, &residual_v_, &residual_work_})
    v->setZero(motion);
  displacement_residual_ = modes_->ResidualFlexibility(displacement_rows_.dofs, local_.dofs);
  motion_residual_ = modes_->ResidualFlexibility(motion_rows_.dofs, local_.dofs);
}

void ModalTrapezoidal::SetLocalDofs(std::span<const int> dofs) {
  if (std::equal(dofs.begin(), dofs.end(), local_dofs_.begin(), local_dofs_.end())) return;
  std::vector<int> positions, ids;
  for (size_t i = 0; i < dofs.size(); ++i) {
    WT_CHECK(dofs[i] >= 0 && dofs[i] < system_.size(), "local DOF out of range");
    if (dofs[i] < modal_dofs_) {
      positions.push_back(static_cast<int>(i));
      ids.push_back(dofs[i]);
    }
  }
  // Carry f_n over; a DOF that enters has none.
  const auto count = static_cast<Eigen::Index>(ids.size());
  Eigen::VectorXd force = Eigen::VectorXd::Zero(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    const auto old = std::find(local_.dofs.begin(), local_.dofs.end(), ids[k]);
    if (old != local_.dofs.end()) force(k) = local_force_(old - local_.dofs.begin());
  }
  local_dofs_.assign(dofs.begin(), dofs.end());
  modal_local_ = std::move(positions);
  local_.dofs = std::move(ids);
  local_force_ = force;
  Gather(&local_);

  local_residual_ = modes_->ResidualFlexibility(local_.dofs, local_.dofs);
  ++local_stamp_;
  ComputeLocalFlexibility();
  for (auto* v : {&free_u_, &free_v_, &work_local_}) v->setZero(count);
  displacement_residual_ = modes_->ResidualFlexibility(displacement_rows_.dofs, local_.dofs);
  motion_residual_ = modes_->ResidualFlexibility(motion_rows_.dofs, local_.dofs);
}

void ModalTrapezoidal::ComputeLocalFlexibility() {
  const double h = step_size();
  const auto count = static_cast<Eigen::Index>(local_.dofs.size());
  local_flexibility_ = local_residual_;
  local_rate_flexibility_ = local_residual_ / h;
  // H_u = R + Re Phi_L diag(input) Phi_L^T, H_v = R / h + Re Phi_L diag(lambda input) Phi_L^T,
  // on the gathered (contiguous) rows.
  for (Eigen::Index a = 0; a < count; ++a) {
    const double* ar = local_.shape_re.data() + a * mode_count_;
    const double* ai = local_.shape_im.data() + a * mode_count_;
    for (Eigen::Index b = 0; b < count; ++b) {
      const double* br = local_.shape_re.data() + b * mode_count_;
      const double* bi = local_.shape_im.data() + b * mode_count_;
      double sum = 0.0, rate_sum = 0.0;
      for (int j = 0; j < mode_count_; ++j) {
        const std::complex<double> term = std::complex<double>(ar[j], ai[j]) *
                                          std::complex<double>(input_re_[j], input_im_[j]) *
                                          std::complex<double>(br[j], bi[j]);
        sum += term.real();
        rate_sum += (std::complex<double>(lambda_re_[j], lambda_im_[j]) * term).real();
      }
      local_flexibility_(a, b) += sum;
      local_rate_flexibility_(a, b) += rate_sum;
    }
  }
  local_rate_map_ = count > 0 ? Eigen::MatrixXd(local_flexibility_.transpose()
                                                    .partialPivLu()
                                                    .solve(local_rate_flexibility_.transpose())
                                                    .transpose())
                              : Eigen::MatrixXd();
  StepLevel& level = levels_[level_];
  if (levels_.size() > 1) {
    level.local_flexibility = local_flexibility_;
    level.local_rate_flexibility = local_rate_flexibility_;
    level.local_rate_map = local_rate_map_;
  }
  level.local_stamp = local_stamp_;
}

void ModalTrapezoidal::Initialize(double t0, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                                  const Eigen::VectorXd& a0) {
  const int n = system_.size();
  WT_CHECK(u0.size() == n && v0.size() == n && a0.size() == n, "initial state of the wrong size");
  WT_CHECK(v0.head(modal_dofs_).isZero(0.0) && a0.head(modal_dofs_).isZero(0.0),
           "the modal solver starts the track at rest");
  time_ = t0;
  u_ = u0;
  v_ = v0;
  a_ = a0;
  stats_ = IntegratorStats{};
  SwitchLevel(0, true);
  next_level_ = 0;
  span_limit_ = 1;  // fixed until the caller allows more (LimitNextSpan)
  last_span_ = previous_span_ = 1;
  previous_h_ = options_.time_step;
  fine_until_ = t0 + options_.dwell;
  force_norm_ = previous_force_norm_ = 0.0;
  local_dofs_.clear();
  local_.dofs.clear();
  modal_local_.clear();
  local_force_.resize(0);
  newton_.Reset();
  if (nonlinearity_) {
    // The contact's own state at t0 (its outputs), as in GeneralizedAlpha.
    const LocalVector force = nonlinearity_->AcceptStateAt(t0, u_, v_);
    const auto dofs = nonlinearity_->dofs();
    SetLocalDofs(dofs);
    newton_.Record(dofs, force);
    force_norm_ = previous_force_norm_ = force.lpNorm<1>();
  }
  // The local load that holds the track in the given state, K u0 - f_const: Newmark's
  // equilibrium at t0 with a0 = v0 = 0. Anywhere but on the contact's DOFs it must vanish.
  Eigen::VectorXd load =
      system_.stiffness.topLeftCorner(modal_dofs_, modal_dofs_) * u0.head(modal_dofs_);
  load -= system_.constant_load.head(modal_dofs_);
  const double scale = load.cwiseAbs().maxCoeff() + system_.constant_load.cwiseAbs().maxCoeff();
  for (size_t k = 0; k < local_.dofs.size(); ++k) {
    local_force_(k) = load(local_.dofs[k]);
    load(local_.dofs[k]) = 0.0;
  }
  WT_CHECK(load.cwiseAbs().maxCoeff() <= 1e-9 * scale,
           "the modal solver needs a static equilibrium as its initial state");
  // At rest under f_const + f_local: eta_j = -weight_j g_j / lambda_j for every kept mode.
  for (int j = 0; j < mode_count_; ++j) {
    std::complex<double> g = 0.0;
    for (size_t k = 0; k < local_.dofs.size(); ++k)
      g += local_force_(k) * modes_->shapes()(local_.dofs[k], j);
    const std::complex<double> eta = -modes_->weights()(j) * g / modes_->eigenvalues()(j);
    eta_re_[j] = eta.real();
    eta_im_[j] = eta.imag();
    const std::complex<double> state = std::complex<double>(decay_re_[j], decay_im_[j]) * eta +
                                       std::complex<double>(input_re_[j], input_im_[j]) * g;
    state_re_[j] = state.real();
    state_im_[j] = state.imag();
    const std::complex<double> state_rate = modes_->eigenvalues()(j) * state;
    state_rate_re_[j] = state_rate.real();
    state_rate_im_[j] = state_rate.imag();
  }
  for (size_t o = 0; o < motion_rows_.dofs.size(); ++o) {
    motion_u_(o) = u0(motion_rows_.dofs[o]);
    motion_v_(o) = motion_a_(o) = 0.0;
  }
  if (!local_.dofs.empty()) residual_u_ = motion_residual_ * local_force_;
  residual_v_.setZero();
  for (size_t i = 0; i < physical_.size(); ++i) {
    physical_u_(i) = u_(physical_[i]);
    physical_v_(i) = v_(physical_[i]);
    physical_a_(i) = a_(physical_[i]);
  }
}

void ModalTrapezoidal::Step() {
  if (levels_.size() > 1) SwitchLevel(ChooseLevel());
  const int span = levels_[level_].span;
  const long step_index = stats_.steps + span;
  const double t_next = time_ + step_size();

  std::span<const int> dofs;
  if (nonlinearity_) {
    nonlinearity_->BeginStep(t_next);
    dofs = nonlinearity_->dofs();
    SetLocalDofs(dofs);
  }
  WT_CHECK(dofs.size() <= static_cast<size_t>(LocalNonlinearity::kMaxDofs), "too many local DOFs");
  PredictFree();
  if (!dofs.empty()) SolveLocal(dofs, step_index, t_next);
  if (nonlinearity_) nonlinearity_->AcceptStep();
  UpdateModes();
  UpdateObserved();
  previous_h_ = step_size();
  UpdatePhysical();
  time_ = t_next;
  stats_.steps += span;
  ++stats_.steps_taken;
  last_span_ = span;
  if (levels_.size() > 1) AssessStep(dofs.empty() ? nullptr : &newton_.force());
}

int ModalTrapezoidal::ChooseLevel() const {
  // Never past the caller's limit or a nonlinearity's hint (a): the largest span that fits.
  double smooth_until = std::numeric_limits<double>::infinity();
  for (const LocalNonlinearity* member : members_)
    smooth_until = std::min(smooth_until, member->SmoothUntil(time_));
  const double slack = 1e-9 * options_.time_step;
  int level = next_level_;
  while (level > 0 &&
         (levels_[level].span > span_limit_ || time_ + levels_[level].h > smooth_until + slack))
    --level;
  return level;
}

void ModalTrapezoidal::SwitchLevel(int level, bool initial) {
  WT_CHECK(level >= 0 && level < static_cast<int>(levels_.size()), "step level");
  if (level == level_ && !initial) return;
  const StepLevel& from = levels_[level_];
  const StepLevel& to = levels_[level];
  if (level != level_) {
    // The predictor decay eta_n + input g_n for the new h: input g_n = state - decay eta_n of
    // the old h, scaled by input_new / input_old.
    for (int j = 0; j < mode_count_; ++j) {
      const std::complex<double> eta(eta_re_[j], eta_im_[j]);
      const std::complex<double> old_input(from.input_re[j], from.input_im[j]);
      const std::complex<double> loaded =
          std::complex<double>(state_re_[j], state_im_[j]) -
          std::complex<double>(from.decay_re[j], from.decay_im[j]) * eta;
      const std::complex<double> state =
          std::complex<double>(to.decay_re[j], to.decay_im[j]) * eta +
          loaded * (std::complex<double>(to.input_re[j], to.input_im[j]) / old_input);
      const std::complex<double> rate = std::complex<double>(lambda_re_[j], lambda_im_[j]) * state;
      state_re_[j] = state.real();
      state_im_[j] = state.imag();
      state_rate_re_[j] = rate.real();
      state_rate_im_[j] = rate.imag();
    }
  }
  std::copy(to.decay_re.begin(), to.decay_re.end(), decay_re_.begin());
  std::copy(to.decay_im.begin(), to.decay_im.end(), decay_im_.begin());
  std::copy(to.input_re.begin(), to.input_re.end(), input_re_.begin());
  std::copy(to.input_im.begin(), to.input_im.end(), input_im_.begin());
  physical_flexibility_ = to.physical_flexibility;
  const bool changed = level != level_;
  level_ = level;
  if (!changed) return;
  newton_.StepChanged();
  if (to.local_stamp == local_stamp_) {
    local_flexibility_ = to.local_flexibility;
    local_rate_flexibility_ = to.local_rate_flexibility;
    local_rate_map_ = to.local_rate_map;
  } else {
    ComputeLocalFlexibility();
  }
}

double ModalTrapezoidal::RingingShare(double h) const {
  // E_j = |lambda_j eta_j + weight_j g_j|^2 / (|lambda_j| |weight_j|) = |accel_j|^2
  // energy_scale_j: the dynamic part of mode j's energy.
  double total = 0.0, unresolved = 0.0;
  for (int j = 0; j < mode_count_; ++j) {
    const double e = (accel_re_[j] * accel_re_[j] + accel_im_[j] * accel_im_[j]) * energy_scale_[j];
    total += e;
    if (lambda_abs_[j] * h > options_.ringing_threshold) unresolved += e;
  }
  return total > 0.0 ? unresolved / total : 0.0;
}

void ModalTrapezoidal::AssessStep(const LocalVector* force) {
  // (b): N = |f|_1 on the local DOFs of the physical block (the vehicle's side of the contact,
  // whose DOFs stay as the zone moves), or on all of them without any, against its linear
  // extrapolation over the last two steps. That error grows as K^2 on a smooth force, so the
  // span may be K sqrt(tolerance / error); below one fine step it is an event.
  double norm = 0.0, physical_norm = 0.0;
  if (force)
    for (Eigen::Index i = 0; i < force->size(); ++i) {
      norm += std::abs((*force)(i));
      if (physical_position_[i] >= 0) physical_norm += std::abs((*force)(i));
    }
  if (physical_norm > 0.0) norm = physical_norm;
  const double extrapolated =
      force_norm_ + (force_norm_ - previous_force_norm_) * last_span_ / previous_span_;
  previous_force_norm_ = force_norm_;
  force_norm_ = norm;
  previous_span_ = last_span_;
  const double error = norm > 0.0 ? std::abs(norm - extrapolated) / norm : 1.0;
  const double allowed_span =
      error > 0.0 ? last_span_ * std::sqrt(options_.force_tolerance / error) : 1e300;
  if (allowed_span < 1.0) fine_until_ = time_ + options_.dwell;
  if (time_ < fine_until_) {
    next_level_ = 0;
    return;
  }
  // Grow by one level at most, within (b) and while the step resolves the ringing (c).
  int level = std::min(level_ + 1, static_cast<int>(levels_.size()) - 1);
  while (level > 0 && levels_[level].span > allowed_span) --level;
  while (level > 0 && RingingShare(levels_[level].h) > options_.ringing_tolerance) --level;
  next_level_ = level;
}

void ModalTrapezoidal::PredictFree() {
  const double h = step_size();
  const double c0 = 4.0 / (h * h), c1 = 2.0 / h;
  const int count = static_cast<int>(local_.dofs.size());
  {
    const modal_kernels::ComplexSpan vectors[] = {{state_re_.data(), state_im_.data()},
                                                  {state_rate_re_.data(), state_rate_im_.data()}};
    double* const out[] = {free_u_.data(), free_v_.data()};
    modal_kernels::RealProjection(mode_count_, count, local_.shape_re.data(),
                                  local_.shape_im.data(), 2, vectors, out);
  }
  if (count > 0) {
    for (int k = 0; k < count; ++k) free_u_(k) += static_offset_(local_.dofs[k]);
    free_v_.noalias() -= (1.0 / h) * (local_residual_ * local_force_);
  }
  if (!physical_.empty()) {
    physical_abar_ = -c0 * physical_u_ - (c0 * h) * physical_v_ - physical_a_;
    physical_vbar_ = -c1 * physical_u_ - physical_v_;
    physical_rhs_ = physical_load_;
    physical_rhs_.noalias() -= physical_mass_ * physical_abar_;
    physical_rhs_.noalias() -= physical_damping_ * physical_vbar_;
    physical_pred_.noalias() = physical_flexibility_ * physical_rhs_;
  }
}

void ModalTrapezoidal::Linearize(std::span<const int> dofs) {
  const double c1 = 2.0 / step_size();
  const int m = static_cast<int>(dofs.size());
  const int count = static_cast<int>(local_.dofs.size());
  // u = u_pred + H f, v = V u + v_bar (H, V block diagonal: modal L, physical block).
  LocalLinearization& linear = newton_.Linearization(m);
  linear.use_rate_map = true;
  linear.flexibility.setZero();
  linear.rate_map.setZero();
  for (int i = 0; i < m; ++i) modal_position_[i] = physical_position_[i] = -1;
  for (int k = 0; k < count; ++k) modal_position_[modal_local_[k]] = k;
  work_local_.noalias() = free_v_ - local_rate_map_ * free_u_;
  for (int i = 0; i < m; ++i) {
    if (const int k = modal_position_[i]; k >= 0) {
      linear.predicted(i) = free_u_(k);
      linear.velocity_offset(i) = work_local_(k);
    } else {
      const int p = physical_index_[dofs[i]];
      WT_CHECK(p >= 0, "local DOF in neither block");
      physical_position_[i] = p;
      linear.predicted(i) = physical_pred_(p);
      linear.velocity_offset(i) = physical_vbar_(p);
    }
  }
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const int mi = modal_position_[i], mj = modal_position_[j];
      const int pi = physical_position_[i], pj = physical_position_[j];
      if (mi >= 0 && mj >= 0) {
        linear.flexibility(i, j) = local_flexibility_(mi, mj);
        linear.rate_map(i, j) = local_rate_map_(mi, mj);
      } else if (pi >= 0 && pj >= 0) {
        linear.flexibility(i, j) = physical_flexibility_(pi, pj);
        linear.rate_map(i, j) = i == j ? c1 : 0.0;
      }
    }
}

void ModalTrapezoidal::SolveLocal(std::span<const int> dofs, long step_index, double t_next) {
  const int m = static_cast<int>(dofs.size());
  Linearize(dofs);
  const LocalNewtonResult result = newton_.Solve(nonlinearity_, dofs);
  if (!result.converged())
    ThrowContactNotConverged(step_index, t_next, options_.newton.max_iterations);
  const LocalVector& u_local = newton_.displacement();
  const LocalVector& v_local = newton_.velocity();
  const LocalVector& force = newton_.force();
  stats_.newton_iterations += result.iterations;
  stats_.max_newton_iterations = std::max(stats_.max_newton_iterations, result.iterations);
  const double size = u_local.cwiseAbs().maxCoeff();
  if (!std::isfinite(size) || size > 1.0 || !force.allFinite() || !v_local.allFinite()) {
    // Local forces that remove much of the stiffness (many open nonlinear supports) act on the
    // truncated modes: their dropped dynamics can grow (docs/nonlinear-supports.md, limits).
    // Several members: the contact and the supports.
    ThrowDiverged(step_index, t_next, size,
                  local_set_.member_count() > 1
                      ? "with several local nonlinearities the modal solver's truncated "
                        "modes can be unstable: raise integration.modal_cutoff_hz or use "
                        "integration.solver = \"direct\""
                      : nullptr);
  }
  physical_force_.setZero();
  for (int i = 0; i < m; ++i) {
    u_(dofs[i]) = u_local(i);
    v_(dofs[i]) = v_local(i);
    if (modal_position_[i] >= 0) local_force_(modal_position_[i]) = force(i);
    if (physical_position_[i] >= 0) physical_force_(physical_position_[i]) += force(i);
  }
  if (!physical_.empty()) physical_pred_.noalias() += physical_flexibility_ * physical_force_;
  newton_.Record(dofs, force);
}

void ModalTrapezoidal::UpdateModes() {
  // eta_{n+1} and its rate with the accepted force.
  static_assert(modal_kernels::kMaxUpdateRows >= LocalNonlinearity::kMaxDofs);
  const int count = static_cast<int>(local_.dofs.size());
  modal_kernels::TrapezoidalUpdate(
      mode_count_, count, local_.shape_re.data(), local_.shape_im.data(), local_force_.data(),
      decay_re_.data(), decay_im_.data(), input_re_.data(), input_im_.data(), lambda_re_.data(),
      lambda_im_.data(), weight_.data(), state_re_.data(), state_im_.data(), state_rate_re_.data(),
      state_rate_im_.data(), eta_re_.data(), eta_im_.data(), eta_rate_re_.data(),
      eta_rate_im_.data(), accel_re_.data(), accel_im_.data());
}

void ModalTrapezoidal::UpdateObserved() {
  // Kept modes plus the residual flexibility.
  const double h = step_size();
  const int count = static_cast<int>(local_.dofs.size());
  if (const int rows = static_cast<int>(displacement_rows_.dofs.size()); rows > 0) {
    const modal_kernels::ComplexSpan vectors[] = {{eta_re_.data(), eta_im_.data()}};
    double* const out[] = {displacement_work_.data()};
    modal_kernels::RealProjection(mode_count_, rows, displacement_rows_.shape_re.data(),
                                  displacement_rows_.shape_im.data(), 1, vectors, out);
    if (count > 0) displacement_work_.noalias() += displacement_residual_ * local_force_;
    for (int o = 0; o < rows; ++o) {
      const int dof = displacement_rows_.dofs[o];
      u_(dof) = static_offset_(dof) + displacement_work_(o);
    }
  }
  if (const int rows = static_cast<int>(motion_rows_.dofs.size()); rows > 0) {
    const modal_kernels::ComplexSpan vectors[] = {{eta_re_.data(), eta_im_.data()},
                                                  {eta_rate_re_.data(), eta_rate_im_.data()},
                                                  {accel_re_.data(), accel_im_.data()}};
    double* const out[] = {motion_u_.data(), motion_v_.data(), motion_a_.data()};
    modal_kernels::RealProjection(mode_count_, rows, motion_rows_.shape_re.data(),
                                  motion_rows_.shape_im.data(), 3, vectors, out);
    if (count > 0)
      residual_work_.noalias() = motion_residual_ * local_force_;
    else
      residual_work_.setZero();
    for (int o = 0; o < rows; ++o) {
      const int dof = motion_rows_.dofs[o];
      // Mean velocities over this step and the last, whose midpoints are (h_last + h) / 2 apart.
      const double residual_v = (residual_work_(o) - residual_u_(o)) / h;
      const double residual_a = (residual_v - residual_v_(o)) / (0.5 * (previous_h_ + h));
      residual_u_(o) = residual_work_(o);
      residual_v_(o) = residual_v;
      u_(dof) = static_offset_(dof) + motion_u_(o) + residual_work_(o);
      v_(dof) = motion_v_(o) + residual_v;
      a_(dof) = motion_a_(o) + residual_a;
    }
  }
}

void ModalTrapezoidal::UpdatePhysical() {
  // Newmark updates.
  if (physical_.empty()) return;
  const double h = step_size();
  const double c0 = 4.0 / (h * h), c1 = 2.0 / h;
  physical_a_ = physical_abar_ + c0 * physical_pred_;
  physical_v_ = physical_vbar_ + c1 * physical_pred_;
  physical_u_ = physical_pred_;
  for (size_t i = 0; i < physical_.size(); ++i) {
    u_(physical_[i]) = physical_u_(i);
    v_(physical_[i]) = physical_v_(i);
    a_(physical_[i]) = physical_a_(i);
  }
}

}  // namespace wt
