// Several independent local nonlinearities (the wheel-rail contact, nonlinear supports, ...) as
// one LocalNonlinearity for an integrator: S is the union of the members' DOF sets, each DOF
// once, in the order of its first appearance (member by member, in the order given). Each
// member's force and Jacobians are scattered into S and add where members share a DOF (the
// rail DOF above a nonlinear pad under the wheel); otherwise the members couple only through the
// linear system, which the integrator's flexibility on S carries. With one member the set
// forwards every call unchanged.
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
  std::vector<int> dofs_;       // S, the union (two or more members)
  std::vector<int> positions_;  // member k's local DOF i is S[positions_[offsets_[k] + i]]
  std::vector<int> offsets_;    // member k's first entry in positions_
  // Member-local work (no allocation per step: fixed maximum sizes).
  LocalVector member_u_, member_v_, member_force_;
  LocalMatrix member_du_, member_dv_;
};

}  // namespace wt
