// The coupled vehicle-track-contact model of eq. (12) and a run of it: static equilibrium under
// gravity, then time integration, recording the requested channels into preallocated buffers.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "contact/wheel_rail_contact.h"
#include "integration/complex_modes.h"
#include "integration/second_order_system.h"
#include "integration/time_integrator.h"
#include "model/case.h"
#include "post/events.h"
#include "track/track_model.h"
#include "vehicle/vehicle_chain.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_profile.h"

namespace wt {

struct StaticState {
  double wheel_load = 0.0;            // N, contact force at equilibrium
  double penetration = 0.0;           // m, largest penetration
  double rail_deflection = 0.0;       // m, rail under the wheel centre
  double contact_displacement = 0.0;  // m, of the contact mass
  Eigen::VectorXd displacement;       // the full static state
};

struct Channel {
  std::string name;  // e.g. "node31_accel"
  std::string unit;  // e.g. "m/s^2"
  std::vector<double> values;
};

// One CSV file worth of channels sharing the time column.
struct ChannelGroup {
  std::string file;  // e.g. "rail.csv"
  std::vector<Channel> channels;
};

struct MassPeak {
  std::string name;
  double max_abs_accel = 0.0;  // m/s^2
  double time = 0.0;           // s
};

struct RunSummary {
  int dofs = 0;
  StaticState static_state;
  double peak_force = 0.0, peak_time = 0.0;  // N, s
  std::vector<MassPeak> accelerations;
  std::vector<ImpactEvent> impacts;
  std::vector<ContactLossInterval> contact_loss;
  double wall_time = 0.0;  // s
  long steps = 0;
  long newton_iterations = 0;
  int max_newton_iterations = 0;
  std::string integrator;
};

struct SimulationResult {
  RunSummary summary;
  std::vector<double> time;          // output times (s)
  std::vector<ChannelGroup> groups;  // rail.csv, track.csv, vehicle.csv, contact.csv
  // Full-rate contact force, for events and calibration.
  std::vector<double> step_time, step_force;
  // q(x) snapshots (distributed contact): offsets from the wheel centre and values.
  std::vector<double> load_times, load_offsets, load_wheel_positions;
  std::vector<std::vector<double>> load_values;  // [snapshot][ray], N/m
};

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
  const SecondOrderSystem& system() const { return system_; }

  StaticState SolveStatic();
  // The one-off setup of the selected solver for this parameter set (the complex modes of the
  // track for integration.solver = modal, shared through ComplexModes::Shared with any earlier
  // model of the same track; nothing for direct). Run() calls it if needed.
  void PrepareSolver();
  const ComplexModes* modes() const { return modes_.get(); }
  // The integrator selected by the case, for this model.
  std::unique_ptr<TimeIntegrator> MakeIntegrator();
  SimulationResult Run();

  // Rail deflection (m) at x from a full state vector (Hermite interpolation, eq. 1).
  double RailDeflection(const Eigen::VectorXd& state, double x) const;

 private:
  Case case_;
  std::unique_ptr<TrackModel> track_;
  std::unique_ptr<VehicleChain> vehicle_;
  std::unique_ptr<WheelProfile> profile_;
  std::unique_ptr<RailIrregularity> irregularity_;
  std::unique_ptr<WheelRailContact> contact_;
  SecondOrderSystem system_;
  std::shared_ptr<const ComplexModes> modes_;
};

// The direct integrator selected by the case (integration.scheme).
std::unique_ptr<TimeIntegrator> MakeIntegrator(const Case& c, const SecondOrderSystem& system,
                                               LocalNonlinearity* nonlinearity);

}  // namespace wt
