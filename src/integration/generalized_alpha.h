// Generalized-alpha time integration (Chung & Hulbert, J. Appl. Mech. 60 (1993) 371-375), with
// Newmark's average acceleration (Newmark, J. Eng. Mech. Div. 85 (1959) 67-94) and HHT-alpha
// (Hilber, Hughes & Taylor, Earthq. Eng. Struct. Dyn. 5 (1977) 283-292) as parameter choices:
//
//   M a_{n+1-am} + C v_{n+1-af} + K u_{n+1-af} = f_const + f_local,{n+1-af},
//   x_{n+1-a} = (1 - a) x_{n+1} + a x_n,
//   u_{n+1} = u_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1}),
//   v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1}).
//
// The effective matrix is factored once (sparse LDL^T). The local nonlinearities are solved
// inside each step by LocalNewton on their DOFs S, with u_S = u_pred + H f_S,
// H = (1 - alpha_f) K_eff^-1 on S from precomputed responses of the factored system to unit
// loads on S, and v_S = gamma / (beta dt) u_S + v_bar; nothing is lagged by a step.
#pragma once

#include <Eigen/SparseCholesky>
#include <memory>
#include <string>
#include <vector>

#include "integration/local_newton.h"
#include "integration/local_nonlinearity_set.h"
#include "integration/second_order_system.h"
#include "integration/time_integrator.h"

namespace wt {

struct GeneralizedAlphaOptions {
  double alpha_m = 0.0;  // weight of a_n in the inertia term
  double alpha_f = 0.0;  // weight of the old state in the other terms
  double beta = 0.25;
  double gamma = 0.5;
  double time_step = 5e-6;  // s
  // The local Newton solve of each step (full Newton: the Jacobian is refreshed every
  // iteration).
  LocalNewtonOptions newton;

  static GeneralizedAlphaOptions Newmark(double dt);
  // Chung-Hulbert optimal parameters for spectral radius rho_inf in [0, 1].
  static GeneralizedAlphaOptions ChungHulbert(double dt, double rho_infinity);
  // HHT with alpha in [0, 1/3] (alpha_f = alpha, alpha_m = 0).
  static GeneralizedAlphaOptions Hht(double dt, double alpha);
  bool IsValid(std::string* error) const;
};

class GeneralizedAlpha final : public TimeIntegrator {
 public:
  // Not copyable or movable: the local solve points at this object's own nonlinearity set.
  GeneralizedAlpha(const GeneralizedAlpha&) = delete;
  GeneralizedAlpha& operator=(const GeneralizedAlpha&) = delete;
  // `system` and the nonlinearities must outlive the integrator. Several nonlinearities are
  // solved together in each step (LocalNonlinearitySet); null entries are skipped.
  GeneralizedAlpha(const SecondOrderSystem& system,
                   std::span<LocalNonlinearity* const> nonlinearities,
                   const GeneralizedAlphaOptions& options);
  GeneralizedAlpha(const SecondOrderSystem& system, LocalNonlinearity* nonlinearity,
                   const GeneralizedAlphaOptions& options)
      : GeneralizedAlpha(system, std::span<LocalNonlinearity* const>(&nonlinearity, 1), options) {}

  void Initialize(double t0, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                  const Eigen::VectorXd& a0) override;
  void Step() override;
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
  // predicted_ = K_eff^-1 (the step's load with f_local,n+1 = 0).
  void Predict();
  // Solves the local nonlinearities on `dofs` and adds their response to predicted_.
  void SolveLocal(std::span<const int> dofs, long step_index, double t_next);

  const SecondOrderSystem& system_;
  LocalNonlinearitySet local_set_;
  LocalNonlinearity* nonlinearity_;  // &local_set_, or null without nonlinearities
  GeneralizedAlphaOptions options_;
  LocalNewton newton_;
  Eigen::SimplicialLDLT<SparseMatrix> factor_;
  // Responses K_eff^-1 e_p for every potential local DOF p (one column each).
  Eigen::MatrixXd responses_;
  std::vector<int> response_column_;  // DOF -> column of responses_, -1 if none

  double time_ = 0.0;
  Eigen::VectorXd u_, v_, a_;
  Eigen::VectorXd rhs_, work_, predicted_, a_bar_, v_bar_;
  IntegratorStats stats_;
};

}  // namespace wt
