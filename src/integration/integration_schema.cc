#include "integration/integration_schema.h"

#include "base/errors.h"

namespace wt {
namespace {

Schema<IntegrationParams> MakeIntegrationSchema() {
  Schema<IntegrationParams> s;
  using P = IntegrationParams;
  s.Choice<SchemeKind>(
      "scheme",
      {{"newmark", SchemeKind::kNewmark},
       {"generalized_alpha", SchemeKind::kGeneralizedAlpha},
       {"hht", SchemeKind::kHht}},
      "Newmark average acceleration (reference, no numerical damping), "
      "generalized-alpha (Chung-Hulbert) or HHT-alpha.",
      [](P & p) -> auto& { return p.scheme; });
  s.Choice<SolverKind>(
      "solver", {{"direct", SolverKind::kDirect}, {"modal", SolverKind::kModal}},
      "direct: sparse LDL^T of the whole system each step (the reference). modal: the track in "
      "complex modal coordinates up to integration.modal_cutoff_hz plus its static residual "
      "flexibility, the vehicle physical; needs integration.scheme = newmark "
      "(docs/performance.md).",
      [](P & p) -> auto& { return p.solver; });
  s.Real(
      "modal_cutoff_hz", "Hz", Range::Closed(100.0, 1e6),
      "Modal solver: the track modes kept, |lambda| / 2 pi up to this frequency. 20 kHz holds "
      "the direct solver's results within the agreement tolerances at simulation.time_step = "
      "5e-6 s; raise it as the step shrinks (40 kHz at 1.25e-6 s) and for runs without impacts "
      "(docs/performance.md).",
      [](P & p) -> auto& { return p.modal_cutoff_hz; });
  s.Real(
      "modal_basis_factor", "-", Range::Closed(1.0, 10.0),
      "Modal solver: the undamped modes up to this multiple of the cutoff span the Ritz basis "
      "of the complex modes.",
      [](P & p) -> auto& { return p.modal_basis_factor; });
  s.Bool(
      "modal_basis_reuse",
      "Modal solver: a track whose stiffness or damping differs from one solved before in the "
      "process (a calibration or sweep over support parameters) starts from that track's Ritz "
      "basis, improved by one subspace iteration, instead of a new eigensolution of the whole "
      "track; faster, within the agreement tolerances (docs/performance.md).",
      [](P & p) -> auto& { return p.modal_basis_reuse; });
  s.Integer(
      "max_step_factor", Range::Closed(1, 64),
      "Modal solver: away from contact events (the wheel defect within reach of the contact "
      "zone, contact loss or a fast-changing contact force, ringing of modes that a longer step "
      "would not resolve) the step may grow, doubling, to this many simulation.time_step (the "
      "powers of two up to it); the outputs keep every simulation.time_step, linearly "
      "interpolated between the steps taken. A rail irregularity or nonlinear supports keep "
      "the fine step throughout. 1 is the fixed step; the direct solver ignores it "
      "(docs/performance.md).",
      [](P & p) -> auto& { return p.max_step_factor; });
  s.Real(
      "rho_infinity", "-", Range::Closed(0.0, 1.0),
      "Generalized-alpha spectral radius at infinite frequency (1 = no damping).",
      [](P & p) -> auto& { return p.rho_infinity; });
  s.Real(
      "hht_alpha", "-", Range::Closed(0.0, 1.0 / 3.0), "HHT alpha (0 = Newmark).",
      [](P & p) -> auto& { return p.hht_alpha; });
  s.AddRule("the modal solver integrates Newmark only", {"solver", "scheme"},
            [](const IntegrationParams& p, const std::string& source) {
              if (p.solver == SolverKind::kModal && p.scheme != SchemeKind::kNewmark)
                throw InputError(source, "integration.solver",
                                 "the modal solver integrates Newmark's average acceleration "
                                 "only; set integration.scheme = \"newmark\"");
            });
  return s;
}

}  // namespace

const Schema<IntegrationParams>& IntegrationSchema() {
  static const Schema<IntegrationParams> schema = MakeIntegrationSchema();
  return schema;
}

}  // namespace wt
