// Several independent local nonlinearities (the wheel-rail contact, nonlinear supports, ...) as
// one LocalNonlinearity for an integrator: S is the concatenation of the members' DOF sets in
// the order given, and the force and its Jacobians are block diagonal (member k's block at its
// offset in S). The members couple only through the linear system, which the integrator's
// flexibility on S carries. A DOF may belong to two members: it then appears twice in S and
// their loads add, but the warm start (LocalForceHistory, by DOF) sees only the first entry.
// With one member the set forwards every call unchanged.
#pragma once

#include <span>
#include <vector>

#include "integration/second_order_system.h"

namespace wt {

class LocalNonlinearitySet final : public LocalNonlinearity {
 public:
  // The members must outlive the set; null entries are skipped.
  explicit LocalNonlinearitySet(std::span<LocalNonlinearity* const> members);

  bool empty() const { return members_.empty(); }
  int member_count() const { return static_cast<int>(members_.size()); }

  std::vector<int> PotentialDofs() const override;
  void BeginStep(double t) override;
  std::span<const int> dofs() const override;
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override;
  void AcceptStep() override;

 private:
  std::vector<LocalNonlinearity*> members_;
  std::vector<int> dofs_;     // S, the concatenation (two or more members)
  std::vector<int> offsets_;  // member k's first position in S; offsets_.back() = |S|
};

}  // namespace wt
