// The fast solver: Newmark's average-acceleration rule applied in complex modal coordinates.
//
// The system is split into a modal block (the first `modal_dofs` DOFs: the track) and a
// physical block (the rest: the vehicle); the two may couple only through the local
// nonlinearity (the contact). Newmark's average acceleration is the trapezoidal rule on the
// first-order system, so per complex mode (complex_modes.h), with g = phi^T f_local,
//
//   eta_{n+1} = decay eta_n + input (g_n + g_{n+1}),
//   decay = (1 + lambda h/2) / (1 - lambda h/2),  input = weight (h/2) / (1 - lambda h/2),
//   u = Re sum phi eta,  v = Re sum lambda phi eta,  a = Re sum lambda phi (lambda eta + weight g),
//
// reproduces the direct solution of the kept modes to round-off. The modes above the cutoff are
// replaced by their static residual flexibility R at the contact and at the observed DOFs
// (Craig & Kurdila, Fundamentals of Structural Dynamics, 2nd ed., 2006, sec. 14.6): u_res = R f,
// with v_res and a_res its backward differences. The physical block is integrated by Newmark
// directly, and the local nonlinearities are solved inside each step by LocalNewton (modified
// Newton) on their DOFs, with the local displacements and velocities affine in the local force:
//
//   u_L = u_free + H_u f_L,  v_L = v_free + H_v f_L,  so  v_L = V u_L + (v_free - V u_free),
//   V = H_v H_u^-1 (and c1 = 2/h on the physical block).
//
// Only the DOFs given to Observe(), the contact's DOFs and the physical block are kept current
// in displacement()/velocity()/acceleration(); that is where the speed comes from.
//
// Variable step (max_step_factor > 1, once the caller allows it: LimitNextSpan): a step spans
// K = 2^l steps of time_step (K <= max_step_factor), and every h-dependent constant (decay,
// input, K_eff^-1, H_u, H_v, V) is cached per K. The trapezoidal rule takes a change of h at
// any step: the predictor decay eta_n + input g_n is rebuilt from eta_n and input g_n with the
// new h. The step is fine (K = 1) while (a) a nonlinearity's SmoothUntil hint is within the
// step (never stepped over), (b) the local force vanishes or its L1 norm departs from its
// linear extrapolation by more than force_tolerance, or (c) the kept modes with
// |lambda| h > ringing_threshold hold more than ringing_tolerance of the modal energy
// E_j = |accel_j|^2 / (|lambda_j|^3 |weight_j|) (the dynamic part, |eta - eta_static|^2 |lambda|
// / |weight|, invariant to the shapes' scaling), and for `dwell` after (b) (while the defect is
// in the zone (a) keeps it fine); then K doubles per step while (b) and (c) stay quiet for the
// doubled step. At a change of K the contact's Jacobian is refactored (its H changed) and its
// warm start restarts from the last force (the history is no longer equally spaced); the
// residual's acceleration divides by the distance of the two steps' midpoints.
#pragma once

#include <Eigen/LU>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "integration/complex_modes.h"
#include "integration/local_newton.h"
#include "integration/local_nonlinearity_set.h"
#include "integration/second_order_system.h"
#include "integration/time_integrator.h"

namespace wt {

struct ModalTrapezoidalOptions {
  double time_step = 5e-6;  // s
  // The local Newton solve of each step; modified Newton (the factored Jacobian is kept while
  // the local DOFs stay the same): the local flexibility is cheap, the Evaluate with Jacobians
  // is not.
  LocalNewtonOptions newton{.reuse_jacobian = true};
  // Variable step (see above). 1: the fixed step (bit-identical to no variable step at all).
  int max_step_factor = 1;          // 1..64; the spans used are the powers of two up to it
  double force_tolerance = 5e-5;    // (b): |N - N_linear extrapolation| / N, N = |f_L|_1
  double ringing_threshold = 0.5;   // (c): |lambda| h above which a mode is not resolved
  double ringing_tolerance = 1e-3;  // (c): their share of the modal energy
  double dwell = 2e-3;              // s, fine steps after (a) or (b)
  bool IsValid(std::string* error) const;
};

class ModalTrapezoidal final : public TimeIntegrator {
 public:
  // Not copyable or movable: the local solve points at this object's own nonlinearity set.
  ModalTrapezoidal(const ModalTrapezoidal&) = delete;
  ModalTrapezoidal& operator=(const ModalTrapezoidal&) = delete;
  // `system` and the nonlinearities must outlive the integrator; `modes` are those of the
  // leading modal_dofs x modal_dofs block of `system`. Several nonlinearities are solved
  // together in each step (LocalNonlinearitySet); null entries are skipped.
  ModalTrapezoidal(const SecondOrderSystem& system, int modal_dofs,
                   std::shared_ptr<const ComplexModes> modes,
                   std::span<LocalNonlinearity* const> nonlinearities,
                   const ModalTrapezoidalOptions& options);
  ModalTrapezoidal(const SecondOrderSystem& system, int modal_dofs,
                   std::shared_ptr<const ComplexModes> modes, LocalNonlinearity* nonlinearity,
                   const ModalTrapezoidalOptions& options)
      : ModalTrapezoidal(system, modal_dofs, std::move(modes),
                         std::span<LocalNonlinearity* const>(&nonlinearity, 1), options) {}

  void Observe(std::span<const int> displacement_dofs, std::span<const int> motion_dofs) override;
  // The modal block must start at rest in static equilibrium (v0 = a0 = 0 there).
  void Initialize(double t0, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                  const Eigen::VectorXd& a0) override;
  void Step() override;
  void LimitNextSpan(long fine_steps) override { span_limit_ = fine_steps; }
  int last_step_span() const override { return last_span_; }
  double time() const override { return time_; }
  double time_step() const override { return options_.time_step; }
  const Eigen::VectorXd& displacement() const override { return u_; }
  const Eigen::VectorXd& velocity() const override { return v_; }
  const Eigen::VectorXd& acceleration() const override { return a_; }
  IntegratorStats stats() const override { return stats_; }
  std::string name() const override;

 private:
  using LocalVector = LocalNonlinearity::LocalVector;
  using LocalMatrix = LocalNonlinearity::LocalMatrix;
  // Mode-shape rows of some DOFs, in the kernels' layout. Velocities and accelerations use the
  // same rows against lambda-scaled modal vectors, so the rows are read once a step.
  struct Rows {
    std::vector<int> dofs;
    std::vector<double> shape_re, shape_im;
  };
  void Gather(Rows* rows) const;
  // Re-gathers the mode shapes and flexibilities when the contact's modal DOFs change.
  void SetLocalDofs(std::span<const int> dofs);
  // The step in its parts: the free responses (modal predictor on L, Newmark's predictor of
  // the physical block); the local solve, which writes the accepted local state and force;
  // the modal update and the observed DOFs; the physical block's Newmark update.
  void PredictFree();
  void SolveLocal(std::span<const int> dofs, long step_index, double t_next);
  // Fills the solve's linearisation on `dofs` from the free responses and the flexibilities.
  void Linearize(std::span<const int> dofs);
  void UpdateModes();
  void UpdateObserved();
  void UpdatePhysical();

  // Variable step: the h-dependent constants of one span K (level l: K = 2^l).
  struct StepLevel {
    int span = 1;
    double h = 0.0;
    std::vector<double> decay_re, decay_im, input_re, input_im;
    Eigen::MatrixXd physical_flexibility;
    long local_stamp = -1;  // the local DOFs the local matrices were computed for
    Eigen::MatrixXd local_flexibility, local_rate_flexibility, local_rate_map;
  };
  double step_size() const { return levels_[level_].h; }
  void BuildLevel(int span, StepLevel* level) const;
  // H_u, H_v and V on L for the current level's h and input (from local_residual_ and local_).
  void ComputeLocalFlexibility();
  // The level of the next step (hint, span limit, the last step's verdict), and the switch to
  // it: the per-mode constants, the predictor rebuilt for the new h, the cached matrices.
  int ChooseLevel() const;
  // `initial`: set the level's constants even when it is the current level.
  void SwitchLevel(int level, bool initial = false);
  // After a step: the level the next step may use by (b) and (c), and the dwell.
  void AssessStep(const LocalVector* force);
  double RingingShare(double h) const;

  const SecondOrderSystem& system_;
  const int modal_dofs_;
  std::shared_ptr<const ComplexModes> modes_;
  LocalNonlinearitySet local_set_;
  LocalNonlinearity* nonlinearity_;  // &local_set_, or null without nonlinearities
  ModalTrapezoidalOptions options_;
  LocalNewton newton_;
  int mode_count_ = 0;

  // Per-mode constants and state (structure of arrays).
  std::vector<double> decay_re_, decay_im_, input_re_, input_im_, lambda_re_, lambda_im_, weight_;
  // state: the predictor of the next step; eta: the state at the end of the step; the rates are
  // lambda times them, accel = lambda eta' (modal_kernels::TrapezoidalUpdate).
  std::vector<double> state_re_, state_im_, state_rate_re_, state_rate_im_, eta_re_, eta_im_,
      eta_rate_re_, eta_rate_im_, accel_re_, accel_im_;
  Eigen::VectorXd static_offset_;  // K^-1 f_const of the modal block

  // The contact's modal DOFs L in the current step.
  std::vector<int> local_dofs_;   // dofs() at the last SetLocalDofs
  std::vector<int> modal_local_;  // positions in dofs() of the DOFs of L
  Rows local_;
  Eigen::MatrixXd local_residual_;          // R_LL
  Eigen::MatrixXd local_flexibility_;       // H_u
  Eigen::MatrixXd local_rate_flexibility_;  // H_v
  Eigen::MatrixXd local_rate_map_;          // V = H_v H_u^-1: v_L = V u_L + (v_free - V u_free)
  Eigen::VectorXd local_force_;             // f_n on L
  Eigen::VectorXd free_u_, free_v_, work_local_;

  // Observed modal DOFs.
  Rows displacement_rows_, motion_rows_;
  Eigen::MatrixXd displacement_residual_, motion_residual_;  // R_OL
  Eigen::VectorXd displacement_work_, motion_u_, motion_v_, motion_a_;
  Eigen::VectorXd residual_u_, residual_v_, residual_work_;  // of the motion rows

  // Physical block: Newmark with a dense inverse of the effective matrix.
  std::vector<int> physical_;
  std::vector<int> physical_index_;  // DOF -> index in the physical block or -1
  Eigen::MatrixXd physical_mass_, physical_damping_, physical_stiffness_;
  Eigen::MatrixXd physical_flexibility_;  // K_eff^-1
  Eigen::VectorXd physical_load_, physical_u_, physical_v_, physical_a_, physical_pred_;
  Eigen::VectorXd physical_abar_, physical_vbar_, physical_rhs_, physical_force_;

  // Position of each entry of dofs() in L (modal) or in the physical block; -1 if not there.
  std::array<int, LocalNonlinearity::kMaxDofs> modal_position_, physical_position_;

  // Variable step.
  std::vector<StepLevel> levels_;            // levels_[l].span = 2^l; levels_[0]: time_step
  std::vector<LocalNonlinearity*> members_;  // the nonlinearities, for SmoothUntil
  std::vector<double> energy_scale_;         // 1 / (|lambda|^3 |weight|) per mode
  std::vector<double> lambda_abs_;           // |lambda| per mode (rad/s)
  int level_ = 0, next_level_ = 0, last_span_ = 1;
  long span_limit_ = 1;                                  // LimitNextSpan
  long local_stamp_ = 0;                                 // counts the changes of the local DOFs
  double fine_until_ = 0.0;                              // s: the dwell
  double force_norm_ = 0.0, previous_force_norm_ = 0.0;  // N at the last two steps
  int previous_span_ = 1;
  double previous_h_ = 0.0;  // s, the last step's length (the residual's backward differences)

  double time_ = 0.0;
  Eigen::VectorXd u_, v_, a_;
  IntegratorStats stats_;
};

}  // namespace wt
