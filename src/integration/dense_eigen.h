// Dense eigensolvers of the modal solver's setup, on LAPACK (Anderson et al., LAPACK Users'
// Guide, 3rd ed., SIAM 1999). Debian's OpenBLAS supplies an optimised LAPACK; Eigen's own
// solvers are unblocked and about three times slower at the paper case's size (726 DOFs).
#pragma once

#include <Eigen/Dense>
#include <string>

namespace wt {

// K x = w M x for the eigenvalues w <= upper (K, M symmetric, M positive definite), ascending,
// with x^T M x = 1: Cholesky reduction to standard form (dpotrf, dsygst), the relatively robust
// representations algorithm on the selected range (dsyevr), back-substitution (dtrtrs).
struct SymmetricEigenResult {
  Eigen::VectorXd eigenvalues;   // ascending, <= upper
  Eigen::MatrixXd eigenvectors;  // n x count, M-orthonormal
};
SymmetricEigenResult GeneralizedSymmetricEigen(const Eigen::MatrixXd& stiffness,
                                               const Eigen::MatrixXd& mass, double upper);

// Every eigenpair of K x = w M x (K, M symmetric, M positive definite), ascending, x^T M x = 1:
// divide and conquer (dsygvd). At the size of a Ritz basis (m = 248) it takes a third of the
// time of the dsyevr path above asked for every pair.
SymmetricEigenResult GeneralizedSymmetricEigenAll(const Eigen::MatrixXd& stiffness,
                                                  const Eigen::MatrixXd& mass);

// All eigenvalues and right eigenvectors of a real square matrix (dgeev): the QR algorithm with
// aggressive early deflation. Eigenvectors have unit 2-norm.
struct RealEigenResult {
  Eigen::VectorXcd eigenvalues;
  Eigen::MatrixXcd eigenvectors;
};
RealEigenResult RealEigen(const Eigen::MatrixXd& matrix);

// a * b for real matrices (dgemm).
Eigen::MatrixXd RealProduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// a^T * b for real matrices (dgemm, no copy of the transpose).
Eigen::MatrixXd RealTransposeProduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// a * b for a real a and a complex b, as two real matrix products (dgemm).
Eigen::MatrixXcd RealTimesComplex(const Eigen::MatrixXd& a, const Eigen::MatrixXcd& b);

// The file of the shared library that provides BLAS's dgemm to the process, or "" if unknown:
// with several BLAS installed (Ceres may bring ATLAS), the first one loaded serves LAPACK too.
std::string BlasLibrary();

// Makes a multithreaded BLAS (OpenBLAS) run in the caller's thread: wheeltrack parallelises
// over runs, not inside one. Called by the functions above; idempotent.
void UseSingleThreadedBlas();

}  // namespace wt
