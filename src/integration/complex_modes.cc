#include "integration/complex_modes.h"

#include <cmath>
#include <cstdint>
#include <numbers>

#include "base/errors.h"
#include "integration/dense_eigen.h"

namespace wt {

bool ComplexModesOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(cutoff_hz > 0) || !std::isfinite(cutoff_hz)) return fail("cutoff_hz must be > 0");
  if (!(basis_factor >= 1) || !std::isfinite(basis_factor))
    return fail("basis_factor must be >= 1");
  return true;
}

ComplexModes::ComplexModes(const Eigen::SparseMatrix<double>& mass,
                           const Eigen::SparseMatrix<double>& damping,
                           const Eigen::SparseMatrix<double>& stiffness,
                           const ComplexModesOptions& options) {
  std::string error;
  WT_CHECK(options.IsValid(&error), error);
  const int n = static_cast<int>(mass.rows());
  WT_CHECK(n > 0 && mass.cols() == n && damping.rows() == n && stiffness.rows() == n,
           "complex modes need square matrices of one size");
  stiffness_factor_.compute(stiffness);
  if (stiffness_factor_.info() != Eigen::Success)
    throw SimulationError("the track stiffness matrix is singular: the track is not supported");
  static_responses_.resize(n);
  have_static_response_.assign(n, 0);

  // Undamped modes (K phi = w^2 M phi, phi^T M phi = 1) up to the basis frequency.
  const double cutoff = 2 * std::numbers::pi * options.cutoff_hz;
  const double basis_limit = options.basis_factor * cutoff;
  const SymmetricEigenResult undamped = GeneralizedSymmetricEigen(
      Eigen::MatrixXd(stiffness), Eigen::MatrixXd(mass), basis_limit * basis_limit);
  const int m = static_cast<int>(undamped.eigenvalues.size());
  basis_size_ = m;
  if (m == 0) {
    shapes_.resize(n, 0);
    static_factors_.resize(0);
    return;
  }
  const Eigen::MatrixXd& basis = undamped.eigenvectors;
  const Eigen::MatrixXd reduced_damping = basis.transpose() * (damping * basis);

  // Reduced first-order problem y' = S y, y = [q; q'].
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  state.topRightCorner(m, m).setIdentity();
  state.bottomLeftCorner(m, m).diagonal() = -undamped.eigenvalues;
  state.bottomRightCorner(m, m) = -reduced_damping;
  const RealEigenResult solver = RealEigen(state);

  std::vector<int> kept;
  for (int j = 0; j < 2 * m; ++j) {
    const Complex lambda = solver.eigenvalues(j);
    if (std::abs(lambda) > cutoff) continue;
    if (lambda.imag() < -1e-10 * std::abs(lambda)) continue;  // the conjugate is kept
    kept.push_back(j);
  }
  const int count = static_cast<int>(kept.size());
  eigenvalues_.resize(count);
  weights_.resize(count);
  Eigen::MatrixXcd reduced_shapes(m, count);
  for (int c = 0; c < count; ++c) {
    const int j = kept[c];
    Complex lambda = solver.eigenvalues(j);
    Eigen::VectorXcd q = solver.eigenvectors.col(j).head(m);
    const bool real = std::abs(lambda.imag()) <= 1e-10 * std::abs(lambda);
    if (real) {
      lambda = lambda.real();
      // A real eigenvector up to a complex phase: rotate it onto the real axis.
      Eigen::Index big;
      q.cwiseAbs().maxCoeff(&big);
      q *= std::abs(q(big)) / q(big);
      q = q.real().cast<Complex>();
    }
    const Complex norm = q.transpose() * (2.0 * lambda * q + reduced_damping * q);
    WT_CHECK(std::abs(norm) > 0, "a complex mode has zero norm");
    q /= std::sqrt(norm);
    eigenvalues_(c) = lambda;
    weights_(c) = real ? 1.0 : 2.0;
    reduced_shapes.col(c) = q;
  }
  shapes_ = RealTimesComplex(basis, reduced_shapes);
  static_factors_ = weights_.cast<Complex>().cwiseQuotient(-eigenvalues_);
}

namespace {

// FNV-1a over the bytes of the matrices' values and pattern and of the options.
std::uint64_t Fingerprint(const std::vector<const Eigen::SparseMatrix<double>*>& matrices,
                          const ComplexModesOptions& options) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  };
  for (const auto* m : matrices) {
    Eigen::SparseMatrix<double> c = *m;
    c.makeCompressed();
    const Eigen::Index rows = c.rows(), nnz = c.nonZeros();
    mix(&rows, sizeof(rows));
    mix(&nnz, sizeof(nnz));
    mix(c.valuePtr(), sizeof(double) * nnz);
    mix(c.innerIndexPtr(), sizeof(int) * nnz);
    mix(c.outerIndexPtr(), sizeof(int) * (c.outerSize() + 1));
  }
  mix(&options.cutoff_hz, sizeof(double));
  mix(&options.basis_factor, sizeof(double));
  return hash;
}

}  // namespace

std::shared_ptr<const ComplexModes> ComplexModes::Shared(
    const Eigen::SparseMatrix<double>& mass, const Eigen::SparseMatrix<double>& damping,
    const Eigen::SparseMatrix<double>& stiffness, const ComplexModesOptions& options) {
  constexpr size_t kEntries = 4;  // the most recent parameter sets
  static std::mutex mutex;
  static std::vector<std::pair<std::uint64_t, std::shared_ptr<const ComplexModes>>> cache;
  const std::uint64_t key = Fingerprint({&mass, &damping, &stiffness}, options);
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [k, modes] : cache)
      if (k == key) return modes;
  }
  auto modes = std::make_shared<const ComplexModes>(mass, damping, stiffness, options);
  std::lock_guard<std::mutex> lock(mutex);
  cache.emplace_back(key, modes);
  if (cache.size() > kEntries) cache.erase(cache.begin());
  return modes;
}

double ComplexModes::highest_frequency_hz() const {
  return size() == 0 ? 0.0 : eigenvalues_.cwiseAbs().maxCoeff() / (2 * std::numbers::pi);
}

Eigen::VectorXd ComplexModes::SolveStatic(const Eigen::VectorXd& load) const {
  WT_CHECK(load.size() == dofs(), "static load of the wrong size");
  return stiffness_factor_.solve(load);
}

const Eigen::VectorXd& ComplexModes::StaticResponse(int dof) const {
  WT_CHECK(dof >= 0 && dof < dofs(), "static response of a DOF out of range");
  std::lock_guard<std::mutex> lock(static_mutex_);
  if (!have_static_response_[dof]) {
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(dofs());
    unit(dof) = 1.0;
    static_responses_[dof] = stiffness_factor_.solve(unit);
    have_static_response_[dof] = 1;
  }
  return static_responses_[dof];
}

Eigen::MatrixXd ComplexModes::ResidualFlexibility(const std::vector<int>& rows,
                                                  const std::vector<int>& cols) const {
  const auto row_count = static_cast<Eigen::Index>(rows.size());
  const auto col_count = static_cast<Eigen::Index>(cols.size());
  // The rows of the shapes gathered once (a row of the column-major shapes is strided).
  Eigen::MatrixXcd row_shapes(row_count, size()), col_shapes(col_count, size());
  for (Eigen::Index a = 0; a < row_count; ++a) row_shapes.row(a) = shapes_.row(rows[a]);
  for (Eigen::Index b = 0; b < col_count; ++b)
    col_shapes.row(b) = shapes_.row(cols[b]).cwiseProduct(static_factors_.transpose());
  Eigen::MatrixXd r = -(row_shapes * col_shapes.transpose()).real();
  for (Eigen::Index b = 0; b < col_count; ++b) {
    const Eigen::VectorXd& column = StaticResponse(cols[b]);
    for (Eigen::Index a = 0; a < row_count; ++a) r(a, b) += column(rows[a]);
  }
  return r;
}

}  // namespace wt
