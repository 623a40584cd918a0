// The local Newton solve of one time step, shared by the integrators (GeneralizedAlpha,
// ModalTrapezoidal). Every implicit scheme here is affine in the local force once the step is
// predicted: on the local DOFs S of the step (the union of the DOF sets of the local
// nonlinearities, LocalNonlinearitySet),
//
//   u_S = u_pred + H f(u_S, v_S),   v_S = V u_S + v_bar,
//
// where u_pred is the step's displacement with no local force, H = du_S/df_S the scheme's
// flexibility on S (GeneralizedAlpha: (1 - alpha_f) K_eff^-1; ModalTrapezoidal: the modal H_u
// and the physical block's K_eff^-1) and V = dv_S/du_S the scheme's rate relation (a scalar
// c1 = gamma / (beta dt) for Newmark-type schemes, a matrix for the modal solver). The solve
// finds the root of
//
//   r(u_S) = u_S - u_pred - H f(u_S, V u_S + v_bar)
//
// by Newton's method with the Jacobian
//
//   J = I - H (df/du + df/dv V)      (LocalNonlinearity::Evaluate's dforce_du, dforce_dv),
//
// started from u_S = u_pred + H f_warm, f_warm the accepted force extrapolated over the last
// steps (LocalForceHistory). Convergence: max |J^-1 r| <= tolerance, either at the point just
// evaluated (it is then the accepted state) or after the correction that brought it there
// (the corrected point is evaluated once more). Across a jump of the force law (the contact
// damper engaging at first touch) Newton cycles; after `bisect_after` iterations each
// correction is halved once more than the one before, so that the iteration settles near the
// jump (within a small fraction of the cycle) instead of cycling, and stops there. With
// `reuse_jacobian` (modified Newton) the factored J is kept across iterations and steps while
// S stays the same and the iteration contracts fast; a stall within 100 tolerances after four
// iterations then also counts as converged (frozen Jacobians need not contract the last
// digits).
#pragma once

#include <Eigen/LU>
#include <span>
#include <string>
#include <vector>

#include "integration/local_force_history.h"
#include "integration/second_order_system.h"

namespace wt {

struct LocalNewtonOptions {
  // m, the iteration stops when max |correction| of the local displacements is at most this.
  double tolerance = 1e-13;
  // Iterations (Evaluate calls with a Jacobian solve) before the step fails.
  int max_iterations = 50;
  // Iterations of plain Newton before the corrections are halved (bisection across a jump of
  // the force law).
  int bisect_after = 12;
  // Modified Newton: keep the factored Jacobian across iterations and steps while the local
  // DOFs stay the same, refreshing it when the iteration contracts slowly.
  bool reuse_jacobian = false;

  bool IsValid(std::string* error) const;
};

// The integrator's linearisation of the step on S (see the top of this file). The integrator
// fills it before each Solve; the sizes are those of S.
struct LocalLinearization {
  using LocalVector = LocalNonlinearity::LocalVector;
  using LocalMatrix = LocalNonlinearity::LocalMatrix;
  LocalVector predicted;        // u_pred, m
  LocalVector velocity_offset;  // v_bar, m/s
  LocalMatrix flexibility;      // H, m/N
  // V: `rate_map` when `use_rate_map`, else `rate` times the identity (1/s).
  double rate = 0.0;
  LocalMatrix rate_map;
  bool use_rate_map = false;
};

// How a Solve ended.
enum class LocalNewtonStatus {
  kConverged,
  kMaxIterations,  // max_iterations reached without meeting the tolerance
  kNonFinite,      // a correction was not finite (the law or the Jacobian broke down)
};

struct LocalNewtonResult {
  LocalNewtonStatus status = LocalNewtonStatus::kConverged;
  int iterations = 0;
  bool converged() const { return status == LocalNewtonStatus::kConverged; }
};

class LocalNewton {
 public:
  using LocalVector = LocalNonlinearity::LocalVector;
  using LocalMatrix = LocalNonlinearity::LocalMatrix;

  explicit LocalNewton(const LocalNewtonOptions& options = LocalNewtonOptions());

  const LocalNewtonOptions& options() const { return options_; }
  // The linearisation the next Solve uses, its vectors and matrices resized to m local DOFs
  // (contents unspecified; `rate` and `use_rate_map` keep their last values).
  LocalLinearization& Linearization(int m);
  // Solves the step on `dofs` (nonlinearity->dofs(), after BeginStep). When it converged,
  // displacement(), velocity() and force() are the accepted state, and the nonlinearity's last
  // Evaluate was at it; otherwise they are the last iterate (for diagnostics only).
  LocalNewtonResult Solve(LocalNonlinearity* nonlinearity, std::span<const int> dofs);
  const LocalVector& displacement() const { return u_; }
  const LocalVector& velocity() const { return v_; }
  const LocalVector& force() const { return force_; }

  // The accepted forces of the last steps: the warm start. The integrator records each
  // accepted step (Record) and clears it when it starts again (Reset).
  void Reset();
  void Record(std::span<const int> dofs, const LocalVector& force) { history_.Push(dofs, force); }
  const LocalForceHistory& history() const { return history_; }
  // The step length changed: the factored Jacobian (its H) is stale and the history's steps are
  // not equally spaced; the next Solve refactors and extrapolates from the last force only.
  void StepChanged() {
    history_.KeepLastOnly();
    jacobian_valid_ = false;
  }
  long jacobian_factorizations() const { return factorizations_; }

 private:
  void ComputeVelocity();
  void FactorJacobian(std::span<const int> dofs);

  LocalNewtonOptions options_;
  LocalLinearization linearization_;
  LocalForceHistory history_;
  LocalVector u_, v_, force_, residual_, correction_;
  LocalMatrix dforce_du_, dforce_dv_, jacobian_;
  Eigen::PartialPivLU<LocalMatrix> jacobian_lu_;
  std::vector<int> jacobian_dofs_;  // S of the factored Jacobian (reuse_jacobian)
  bool jacobian_valid_ = false;
  long factorizations_ = 0;
};

}  // namespace wt
