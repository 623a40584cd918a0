// The coupled vehicle-track-contact model of eq. (12) and a run of it: static equilibrium under
// gravity, then time integration, recording the requested channels (model/output_layout.h) into
// preallocated buffers (model/recorder.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "contact/wheel_rail_contact.h"
#include "integration/complex_modes.h"
#include "integration/second_order_system.h"
#include "integration/time_integrator.h"
#include "model/case.h"
#include "model/output_layout.h"
#include "model/run_result.h"
#include "track/nonlinear_supports.h"
#include "track/track_model.h"
#include "vehicle/vehicle_chain.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_profile.h"

namespace wt {

class RunRecorder;

class Simulation {
 public:
  explicit Simulation(const Case& c);
  ~Simulation();

  int dofs() const { return system_.size(); }
  const Case& config() const { return case_; }
  const TrackModel& track() const { return *track_; }
  const VehicleChain& vehicle() const { return *vehicle_; }
  const WheelProfile& profile() const { return *profile_; }
  const WheelRailContact& contact() const { return *contact_; }
  // The nonlinear support elements (track/nonlinear_supports.h); null when every support is
  // linear (the paper's track: nothing is added to the run).
  const NonlinearSupports* supports() const { return supports_.get(); }
  const SecondOrderSystem& system() const { return system_; }

  StaticState SolveStatic();
  // The one-off setup of the selected solver for this parameter set (the complex modes of the
  // track for integration.solver = modal, shared through ComplexModes::Shared with any earlier
  // model of the same track; nothing for direct). Run() calls it if needed.
  void PrepareSolver();
  const ComplexModes* modes() const { return modes_.get(); }
  // The integrator selected by the case, for this model.
  std::unique_ptr<TimeIntegrator> MakeIntegrator();

  // What a channel id may name in this model (output_layout.h).
  OutputDimensions output_dimensions() const;
  // What the case's [output] section asks for: everything `wheeltrack simulate` writes.
  OutputRequest DefaultOutputRequest() const;
  // The static equilibrium, then the time integration, recording the channels of `request`
  // and no other (plus the full-rate contact force and the summary's peaks and events).
  // Throws InputError for a bad request (naming the channel id), SimulationError when the run
  // cannot complete, Interrupted on a signal.
  SimulationResult Run(const OutputRequest& request);
  // Run(DefaultOutputRequest()), with the [output] selection checked against the model (a
  // case built in code has not been through ValidateCase).
  SimulationResult Run();

  // Rail deflection (m) at x from a full state vector (Hermite interpolation, eq. 1).
  double RailDeflection(const Eigen::VectorXd& state, double x) const;

 private:
  SimulationResult Record(const OutputRequest& request, bool check_case_outputs);
  void CheckCaseOutputs() const;
  // `variable_step`: the integrator may advance several steps at once (max_step_factor).
  void Integrate(long steps, TimeIntegrator* integrator, RunRecorder* recorder, bool variable_step);
  // Contact loss and impacts from the full-rate contact force, into result->summary.
  void FindEvents(SimulationResult* result) const;

  Case case_;
  std::unique_ptr<TrackModel> track_;
  std::unique_ptr<VehicleChain> vehicle_;
  std::unique_ptr<WheelProfile> profile_;
  std::unique_ptr<RailIrregularity> irregularity_;
  std::unique_ptr<WheelRailContact> contact_;
  std::unique_ptr<NonlinearSupports> supports_;
  SecondOrderSystem system_;
  std::shared_ptr<const ComplexModes> modes_;
};

// The direct integrator selected by the case (integration.scheme), solving the local
// nonlinearities (null entries skipped) together in each step.
std::unique_ptr<TimeIntegrator> MakeIntegrator(const Case& c, const SecondOrderSystem& system,
                                               std::span<LocalNonlinearity* const> nonlinearities);
inline std::unique_ptr<TimeIntegrator> MakeIntegrator(const Case& c,
                                                      const SecondOrderSystem& system,
                                                      LocalNonlinearity* nonlinearity) {
  return MakeIntegrator(c, system, std::span<LocalNonlinearity* const>(&nonlinearity, 1));
}

}  // namespace wt
