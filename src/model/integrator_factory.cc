// The integrators a case selects: MakeIntegrator (free and Simulation's).
#include "integration/generalized_alpha.h"
#include "integration/modal_trapezoidal.h"
#include "model/simulation.h"

namespace wt {

std::unique_ptr<TimeIntegrator> MakeIntegrator(const Case& c, const SecondOrderSystem& system,
                                               std::span<LocalNonlinearity* const> nonlinearities) {
  const double dt = c.simulation.time_step;
  GeneralizedAlphaOptions options;
  switch (c.integration.scheme) {
    case SchemeKind::kNewmark:
      options = GeneralizedAlphaOptions::Newmark(dt);
      break;
    case SchemeKind::kGeneralizedAlpha:
      options = GeneralizedAlphaOptions::ChungHulbert(dt, c.integration.rho_infinity);
      break;
    case SchemeKind::kHht:
      options = GeneralizedAlphaOptions::Hht(dt, c.integration.hht_alpha);
      break;
  }
  options.newton.tolerance = c.contact.newton_tolerance;
  options.newton.max_iterations = c.contact.max_iterations;
  return std::make_unique<GeneralizedAlpha>(system, nonlinearities, options);
}

std::unique_ptr<TimeIntegrator> Simulation::MakeIntegrator() {
  // The contact, then the nonlinear supports (null when there are none: skipped).
  LocalNonlinearity* const locals[2] = {contact_.get(), supports_.get()};
  if (case_.integration.solver == SolverKind::kDirect)
    return wt::MakeIntegrator(case_, system_, locals);
  PrepareSolver();
  ModalTrapezoidalOptions options;
  options.time_step = case_.simulation.time_step;
  options.newton.tolerance = case_.contact.newton_tolerance;
  options.newton.max_iterations = case_.contact.max_iterations;
  options.max_step_factor = case_.integration.max_step_factor;
  return std::make_unique<ModalTrapezoidal>(system_, track_->dof_count(), modes_, locals, options);
}

}  // namespace wt
