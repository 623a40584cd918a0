#include "integration/dense_eigen.h"

#include <dlfcn.h>

#include <limits>
#include <mutex>
#include <vector>

#include "base/errors.h"

// LAPACK's Fortran interface (column-major; every argument by pointer; character lengths are
// not passed: each character argument here is a single letter).
extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dsygst_(const int* itype, const char* uplo, const int* n, double* a, const int* lda,
             const double* b, const int* ldb, int* info);
void dsyevr_(const char* jobz, const char* range, const char* uplo, const int* n, double* a,
             const int* lda, const double* vl, const double* vu, const int* il, const int* iu,
             const double* abstol, int* m, double* w, double* z, const int* ldz, int* isuppz,
             double* work, const int* lwork, int* iwork, const int* liwork, int* info);
void dtrtrs_(const char* uplo, const char* trans, const char* diag, const int* n, const int* nrhs,
             const double* a, const int* lda, double* b, const int* ldb, int* info);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc);
void dsygvd_(const int* itype, const char* jobz, const char* uplo, const int* n, double* a,
             const int* lda, double* b, const int* ldb, double* w, double* work, const int* lwork,
             int* iwork, const int* liwork, int* info);
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info);
}

namespace wt {

void UseSingleThreadedBlas() {
  static std::once_flag once;
  std::call_once(once, [] {
    // OpenBLAS's pthread build starts one thread per core when it loads; other BLAS have no
    // such symbols. Those threads spin (sched_yield) for their first ~0.1 s of CPU, on the cores
    // the runs need, and are never used with one thread: stopped here.
    using SetThreads = void (*)(int);
    using Shutdown = int (*)();
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
    if (auto stop = reinterpret_cast<Shutdown>(dlsym(RTLD_DEFAULT, "blas_thread_shutdown_")))
      stop();
  });
}

std::string BlasLibrary() {
  Dl_info info;
  void* symbol = dlsym(RTLD_DEFAULT, "dgemm_");
  if (symbol && dladdr(symbol, &info) && info.dli_fname) return info.dli_fname;
  return "";
}

namespace {

// op(a) b by dgemm, op(a) = a or a^T.
Eigen::MatrixXd Gemm(bool transpose_a, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  UseSingleThreadedBlas();
  const int m = static_cast<int>(transpose_a ? a.cols() : a.rows());
  const int k = static_cast<int>(transpose_a ? a.rows() : a.cols());
  const int n = static_cast<int>(b.cols());
  WT_CHECK(k == b.rows(), "dense product: inner sizes differ");
  Eigen::MatrixXd product(m, n);
  if (m == 0 || n == 0) return product;
  if (k == 0) return product.setZero();
  const double one = 1.0, zero = 0.0;
  const int lda = static_cast<int>(a.rows());
  dgemm_(transpose_a ? "T" : "N", "N", &m, &n, &k, &one, a.data(), &lda, b.data(), &k, &zero,
         product.data(), &m);
  return product;
}

}  // namespace

Eigen::MatrixXd RealProduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return Gemm(false, a, b);
}

Eigen::MatrixXd RealTransposeProduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return Gemm(true, a, b);
}

Eigen::MatrixXcd RealTimesComplex(const Eigen::MatrixXd& a, const Eigen::MatrixXcd& b) {
  WT_CHECK(a.cols() == b.rows(), "RealTimesComplex: inner sizes differ");
  Eigen::MatrixXcd product(a.rows(), b.cols());
  product.real() = RealProduct(a, b.real());
  product.imag() = RealProduct(a, b.imag());
  return product;
}

SymmetricEigenResult GeneralizedSymmetricEigen(const Eigen::MatrixXd& stiffness,
                                               const Eigen::MatrixXd& mass, double upper) {
  UseSingleThreadedBlas();
  const int n = static_cast<int>(stiffness.rows());
  WT_CHECK(n > 0 && stiffness.cols() == n && mass.rows() == n && mass.cols() == n,
           "the eigenproblem needs square matrices of one size");
  Eigen::MatrixXd a = stiffness, b = mass;
  int info = 0;
  const int itype = 1;
  dpotrf_("L", &n, b.data(), &n, &info);
  if (info != 0) throw SimulationError("the track mass matrix is not positive definite");
  dsygst_(&itype, "L", &n, a.data(), &n, b.data(), &n, &info);
  WT_CHECK(info == 0, "dsygst failed");

  const double lower = std::numeric_limits<double>::lowest(), abstol = 0.0;
  const int none = 0;
  int found = 0, lwork = -1, liwork = -1, iwork_query = 0;
  double work_query = 0.0;
  Eigen::VectorXd values(n);
  Eigen::MatrixXd vectors(n, n);
  std::vector<int> support(2 * static_cast<size_t>(n));
  dsyevr_("V", "V", "L", &n, a.data(), &n, &lower, &upper, &none, &none, &abstol, &found,
          values.data(), vectors.data(), &n, support.data(), &work_query, &lwork, &iwork_query,
          &liwork, &info);
  WT_CHECK(info == 0, "dsyevr workspace query failed");
  lwork = static_cast<int>(work_query);
  liwork = iwork_query;
  std::vector<double> work(lwork);
  std::vector<int> iwork(liwork);
  dsyevr_("V", "V", "L", &n, a.data(), &n, &lower, &upper, &none, &none, &abstol, &found,
          values.data(), vectors.data(), &n, support.data(), work.data(), &lwork, iwork.data(),
          &liwork, &info);
  if (info != 0) throw SimulationError("the undamped eigenproblem of the track did not converge");
  // x = L^-T z.
  if (found > 0) {
    dtrtrs_("L", "T", "N", &n, &found, b.data(), &n, vectors.data(), &n, &info);
    WT_CHECK(info == 0, "dtrtrs failed");
  }
  SymmetricEigenResult result;
  result.eigenvalues = values.head(found);
  result.eigenvectors = vectors.leftCols(found);
  return result;
}

SymmetricEigenResult GeneralizedSymmetricEigenAll(const Eigen::MatrixXd& stiffness,
                                                  const Eigen::MatrixXd& mass) {
  UseSingleThreadedBlas();
  const int n = static_cast<int>(stiffness.rows());
  WT_CHECK(n > 0 && stiffness.cols() == n && mass.rows() == n && mass.cols() == n,
           "the eigenproblem needs square matrices of one size");
  SymmetricEigenResult result;
  result.eigenvectors = stiffness;
  result.eigenvalues.resize(n);
  Eigen::MatrixXd b = mass;
  const int itype = 1;
  int lwork = -1, liwork = -1, iwork_query = 0, info = 0;
  double work_query = 0.0;
  dsygvd_(&itype, "V", "L", &n, result.eigenvectors.data(), &n, b.data(), &n,
          result.eigenvalues.data(), &work_query, &lwork, &iwork_query, &liwork, &info);
  WT_CHECK(info == 0, "dsygvd workspace query failed");
  lwork = static_cast<int>(work_query);
  liwork = iwork_query;
  std::vector<double> work(lwork);
  std::vector<int> iwork(liwork);
  dsygvd_(&itype, "V", "L", &n, result.eigenvectors.data(), &n, b.data(), &n,
          result.eigenvalues.data(), work.data(), &lwork, iwork.data(), &liwork, &info);
  if (info > n) throw SimulationError("a reduced mass matrix is not positive definite");
  if (info != 0) throw SimulationError("a reduced undamped eigenproblem did not converge");
  return result;
}

RealEigenResult RealEigen(const Eigen::MatrixXd& matrix) {
  UseSingleThreadedBlas();
  const int n = static_cast<int>(matrix.rows());
  WT_CHECK(n > 0 && matrix.cols() == n, "the eigenproblem needs a square matrix");
  Eigen::MatrixXd a = matrix, right(n, n);
  Eigen::VectorXd real(n), imag(n);
  double left = 0.0, work_query = 0.0;
  const int one = 1;
  int lwork = -1, info = 0;
  dgeev_("N", "V", &n, a.data(), &n, real.data(), imag.data(), &left, &one, right.data(), &n,
         &work_query, &lwork, &info);
  WT_CHECK(info == 0, "dgeev workspace query failed");
  lwork = static_cast<int>(work_query);
  std::vector<double> work(lwork);
  dgeev_("N", "V", &n, a.data(), &n, real.data(), imag.data(), &left, &one, right.data(), &n,
         work.data(), &lwork, &info);
  if (info != 0) throw SimulationError("the damped eigenproblem of the track did not converge");
  RealEigenResult result;
  result.eigenvalues.resize(n);
  result.eigenvectors.resize(n, n);
  for (int j = 0; j < n; ++j) {
    result.eigenvalues(j) = {real(j), imag(j)};
    if (imag(j) == 0.0) {
      result.eigenvectors.col(j) = right.col(j).cast<std::complex<double>>();
    } else {
      // A conjugate pair occupies columns j (real part) and j + 1 (imaginary part).
      WT_CHECK(j + 1 < n && imag(j) > 0.0 && imag(j + 1) == -imag(j), "dgeev pair layout");
      result.eigenvalues(j + 1) = {real(j + 1), imag(j + 1)};
      for (int i = 0; i < n; ++i) {
        result.eigenvectors(i, j) = {right(i, j), right(i, j + 1)};
        result.eigenvectors(i, j + 1) = {right(i, j), -right(i, j + 1)};
      }
      ++j;
    }
  }
  return result;
}

}  // namespace wt
