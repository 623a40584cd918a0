// The nonlinear support elements of a track (track/support_law.h) as one local nonlinearity,
// solved in each step beside the contact by the shared local Newton solve
// (integration/local_newton.h, LocalNonlinearitySet).
//
// The assembled matrices keep every element's linear spring and damper (so the modes of the
// modal solver are those of the linear track, shared across gaps); this nonlinearity adds the
// difference between the law and that linear element. For an element between DOF a (above) and
// b (below, or the ground), compression d = u_a - u_b, rate d' = v_a - v_b:
//
//   f_a = (k d + c d') - N(d, d'),   f_b = -f_a        (downward loads, as f_const),
//
// so that the element's total load on a is -N. The local DOFs are those of every nonlinear
// element, each once; the set is fixed for the run.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "integration/second_order_system.h"
#include "track/support_law.h"
#include "track/track_model.h"

namespace wt {

struct SupportElement {
  int sleeper = 0;   // 0-based
  int layer = -1;    // -1 pad, 0..L-1 the ballast spring above layer j+1, L the subgrade
  std::string name;  // "pad", "ballast1", ..., "subgrade" (SupportElementName)
  int dof_above = -1, dof_below = -1;  // global DOFs; -1 = the ground (or a supported rail end)
  SupportLaw law;
};

// The accepted state of one element (the last AcceptStep).
struct SupportElementState {
  double compression = 0.0;  // m, d = u_above - u_below
  double rate = 0.0;         // m/s
  double force = 0.0;        // N, N(d, d'): compressive positive
  bool in_contact = true;    // false while a one-sided element is open (N = 0)
};

class NonlinearSupports final : public LocalNonlinearity {
 public:
  // The elements of `track` whose law is nonlinear, in sleeper order, pad first. Throws
  // InputError when their DOFs do not fit the local solve beside the contact.
  explicit NonlinearSupports(const TrackModel& track);

  // Local DOFs the supports may use beside the contact's (LocalNonlinearity::kMaxDofs less the
  // contact's budget).
  static int MaxDofs();
  // True when some element of `track` has a nonlinear law.
  static bool Any(const TrackParams& track);

  bool empty() const { return elements_.empty(); }
  const std::vector<SupportElement>& elements() const { return elements_; }
  const std::vector<SupportElementState>& accepted() const { return accepted_; }

  std::vector<int> PotentialDofs() const override { return dofs_; }
  void BeginStep(double) override {}
  // SmoothUntil keeps the default (t: no hint): an element may open or close at any step, so a
  // variable-step integrator takes only fine steps while the supports are nonlinear.
  std::span<const int> dofs() const override { return {dofs_.data(), dofs_.size()}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override;
  void AcceptStep() override { accepted_ = current_; }

 private:
  std::vector<SupportElement> elements_;
  std::vector<int> dofs_;
  std::vector<int> local_above_, local_below_;  // per element: index in dofs_, -1 = ground
  std::vector<SupportElementState> current_, accepted_;
};

}  // namespace wt
