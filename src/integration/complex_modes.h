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
//
// Basis reuse (ComplexModes::Shared). Two tracks with the same mass and stiffness but another
// damping (a pad damping finite-difference column) share the undamped basis as it is: the result
// is bit-identical to a fresh setup. This exact reuse is always on (it changes nothing).
// With options.reuse_basis, a track whose mass matrix and stiffness pattern equal those of the
// reference track (the same topology, other support values) starts from the reference's basis V
// and improves it by subspace iteration, V' = K^-1 M V, with Rayleigh-Ritz on (V'^T K V',
// V'^T M V') (Bathe, Finite Element Procedures, 1996, sec. 11.6), until the Ritz pairs up to the
// cutoff meet reuse_tolerance; otherwise the exact eigensolution. If the reference's vectors
// already meet it (a finite-difference step of a stiffness), one Rayleigh-Ritz on span(V) and
// no solve. The damped problem is then solved as for an exact basis.
// Reproducibility: the reference of a mass matrix and pattern is the first track of that
// topology whose setup starts in the process, solved exactly, never replaced (concurrent callers
// wait for it). The modes of a parameter set depend only on that set and the first one, not on
// the order in which threads evaluate the others (a calibration evaluates its start point
// first, alone); the same inputs give the same bits (single-threaded BLAS).
// Paper track (726 DOFs), 10-40 % support changes: one iteration, residual <= 1.1e-4, the
// eigenvalues within 7e-7 of the exact setup's on the same 230 vectors; setup 0.09-0.10 s
// against 0.20-0.21 s exact, of which the damped dgeev of size 2m = 460 takes 0.065-0.07 s
// (eigenvalues alone would take two thirds of it): the floor of this design. Memory: each cached
// track also keeps its basis (n x m doubles, half its shapes), and each reference stays for the
// life of the process (at most 8 topologies).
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
  // Shared(): start from the Ritz basis of the reference track of the same mass matrix and
  // stiffness pattern and improve it by subspace iteration (see "Basis reuse" above).
  bool reuse_basis = false;
  // Subspace iteration stops when every Ritz pair up to the cutoff has the relative residual
  // ||K v - w^2 M v|| / (w^2 ||M v||) <= reuse_tolerance, or falls back to the exact undamped
  // eigensolution after reuse_max_iterations solves with K.
  double reuse_tolerance = 1e-3;  // -
  int reuse_max_iterations = 6;   // -
  // The iterated basis keeps the reference's vectors up to min(basis_factor,
  // reuse_basis_factor) * cutoff: fewer vectors for the damped dgeev of size 2m (paper case: 230
  // instead of 248, the dgeev a quarter faster). The residual flexibility restores the static
  // part of the dropped ones: the full paper run against the direct solver deviates as with the
  // full basis (vehicle accel 6.90e-4 against 6.85e-4, rail accel 1.3e-3 against 1.6e-3).
  double reuse_basis_factor = 1.1;  // -
  bool IsValid(std::string* error) const;
};

// The undamped Ritz basis of one track: K v = w^2 M v on a subspace, v^T M v = 1.
struct UndampedBasis {
  Eigen::VectorXd eigenvalues;  // w^2 [rad^2/s^2], ascending
  Eigen::MatrixXd vectors;      // dofs x basis size, M-orthonormal
  int iterations = 0;           // solves with K of the subspace iteration; 0: exact eigensolution
  double max_residual = 0.0;    // of the Ritz pairs up to the cutoff (iterated bases only)
};

// Where the time of one setup went (seconds), for benchmarks.
struct ComplexModesTimes {
  double factor = 0, undamped = 0, iteration_solves = 0, iteration_eigen = 0,
         iteration_products = 0, damped_eigen = 0, products = 0;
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
  const UndampedBasis& basis() const { return *basis_; }
  const ComplexModesTimes& times() const { return times_; }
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

  // Forgets every cached track and reference basis (tests of the reuse order).
  static void ClearSharedCache();

  // K^-1 load.
  Eigen::VectorXd SolveStatic(const Eigen::VectorXd& load) const;
  // K^-1 e_dof (computed on first use; thread-safe).
  const Eigen::VectorXd& StaticResponse(int dof) const;

 private:
  // start: a basis to improve by subspace iteration; known: the track's own basis, as it is.
  ComplexModes(const Eigen::SparseMatrix<double>& mass, const Eigen::SparseMatrix<double>& damping,
               const Eigen::SparseMatrix<double>& stiffness, const ComplexModesOptions& options,
               std::shared_ptr<const UndampedBasis> known, const UndampedBasis* start);
  // The subspace iteration from `start`; null if it does not converge.
  std::shared_ptr<const UndampedBasis> IterateBasis(const Eigen::SparseMatrix<double>& mass,
                                                    const Eigen::SparseMatrix<double>& stiffness,
                                                    const ComplexModesOptions& options,
                                                    const UndampedBasis& start);
  void SolveDamped(const Eigen::SparseMatrix<double>& damping, double cutoff);

  Eigen::VectorXcd eigenvalues_;
  Eigen::VectorXcd static_factors_;  // weight_j / (-lambda_j)
  Eigen::VectorXd weights_;
  Eigen::MatrixXcd shapes_;
  int basis_size_ = 0;
  std::shared_ptr<const UndampedBasis> basis_;
  ComplexModesTimes times_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> stiffness_factor_;
  mutable std::mutex static_mutex_;
  mutable std::vector<Eigen::VectorXd> static_responses_;
  mutable std::vector<char> have_static_response_;
};

}  // namespace wt
