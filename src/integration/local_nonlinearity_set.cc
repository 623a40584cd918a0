#include "integration/local_nonlinearity_set.h"

#include <algorithm>

#include "base/errors.h"

namespace wt {

LocalNonlinearitySet::LocalNonlinearitySet(std::span<LocalNonlinearity* const> members) {
  for (LocalNonlinearity* member : members)
    if (member) members_.push_back(member);
  dofs_.reserve(kMaxDofs);
  positions_.reserve(members_.size() * kMaxDofs);
  offsets_.reserve(members_.size() + 1);
}

std::vector<int> LocalNonlinearitySet::PotentialDofs() const {
  std::vector<int> all;
  for (const LocalNonlinearity* member : members_) {
    const std::vector<int> own = member->PotentialDofs();
    all.insert(all.end(), own.begin(), own.end());
  }
  return all;
}

void LocalNonlinearitySet::BeginStep(double t) {
  for (LocalNonlinearity* member : members_) member->BeginStep(t);
  if (members_.size() < 2) return;
  dofs_.clear();
  positions_.clear();
  offsets_.clear();
  for (const LocalNonlinearity* member : members_) {
    offsets_.push_back(static_cast<int>(positions_.size()));
    for (int dof : member->dofs()) {
      const auto it = std::find(dofs_.begin(), dofs_.end(), dof);
      if (it == dofs_.end()) {
        WT_CHECK(dofs_.size() < static_cast<size_t>(kMaxDofs), "too many local DOFs");
        dofs_.push_back(dof);  // within the reserved capacity
      }
      positions_.push_back(
          static_cast<int>(std::find(dofs_.begin(), dofs_.end(), dof) - dofs_.begin()));
    }
  }
  offsets_.push_back(static_cast<int>(positions_.size()));
}

std::span<const int> LocalNonlinearitySet::dofs() const {
  if (members_.empty()) return {};
  if (members_.size() == 1) return members_[0]->dofs();
  return {dofs_.data(), dofs_.size()};
}

void LocalNonlinearitySet::Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                                    LocalMatrix* dforce_du, LocalMatrix* dforce_dv) {
  if (members_.size() == 1) return members_[0]->Evaluate(u, v, force, dforce_du, dforce_dv);
  const auto m = static_cast<Eigen::Index>(dofs_.size());
  WT_CHECK(u.size() == m && v.size() == m, "local state of the wrong size");
  if (force) force->setZero(m);
  if (dforce_du) dforce_du->setZero(m, m);
  if (dforce_dv) dforce_dv->setZero(m, m);
  for (size_t k = 0; k < members_.size(); ++k) {
    const int* at = positions_.data() + offsets_[k];
    const Eigen::Index size = offsets_[k + 1] - offsets_[k];
    member_u_.resize(size);
    member_v_.resize(size);
    for (Eigen::Index i = 0; i < size; ++i) {
      member_u_(i) = u(at[i]);
      member_v_(i) = v(at[i]);
    }
    members_[k]->Evaluate(member_u_, member_v_, force ? &member_force_ : nullptr,
                          dforce_du ? &member_du_ : nullptr, dforce_dv ? &member_dv_ : nullptr);
    for (Eigen::Index i = 0; i < size; ++i) {
      if (force) (*force)(at[i]) += member_force_(i);
      for (Eigen::Index j = 0; j < size; ++j) {
        if (dforce_du) (*dforce_du)(at[i], at[j]) += member_du_(i, j);
        if (dforce_dv) (*dforce_dv)(at[i], at[j]) += member_dv_(i, j);
      }
    }
  }
}

void LocalNonlinearitySet::AcceptStep() {
  for (LocalNonlinearity* member : members_) member->AcceptStep();
}

}  // namespace wt
