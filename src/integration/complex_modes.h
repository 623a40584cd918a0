// Complex modes of a non-proportionally damped linear system M u'' + C u' + K u = f, in the
// symmetric first-order form (Foss 1958; Veletsos & Ventura, Earthq. Eng. Struct. Dyn. 14 (1986)
// 217-243):
//
//   A z' = B z + [f; 0],  z = [u; u'],  A = [C M; M 0],  B = [-K 0; 0 M],
//   (lambda^2 M + lambda C + K) phi = 0,  psi = [phi; lambda phi],
//   phi^T (2 lambda M + C) phi = 1  (normalisation),
//
// so that each modal coordinate obeys eta' = lambda eta + phi^T f and u = sum_j phi_j eta_j.
// Only the modes with |lambda| <= the cutoff are kept; of each complex-conjugate pair only the
// member with Im(lambda) > 0 is stored, with weight 2 (u = Re sum_j weight_j phi_j eta_j).
//
// The modes come from a Rayleigh-Ritz reduction: the undamped modes of (K, M) up to
// basis_factor * cutoff span the space, the damping is projected on it, and the reduced
// state-space problem is solved densely. What the truncation leaves out is restored by the
// static residual flexibility (ResidualFlexibility).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <complex>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace wt {

struct ComplexModesOptions {
  double cutoff_hz = 20000.0;  // Hz, keep the modes with |lambda| / 2 pi <= cutoff
  double basis_factor = 1.5;   // -, undamped modes up to basis_factor * cutoff span the basis
  // Shared(): start from the Ritz basis of an earlier track of the same mass matrix and
  // pattern (one subspace iteration) instead of a full undamped eigensolution.
  bool reuse_basis = false;
  bool IsValid(std::string* error) const;
};

class ComplexModes {
 public:
  using Complex = std::complex<double>;
  // mass, damping, stiffness: symmetric, the same size; stiffness positive definite.
  ComplexModes(const Eigen::SparseMatrix<double>& mass, const Eigen::SparseMatrix<double>& damping,
               const Eigen::SparseMatrix<double>& stiffness, const ComplexModesOptions& options);

  int size() const { return static_cast<int>(eigenvalues_.size()); }  // kept modes
  int dofs() const { return static_cast<int>(shapes_.rows()); }
  int basis_size() const { return basis_size_; }  // undamped modes in the Ritz basis
  const Eigen::VectorXcd& eigenvalues() const { return eigenvalues_; }  // rad/s
  const Eigen::VectorXd& weights() const { return weights_; }           // 1 or 2
  const Eigen::MatrixXcd& shapes() const { return shapes_; }            // dofs x size
  double highest_frequency_hz() const;                                  // of the kept modes

  // Static flexibility K^-1 restricted to rows `rows` and columns `cols`, minus the static part
  // of the kept modes, Re sum_j weight_j phi_j phi_j^T / (-lambda_j).
  Eigen::MatrixXd ResidualFlexibility(const std::vector<int>& rows,
                                      const std::vector<int>& cols) const;
  // The modes of (mass, damping, stiffness), shared with earlier calls for the same matrices and
  // options (a small process-wide cache: sweeps and fits over vehicle, wheel or speed
  // parameters reuse the track's modes). Thread-safe.
  static std::shared_ptr<const ComplexModes> Shared(const Eigen::SparseMatrix<double>& mass,
                                                    const Eigen::SparseMatrix<double>& damping,
                                                    const Eigen::SparseMatrix<double>& stiffness,
                                                    const ComplexModesOptions& options);

  // K^-1 load.
  Eigen::VectorXd SolveStatic(const Eigen::VectorXd& load) const;
  // K^-1 e_dof (computed on first use; thread-safe).
  const Eigen::VectorXd& StaticResponse(int dof) const;

 private:
  Eigen::VectorXcd eigenvalues_;
  Eigen::VectorXcd static_factors_;  // weight_j / (-lambda_j)
  Eigen::VectorXd weights_;
  Eigen::MatrixXcd shapes_;
  int basis_size_ = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> stiffness_factor_;
  mutable std::mutex static_mutex_;
  mutable std::vector<Eigen::VectorXd> static_responses_;
  mutable std::vector<char> have_static_response_;
};

}  // namespace wt
