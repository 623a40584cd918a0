#include "integration/local_newton.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"

namespace wt {

namespace {
// Modified Newton (reuse_jacobian): iterations after which a stall counts as converged and the
// Jacobian is refreshed every iteration; the stall band in tolerances; the contraction ratio
// below which a kept Jacobian is still good enough.
constexpr int kModifiedNewtonPatience = 4;
constexpr double kStallBand = 100.0;
constexpr double kFastContraction = 0.1;
}  // namespace

bool LocalNewtonOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(tolerance > 0)) return fail("newton_tolerance must be > 0");
  if (max_iterations < 1) return fail("max_newton_iterations must be >= 1");
  if (bisect_after < 0) return fail("bisect_after must be >= 0");
  return true;
}

LocalNewton::LocalNewton(const LocalNewtonOptions& options) : options_(options) {
  std::string error;
  WT_CHECK(options_.IsValid(&error), error);
  jacobian_dofs_.reserve(LocalNonlinearity::kMaxDofs);
}

LocalLinearization& LocalNewton::Linearization(int m) {
  WT_CHECK(m <= LocalNonlinearity::kMaxDofs, "too many local DOFs");
  LocalLinearization& l = linearization_;
  l.predicted.resize(m);
  l.velocity_offset.resize(m);
  l.flexibility.resize(m, m);
  l.rate_map.resize(m, m);
  return l;
}

void LocalNewton::Reset() {
  history_.Clear();
  jacobian_valid_ = false;
  jacobian_dofs_.clear();
}

void LocalNewton::ComputeVelocity() {
  const LocalLinearization& l = linearization_;
  if (l.use_rate_map) {
    v_.noalias() = l.rate_map * u_;
    v_ += l.velocity_offset;
  } else {
    v_ = l.rate * u_ + l.velocity_offset;
  }
}

void LocalNewton::FactorJacobian(std::span<const int> dofs) {
  // J = I - H (df/du + df/dv V). Coefficient-based products: these matrices are at most
  // 32 x 32 for the contact (96 x 96 with nonlinear supports), GEMM would cost more.
  const LocalLinearization& l = linearization_;
  const auto m = static_cast<Eigen::Index>(dofs.size());
  if (l.use_rate_map) {
    jacobian_ = dforce_du_;
    jacobian_.noalias() += dforce_dv_.lazyProduct(l.rate_map);
    jacobian_ = LocalMatrix::Identity(m, m) - l.flexibility.lazyProduct(jacobian_);
  } else {
    jacobian_ =
        LocalMatrix::Identity(m, m) - l.flexibility.lazyProduct(dforce_du_ + l.rate * dforce_dv_);
  }
  jacobian_lu_.compute(jacobian_);
  ++factorizations_;
  if (options_.reuse_jacobian) {
    jacobian_dofs_.assign(dofs.begin(), dofs.end());
    jacobian_valid_ = true;
  }
}

LocalNewtonResult LocalNewton::Solve(LocalNonlinearity* nonlinearity, std::span<const int> dofs) {
  const LocalLinearization& l = linearization_;
  const double tolerance = options_.tolerance;
  const bool reuse = options_.reuse_jacobian;
  // Warm start: the accepted force extrapolated over the last steps.
  u_ = l.predicted + l.flexibility * history_.Extrapolate(dofs);
  bool refresh =
      !reuse || !jacobian_valid_ ||
      !std::equal(dofs.begin(), dofs.end(), jacobian_dofs_.begin(), jacobian_dofs_.end());
  LocalNewtonResult result;
  result.status = LocalNewtonStatus::kMaxIterations;
  bool last_evaluated = false;
  double previous_size = INFINITY;
  int iteration = 0;
  for (; iteration < options_.max_iterations; ++iteration) {
    ComputeVelocity();
    nonlinearity->Evaluate(u_, v_, &force_, refresh ? &dforce_du_ : nullptr,
                           refresh ? &dforce_dv_ : nullptr);
    residual_ = u_ - l.predicted - l.flexibility * force_;
    if (refresh) {
      FactorJacobian(dofs);
      refresh = !reuse;
    }
    correction_ = jacobian_lu_.solve(residual_);
    if (correction_.allFinite() && correction_.cwiseAbs().maxCoeff() <= tolerance) {
      // Converged at the point just evaluated: it is the accepted state (the force, the
      // nonlinearity's state and u agree exactly).
      result.status = LocalNewtonStatus::kConverged;
      last_evaluated = true;
      ++iteration;
      break;
    }
    // Cycling across a jump of the law: after bisect_after iterations the steps are halved,
    // which bisects to the jump.
    if (iteration >= options_.bisect_after)
      correction_ *= std::ldexp(1.0, options_.bisect_after - iteration);
    u_ -= correction_;
    if (!correction_.allFinite()) {
      result.status = LocalNewtonStatus::kNonFinite;
      break;
    }
    const double size = correction_.cwiseAbs().maxCoeff();
    // Converged; or (modified Newton) stalled within kStallBand tolerances.
    if (size <= tolerance || (reuse && iteration >= kModifiedNewtonPatience &&
                              size <= kStallBand * tolerance && size >= previous_size)) {
      result.status = LocalNewtonStatus::kConverged;
      ++iteration;
      break;
    }
    // Slow contraction (a contact opened or closed): a fresh Jacobian next time; after a few
    // iterations, full Newton.
    if (reuse && (size > kFastContraction * previous_size || iteration >= kModifiedNewtonPatience))
      refresh = true;
    previous_size = size;
  }
  result.iterations = iteration;
  if (result.converged() && !last_evaluated) {
    // Stopped after a (bisected or stalled) correction: the accepted state is the corrected
    // point.
    ComputeVelocity();
    nonlinearity->Evaluate(u_, v_, &force_, nullptr, nullptr);
  }
  return result;
}

}  // namespace wt
