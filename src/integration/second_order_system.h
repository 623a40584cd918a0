// The contract between a model and a time integrator (cf. MFEM's SecondOrderTimeDependentOperator):
//
//   M a + C v + K u = f_const + f_local(t, u_S, v_S)
//
// M, C, K are constant and sparse; f_local acts on a small, time-dependent set S of DOFs (the
// contact, nonlinear supports: LocalNonlinearitySet joins several) and is the only
// nonlinearity. The integrator knows nothing else about the physics.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <span>
#include <vector>

namespace wt {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct SecondOrderSystem {
  SparseMatrix mass, damping, stiffness;
  Eigen::VectorXd constant_load;
  int size() const { return static_cast<int>(constant_load.size()); }
};

class LocalNonlinearity {
 public:
  // The contact's (track/track_schema.h, kContactDofBudget) and the nonlinear supports'.
  static constexpr int kMaxDofs = 96;
  using LocalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
  using LocalMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxDofs>;

  virtual ~LocalNonlinearity() = default;
  // Every DOF that may belong to S during the run (for precomputed responses).
  virtual std::vector<int> PotentialDofs() const = 0;
  // Fixes S and the explicit geometry for the state at time t.
  virtual void BeginStep(double t) = 0;
  virtual std::span<const int> dofs() const = 0;
  // Load on the DOFs of S (same sign as f_const) at local displacements u and velocities v, and
  // its Jacobians. Any of the output pointers may be null. Entry i of u, v and force belongs
  // to dofs()[i]; dforce_du(i, j) = d force(i) / d u(j), row i the loaded DOF dofs()[i], column
  // j the displaced DOF dofs()[j] (likewise dforce_dv). Same sign as the force: a spring to
  // ground on DOF i, force(i) = -k u(i), has dforce_du(i, i) = -k; the integrators' Jacobian is
  // I - H (dforce_du + dforce_dv V) (local_newton.h). The outputs are resized to |S|.
  virtual void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                        LocalMatrix* dforce_du, LocalMatrix* dforce_dv) = 0;
  // The last Evaluate is the accepted state of the step.
  virtual void AcceptStep() = 0;
  // A hint for a variable-step integrator: up to which time (>= t) the excitation this
  // nonlinearity adds stays smooth enough for a long step, given the accepted state at t. The
  // integrator takes fine steps from then on and never steps over it. The default, t, means
  // "no hint": always fine steps.
  virtual double SmoothUntil(double t) const { return t; }

  // The accepted state at time t with the whole system at (u, v), as an integrator's initial
  // state: BeginStep(t), Evaluate at the values of dofs(), AcceptStep. Returns the force on
  // dofs().
  LocalVector AcceptStateAt(double t, const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    BeginStep(t);
    const std::span<const int> local = dofs();
    const auto m = static_cast<Eigen::Index>(local.size());
    LocalVector u_local(m), v_local(m), force;
    for (Eigen::Index i = 0; i < m; ++i) {
      u_local(i) = u(local[i]);
      v_local(i) = v(local[i]);
    }
    Evaluate(u_local, v_local, &force, nullptr, nullptr);
    AcceptStep();
    return force;
  }
};

}  // namespace wt
