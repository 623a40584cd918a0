#include "integration/local_nonlinearity_set.h"

#include "base/errors.h"

namespace wt {

LocalNonlinearitySet::LocalNonlinearitySet(std::span<LocalNonlinearity* const> members) {
  for (LocalNonlinearity* member : members)
    if (member) members_.push_back(member);
  dofs_.reserve(kMaxDofs);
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
  offsets_.clear();
  for (const LocalNonlinearity* member : members_) {
    offsets_.push_back(static_cast<int>(dofs_.size()));
    const std::span<const int> own = member->dofs();
    WT_CHECK(dofs_.size() + own.size() <= static_cast<size_t>(kMaxDofs), "too many local DOFs");
    dofs_.insert(dofs_.end(), own.begin(), own.end());  // within the reserved capacity
  }
  offsets_.push_back(static_cast<int>(dofs_.size()));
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
  LocalVector member_force;
  LocalMatrix member_du, member_dv;
  for (size_t k = 0; k < members_.size(); ++k) {
    const Eigen::Index begin = offsets_[k], size = offsets_[k + 1] - offsets_[k];
    const LocalVector member_u = u.segment(begin, size), member_v = v.segment(begin, size);
    members_[k]->Evaluate(member_u, member_v, force ? &member_force : nullptr,
                          dforce_du ? &member_du : nullptr, dforce_dv ? &member_dv : nullptr);
    if (force) force->segment(begin, size) = member_force;
    if (dforce_du) dforce_du->block(begin, begin, size, size) = member_du;
    if (dforce_dv) dforce_dv->block(begin, begin, size, size) = member_dv;
  }
}

void LocalNonlinearitySet::AcceptStep() {
  for (LocalNonlinearity* member : members_) member->AcceptStep();
}

}  // namespace wt
