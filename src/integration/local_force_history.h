// The accepted local forces of the last steps, by DOF: the start of each step's contact
// iteration. The contact force is smooth within a contact phase, so extrapolating it over the
// last three steps (a quadratic, error O(h^3)) puts the first Newton iterate within the
// tolerance in most steps, where the last force alone (error O(h)) needs two more iterations.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "integration/second_order_system.h"

namespace wt {

class LocalForceHistory {
 public:
  using LocalVector = LocalNonlinearity::LocalVector;
  static constexpr int kDepth = 3;

  void Clear() {
    for (Entry& e : entries_) {
      e.dofs.clear();
      e.force.resize(0);
    }
  }

  // Keeps the most recent step only: after a change of the step length the older entries are
  // not equally spaced, and the extrapolation starts again from f0.
  void KeepLastOnly() {
    for (int k = 1; k < kDepth; ++k) {
      entries_[k].dofs.clear();
      entries_[k].force.resize(0);
    }
  }

  // Records the accepted force of a step on `dofs` (the oldest entry is dropped).
  void Push(std::span<const int> dofs, const LocalVector& force) {
    for (int k = kDepth - 1; k > 0; --k) {
      entries_[k].dofs.swap(entries_[k - 1].dofs);
      entries_[k].force.swap(entries_[k - 1].force);
    }
    entries_[0].dofs.assign(dofs.begin(), dofs.end());
    entries_[0].force = force;
  }

  // The force on each of `dofs` extrapolated to the next step from the consecutive recent steps
  // that had that DOF: f0 (one), 2 f0 - f1 (two), 3 (f0 - f1) + f2 (three); 0 for a new DOF.
  LocalVector Extrapolate(std::span<const int> dofs) const {
    const auto m = static_cast<Eigen::Index>(dofs.size());
    LocalVector warm = LocalVector::Zero(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      std::array<double, kDepth> f;
      int known = 0;
      while (known < kDepth && Find(entries_[known], dofs[i], &f[known])) ++known;
      if (known == 1) warm(i) = f[0];
      if (known == 2) warm(i) = 2.0 * f[0] - f[1];
      if (known == 3) warm(i) = 3.0 * (f[0] - f[1]) + f[2];
    }
    return warm;
  }

  // The most recent step's DOFs and force.
  const std::vector<int>& last_dofs() const { return entries_[0].dofs; }
  const LocalVector& last_force() const { return entries_[0].force; }

 private:
  struct Entry {
    std::vector<int> dofs;
    LocalVector force;
  };
  static bool Find(const Entry& e, int dof, double* value) {
    for (size_t k = 0; k < e.dofs.size(); ++k)
      if (e.dofs[k] == dof) {
        *value = e.force(static_cast<Eigen::Index>(k));
        return true;
      }
    return false;
  }
  std::array<Entry, kDepth> entries_;
};

}  // namespace wt
