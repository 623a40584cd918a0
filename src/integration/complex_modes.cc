#include "integration/complex_modes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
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
  if (!(reuse_tolerance > 0 && reuse_tolerance < 1))
    return fail("reuse_tolerance must be in (0, 1)");
  if (reuse_max_iterations < 1) return fail("reuse_max_iterations must be >= 1");
  if (!(reuse_basis_factor >= 1) || !std::isfinite(reuse_basis_factor))
    return fail("reuse_basis_factor must be >= 1");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The largest relative residual ||K v_j - w_j^2 M v_j|| / (w_j^2 ||M v_j||) of the pairs with
// w_j^2 <= limit (a non-positive w_j^2 counts as unconverged).
double MaxResidual(const Eigen::MatrixXd& kv, const Eigen::MatrixXd& mv,
                   const Eigen::VectorXd& values, double limit) {
  double worst = 0.0;
  for (int j = 0; j < values.size(); ++j) {
    if (values(j) > limit) continue;
    if (!(values(j) > 0)) return INFINITY;
    const double scale = values(j) * mv.col(j).norm();
    worst = std::max(worst, (kv.col(j) - values(j) * mv.col(j)).norm() / scale);
  }
  return worst;
}

// The number of eigenvalues of K phi = w^2 M phi below `shift` (Sylvester's law of inertia: the
// negative pivots of the LDL^T of K - shift M); -1 if the factorisation fails.
int CountEigenvaluesBelow(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass, double shift) {
  const Eigen::SparseMatrix<double> shifted = stiffness - shift * mass;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(shifted);
  if (factor.info() != Eigen::Success) return -1;
  const Eigen::VectorXd d = factor.vectorD();
  if (!d.allFinite() || (d.array() == 0.0).any()) return -1;
  return static_cast<int>((d.array() < 0.0).count());
}

// V^T A V for a sparse symmetric A on the DOFs it touches only (the dampers: pads and ballast,
// a fraction of the track's DOFs): two products of size m x |D| instead of m x n.
Eigen::MatrixXd ProjectSparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& v) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(v.cols());
  std::vector<int> position(n, -1), touched;
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
      for (const Eigen::Index dof : {it.row(), it.col()})
        if (position[dof] < 0) {
          position[dof] = 0;
          touched.push_back(static_cast<int>(dof));
        }
  std::sort(touched.begin(), touched.end());
  const int d = static_cast<int>(touched.size());
  if (d == 0) return Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < d; ++i) position[touched[i]] = i;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(d, d), rows(d, m);
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
      dense(position[it.row()], position[it.col()]) += it.value();
  for (int i = 0; i < d; ++i) rows.row(i) = v.row(touched[i]);
  return RealTransposeProduct(rows, RealProduct(dense, rows));
}

}  // namespace

ComplexModes::ComplexModes(const Eigen::SparseMatrix<double>& mass,
                           const Eigen::SparseMatrix<double>& damping,
                           const Eigen::SparseMatrix<double>& stiffness,
                           const ComplexModesOptions& options)
    : ComplexModes(mass, damping, stiffness, options, nullptr, nullptr) {}

ComplexModes::ComplexModes(const Eigen::SparseMatrix<double>& mass,
                           const Eigen::SparseMatrix<double>& damping,
                           const Eigen::SparseMatrix<double>& stiffness,
                           const ComplexModesOptions& options,
                           std::shared_ptr<const UndampedBasis> known, const UndampedBasis* start) {
  std::string error;
  WT_CHECK(options.IsValid(&error), error);
  const int n = static_cast<int>(mass.rows());
  WT_CHECK(n > 0 && mass.cols() == n && damping.rows() == n && stiffness.rows() == n,
           "complex modes need square matrices of one size");
  Clock::time_point clock = Clock::now();
  stiffness_factor_.compute(stiffness);
  if (stiffness_factor_.info() != Eigen::Success)
    throw SimulationError("the track stiffness matrix is singular: the track is not supported");
  static_responses_.resize(n);
  have_static_response_.assign(n, 0);
  times_.factor = Since(clock);

  // Undamped modes (K phi = w^2 M phi, phi^T M phi = 1) up to the basis frequency.
  const double cutoff = 2 * std::numbers::pi * options.cutoff_hz;
  clock = Clock::now();
  if (known) {
    WT_CHECK(known->vectors.rows() == n, "a cached basis of another size");
    basis_ = std::move(known);
  } else if (start && start->vectors.rows() == n && start->vectors.cols() > 0) {
    try {
      basis_ = IterateBasis(mass, stiffness, options, *start);
    } catch (const SimulationError&) {
      basis_ = nullptr;  // a failed reduced eigenproblem: the exact eigensolution below
    }
  }
  if (!basis_) {
    const double basis_limit = options.basis_factor * cutoff;
    SymmetricEigenResult undamped = GeneralizedSymmetricEigen(
        Eigen::MatrixXd(stiffness), Eigen::MatrixXd(mass), basis_limit * basis_limit);
    auto exact = std::make_shared<UndampedBasis>();
    exact->eigenvalues = std::move(undamped.eigenvalues);
    exact->vectors = std::move(undamped.eigenvectors);
    basis_ = std::move(exact);
  }
  times_.undamped = Since(clock);
  basis_size_ = static_cast<int>(basis_->eigenvalues.size());
  SolveDamped(damping, cutoff);
}

std::shared_ptr<const UndampedBasis> ComplexModes::IterateBasis(
    const Eigen::SparseMatrix<double>& mass, const Eigen::SparseMatrix<double>& stiffness,
    const ComplexModesOptions& options, const UndampedBasis& start) {
  const double cutoff = 2 * std::numbers::pi * options.cutoff_hz;
  const double cutoff_squared = cutoff * cutoff;
  const double keep = std::min(options.basis_factor, options.reuse_basis_factor) * cutoff;
  int m = 0;
  while (m < start.eigenvalues.size() && start.eigenvalues(m) <= keep * keep) ++m;
  if (m == 0) return nullptr;
  Clock::time_point clock = Clock::now();
  Eigen::MatrixXd v = start.vectors.leftCols(m), mv = mass * v, kv = stiffness * v, y,
                  reduced_stiffness;
  // The start vectors with their Rayleigh quotients: if they already meet the tolerance (a
  // small change of K), one Rayleigh-Ritz on span(V) finishes; otherwise iterate at once.
  Eigen::VectorXd values = v.cwiseProduct(kv).colwise().sum().transpose();
  const bool rayleigh_ritz_on_start =
      MaxResidual(kv, mv, values, cutoff_squared) <= options.reuse_tolerance;
  times_.iteration_products += Since(clock);
  for (int iteration = rayleigh_ritz_on_start ? 0 : 1;; ++iteration) {
    clock = Clock::now();
    if (iteration == 0) {
      y = v;
      reduced_stiffness = RealTransposeProduct(y, kv);
    } else {
      // y = K^-1 M v; then y^T K y = y^T M v.
      y = stiffness_factor_.solve(mv);
      times_.iteration_solves += Since(clock);
      clock = Clock::now();
      reduced_stiffness = RealTransposeProduct(y, mv);
    }
    Eigen::MatrixXd reduced_mass = RealTransposeProduct(y, Eigen::MatrixXd(mass * y));
    reduced_stiffness = 0.5 * (reduced_stiffness + reduced_stiffness.transpose()).eval();
    reduced_mass = 0.5 * (reduced_mass + reduced_mass.transpose()).eval();
    // Unit M-norm columns: the reduced problem is well scaled (the columns of K^-1 M v
    // shrink like 1 / w^2).
    const Eigen::VectorXd scale = reduced_mass.diagonal().cwiseSqrt().cwiseInverse();
    reduced_stiffness = scale.asDiagonal() * reduced_stiffness * scale.asDiagonal();
    reduced_mass = scale.asDiagonal() * reduced_mass * scale.asDiagonal();
    times_.iteration_products += Since(clock);
    clock = Clock::now();
    // Rayleigh-Ritz on span(y): (y^T K y) q = w^2 (y^T M y) q.
    SymmetricEigenResult ritz = GeneralizedSymmetricEigenAll(reduced_stiffness, reduced_mass);
    times_.iteration_eigen += Since(clock);
    clock = Clock::now();
    WT_CHECK(ritz.eigenvalues.size() == m, "the Rayleigh-Ritz problem lost vectors");
    v = RealProduct(y, scale.asDiagonal() * ritz.eigenvectors);
    mv = mass * v;
    kv = stiffness * v;
    values = std::move(ritz.eigenvalues);
    const double residual = MaxResidual(kv, mv, values, cutoff_squared);
    times_.iteration_products += Since(clock);
    if (residual <= options.reuse_tolerance) {
      // Converged pairs can still miss a mode the subspace does not hold: the Ritz values are
      // upper bounds, so count the true eigenvalues below the cutoff (Sturm) and take the exact
      // solution if the subspace has fewer.
      const int ritz_below = static_cast<int>((values.array() <= cutoff_squared).count());
      if (CountEigenvaluesBelow(stiffness, mass, cutoff_squared) != ritz_below) return nullptr;
      auto basis = std::make_shared<UndampedBasis>();
      basis->eigenvalues = std::move(values);
      basis->vectors = std::move(v);
      basis->iterations = iteration;
      basis->max_residual = residual;
      return basis;
    }
    if (iteration >= options.reuse_max_iterations) return nullptr;
  }
}

void ComplexModes::SolveDamped(const Eigen::SparseMatrix<double>& damping, double cutoff) {
  const int n = static_cast<int>(damping.rows()), m = basis_size_;
  if (m == 0) {
    shapes_.resize(n, 0);
    static_factors_.resize(0);
    return;
  }
  Clock::time_point clock = Clock::now();
  const Eigen::MatrixXd& basis = basis_->vectors;
  const Eigen::MatrixXd reduced_damping = ProjectSparse(damping, basis);

  // Reduced first-order problem y' = S y, y = [q; q'].
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  state.topRightCorner(m, m).setIdentity();
  state.bottomLeftCorner(m, m).diagonal() = -basis_->eigenvalues;
  state.bottomRightCorner(m, m) = -reduced_damping;
  times_.products += Since(clock);
  clock = Clock::now();
  const RealEigenResult solver = RealEigen(state);
  times_.damped_eigen = Since(clock);
  clock = Clock::now();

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
  times_.products += Since(clock);
}

namespace {

using Hash = std::uint64_t;

// FNV-1a over bytes, continuing from `hash`.
Hash Mix(Hash hash, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  return hash;
}
constexpr Hash kFnvOffset = 1469598103934665603ull;
Hash Combine(Hash a, Hash b) { return Mix(a, &b, sizeof(b)); }

// A matrix's pattern, and with `values` its values too.
Hash Fingerprint(const Eigen::SparseMatrix<double>& matrix, bool values) {
  Eigen::SparseMatrix<double> c = matrix;
  c.makeCompressed();
  const Eigen::Index rows = c.rows(), nnz = c.nonZeros();
  Hash hash = Mix(kFnvOffset, &rows, sizeof(rows));
  hash = Mix(hash, &nnz, sizeof(nnz));
  if (values) hash = Mix(hash, c.valuePtr(), sizeof(double) * nnz);
  hash = Mix(hash, c.innerIndexPtr(), sizeof(int) * nnz);
  return Mix(hash, c.outerIndexPtr(), sizeof(int) * (c.outerSize() + 1));
}

// The options that shape the undamped basis.
Hash OptionsFingerprint(const ComplexModesOptions& o, bool with_reuse) {
  Hash hash = Mix(kFnvOffset, &o.cutoff_hz, sizeof(double));
  hash = Mix(hash, &o.basis_factor, sizeof(double));
  if (!with_reuse) return hash;
  hash = Mix(hash, &o.reuse_tolerance, sizeof(double));
  hash = Mix(hash, &o.reuse_basis_factor, sizeof(double));
  return Mix(hash, &o.reuse_max_iterations, sizeof(int));
}

using BasisPointer = std::shared_ptr<const UndampedBasis>;
struct Reference {
  Hash stiffness;  // of the reference track
  std::shared_future<BasisPointer> basis;
  const void* claimer;  // the promise that fulfils `basis` (its failure removes this entry only)
};
template <typename T>
using Entries = std::vector<std::pair<Hash, T>>;
template <typename T>
const T* Find(const Entries<T>& entries, Hash key) {
  for (const auto& [k, value] : entries)
    if (k == key) return &value;
  return nullptr;
}
template <typename T>
void Remember(Entries<T>* entries, Hash key, T value, size_t limit) {
  if (Find(*entries, key)) return;
  entries->emplace_back(key, std::move(value));
  if (entries->size() > limit) entries->erase(entries->begin());
}

struct SharedCache {
  std::mutex mutex;
  Entries<std::shared_ptr<const ComplexModes>> modes;  // the most recent parameter sets
  Entries<BasisPointer> bases;                         // by mass, stiffness and options
  Entries<Reference> references;  // by mass, stiffness pattern and options; never replaced
};
SharedCache& Cache() {
  static SharedCache cache;
  return cache;
}
constexpr size_t kModeEntries = 4, kBasisEntries = 4;
// Topologies with a reference basis; a ninth forgets the first (whose reference then changes).
constexpr size_t kReferenceEntries = 8;

}  // namespace

void ComplexModes::ClearSharedCache() {
  SharedCache& cache = Cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  cache.modes.clear();
  cache.bases.clear();
  cache.references.clear();
}

std::shared_ptr<const ComplexModes> ComplexModes::Shared(
    const Eigen::SparseMatrix<double>& mass, const Eigen::SparseMatrix<double>& damping,
    const Eigen::SparseMatrix<double>& stiffness, const ComplexModesOptions& options) {
  SharedCache& cache = Cache();
  const Hash mass_key = Fingerprint(mass, true), stiffness_key = Fingerprint(stiffness, true);
  const Hash basis_key =
      Combine(Combine(mass_key, stiffness_key), OptionsFingerprint(options, options.reuse_basis));
  const Hash modes_key = Combine(basis_key, Fingerprint(damping, true));
  const Hash reference_key =
      Combine(Combine(mass_key, Fingerprint(stiffness, false)), OptionsFingerprint(options, false));
  BasisPointer known;
  std::shared_future<BasisPointer> reference;
  std::promise<BasisPointer> claim;
  bool claimed = false, is_reference_track = false;
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (const auto* modes = Find(cache.modes, modes_key)) return *modes;
    if (const BasisPointer* basis = Find(cache.bases, basis_key)) known = *basis;
    if (!known && options.reuse_basis) {
      if (const Reference* r = Find(cache.references, reference_key)) {
        reference = r->basis;
        is_reference_track = r->stiffness == stiffness_key;
      } else {
        claimed = true;
        Remember(&cache.references, reference_key,
                 Reference{stiffness_key, claim.get_future().share(), &claim}, kReferenceEntries);
      }
    }
  }
  std::shared_ptr<const ComplexModes> modes;
  if (known) {
    modes.reset(new ComplexModes(mass, damping, stiffness, options, known, nullptr));
  } else if (reference.valid()) {
    // Waits for the reference; the reference track itself (another damping) takes its exact
    // basis as it is, any other starts from it (or solves exactly if the reference failed).
    const BasisPointer start = reference.get();
    if (start && is_reference_track)
      modes.reset(new ComplexModes(mass, damping, stiffness, options, start, nullptr));
    else
      modes.reset(new ComplexModes(mass, damping, stiffness, options, nullptr, start.get()));
  } else {
    try {
      modes.reset(new ComplexModes(mass, damping, stiffness, options, nullptr, nullptr));
    } catch (...) {
      if (claimed) {
        std::lock_guard<std::mutex> lock(cache.mutex);
        std::erase_if(cache.references, [&](const auto& e) {
          return e.first == reference_key && e.second.claimer == &claim;
        });
        claim.set_value(nullptr);  // waiters solve exactly
      }
      throw;
    }
    if (claimed) claim.set_value(modes->basis_);
  }
  std::lock_guard<std::mutex> lock(cache.mutex);
  Remember(&cache.modes, modes_key, modes, kModeEntries);
  Remember(&cache.bases, basis_key, modes->basis_, kBasisEntries);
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
