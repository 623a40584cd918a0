#include "track/nonlinear_supports.h"

#include <algorithm>

#include "base/errors.h"
#include "track/track_schema.h"

namespace wt {

int NonlinearSupports::MaxDofs() { return LocalNonlinearity::kMaxDofs - kContactDofBudget; }

bool NonlinearSupports::Any(const TrackParams& track) {
  if (!track.discrete_supports) return false;
  const int layers = static_cast<int>(track.support.ballast_mass.size());
  for (int s = 0; s < track.sleepers; ++s) {
    const SupportParams p = SupportAt(track, s);
    for (int layer = -1; layer <= layers; ++layer)
      if (SupportLawOf(p, layer).nonlinear()) return true;
  }
  return false;
}

NonlinearSupports::NonlinearSupports(const TrackModel& track) {
  const int layers = track.ballast_layers();
  auto local_of = [this](int dof) {
    if (dof < 0) return -1;
    const auto it = std::find(dofs_.begin(), dofs_.end(), dof);
    if (it != dofs_.end()) return static_cast<int>(it - dofs_.begin());
    dofs_.push_back(dof);
    return static_cast<int>(dofs_.size()) - 1;
  };
  for (int s = 0; s < track.sleepers(); ++s) {
    const SupportParams p = SupportAt(track.track_params(), s);
    for (int layer = -1; layer <= layers; ++layer) {
      SupportLaw law = SupportLawOf(p, layer);
      if (!law.nonlinear()) continue;
      SupportElement e;
      e.sleeper = s;
      e.layer = layer;
      e.name = SupportElementName(layer, layers);
      if (layer < 0) {
        e.dof_above = track.rail_deflection_dof(track.sleeper_node(s));
        e.dof_below = track.sleeper_dof(s);
      } else {
        e.dof_above = layer == 0 ? track.sleeper_dof(s) : track.ballast_dof(s, layer - 1);
        e.dof_below = layer < layers ? track.ballast_dof(s, layer) : -1;
      }
      if (e.dof_above < 0 && e.dof_below < 0) continue;  // a pad on a supported rail end
      e.law = std::move(law);
      local_above_.push_back(local_of(e.dof_above));
      local_below_.push_back(local_of(e.dof_below));
      elements_.push_back(std::move(e));
      if (static_cast<int>(dofs_.size()) > MaxDofs()) break;  // refused below
    }
    if (static_cast<int>(dofs_.size()) > MaxDofs()) break;
  }
  if (static_cast<int>(dofs_.size()) > MaxDofs())
    throw InputError("case", "track.support",
                     "the nonlinear support elements need more than " + std::to_string(MaxDofs()) +
                         " local unknowns, which is what fits beside the contact's: give the "
                         "laws to the sleepers that need them with track.sleeper_override");
  current_.resize(elements_.size());
  accepted_.resize(elements_.size());
}

void NonlinearSupports::Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                                 LocalMatrix* dforce_du, LocalMatrix* dforce_dv) {
  const auto m = static_cast<Eigen::Index>(dofs_.size());
  WT_CHECK(u.size() == m && v.size() == m, "support state of the wrong size");
  if (force) force->setZero(m);
  if (dforce_du) dforce_du->setZero(m, m);
  if (dforce_dv) dforce_dv->setZero(m, m);
  for (size_t i = 0; i < elements_.size(); ++i) {
    const SupportLaw& law = elements_[i].law;
    const int a = local_above_[i], b = local_below_[i];
    // Either end may be the ground (-1): the subgrade, or a pad on a pinned or clamped rail end.
    const double d = (a >= 0 ? u(a) : 0.0) - (b >= 0 ? u(b) : 0.0);
    const double rate = (a >= 0 ? v(a) : 0.0) - (b >= 0 ? v(b) : 0.0);
    double dn_dd = 0.0, dn_drate = 0.0;
    const double n = law.Force(d, rate, &dn_dd, &dn_drate);
    current_[i] = {d, rate, n, !law.one_sided() || n > 0.0};
    // f_a = (k d + c d') - N, f_b = -f_a; df_a/du_a = k - dN/dd, df_a/du_b = -(k - dN/dd).
    const double f = law.stiffness * d + law.damping * rate - n;
    const double kd = law.stiffness - dn_dd, cd = law.damping - dn_drate;
    if (force) {
      if (a >= 0) (*force)(a) += f;
      if (b >= 0) (*force)(b) -= f;
    }
    for (auto [matrix, value] : {std::pair{dforce_du, kd}, std::pair{dforce_dv, cd}}) {
      if (!matrix) continue;
      if (a >= 0) (*matrix)(a, a) += value;
      if (b >= 0) (*matrix)(b, b) += value;
      if (a < 0 || b < 0) continue;
      (*matrix)(a, b) -= value;
      (*matrix)(b, a) -= value;
    }
  }
}

}  // namespace wt
