// The recorder of a run: computes the requested channels (output_layout.h) from the state of
// each step into buffers allocated up front, and keeps what every run needs whatever is
// requested (the full-rate contact force for the events, the peaks of the summary, the nonlinear
// supports' contact transitions and peaks).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "contact/wheel_rail_contact.h"
#include "integration/time_integrator.h"
#include "model/output_layout.h"
#include "model/run_result.h"
#include "track/nonlinear_supports.h"
#include "track/track_model.h"
#include "vehicle/vehicle_chain.h"

namespace wt {

class RunRecorder {
 public:
  // Records `layout` every `every` steps of a run of `steps` steps of `time_step` (s), and
  // q(x) snapshots every `load_distribution_every` steps (0 = none) when `contact` is the
  // distributed one. The channels' locations must be in the model (ResolveChannel, with the
  // dimensions' nonlinear_supports in the order of `supports`' elements). `supports` (null when
  // every support is linear) is read after each step like the contact. `variable_step`: the
  // integrator may advance several steps at once (Record's span), so every channel is kept at
  // each recorded state for the interpolation.
  RunRecorder(const OutputLayout& layout, const TrackModel& track, const VehicleChain& vehicle,
              const WheelRailContact& contact, const NonlinearSupports* supports, long steps,
              double time_step, int every, int load_distribution_every, bool variable_step = false);

  // The DOFs read after each step (TimeIntegrator::Observe): the supports' displacements; the
  // motion of the rail points' DOFs and of the vehicle.
  const std::vector<int>& displacement_dofs() const { return displacement_dofs_; }
  const std::vector<int>& motion_dofs() const { return motion_dofs_; }

  // Step `step` (0 = the initial state) of the integrator, with the contact's accepted state,
  // reached in `span` steps from the last recorded one (TimeIntegrator::last_step_span; > 1 only
  // with variable_step). The steps in between, which the integrator stepped over, get every
  // per-step quantity (time, contact force, the full-rate series of the low-passed channels,
  // the output rows, the load-distribution snapshots) interpolated linearly between the two
  // states; the peaks and the supports' transitions are those of the states computed.
  void Record(long step, const TimeIntegrator& integrator, int span = 1);
  // The low-passed channels, then everything into `result` (summary peaks included).
  void Finish(SimulationResult* result);

 private:
  // A rail channel: the Hermite shape functions of its point (eq. 1) on one state vector.
  struct RailProbe {
    Eigen::Vector4d shape;
    std::array<int, 4> dofs;
    int vector = 0;         // 0 displacement, 1 velocity, 2 acceleration
    double* out = nullptr;  // output rows (nullptr for a low-passed channel)
    int full_rate = -1;     // index into full_rate_, for a low-passed channel
    double lowpass_hz = 0.0;
  };
  // A channel read from one DOF (a support or a vehicle mass).
  struct DofProbe {
    int dof = 0;
    bool acceleration = false;
    double* out = nullptr;
  };
  struct ContactProbe {
    ChannelQuantity quantity;
    double* out = nullptr;
  };
  // A channel of a nonlinear support element (its index in NonlinearSupports::elements()).
  struct SupportProbe {
    ChannelQuantity quantity;
    int element = 0;
    double* out = nullptr;
  };

  // The output channels of a state into values_, in the order of outputs_.
  void ComputeValues(const TimeIntegrator& integrator, const ContactState& cs, double rate_change);
  void WriteRow(long row, double t, const std::vector<double>& values);
  // The steps (step - span, step) stepped over, interpolated (see Record).
  void FillSpan(long step, int span, const ContactState& cs);
  void TrackPeaks(double t, const Eigen::VectorXd& a, const ContactState& cs);
  // The supports' transitions and peaks at step `step` (time t).
  void TrackSupports(long step, double t);

  const VehicleChain& vehicle_;
  const WheelRailContact& contact_;
  const NonlinearSupports* const supports_;
  const double time_step_;
  const int every_, load_every_;
  const bool snapshots_;
  SimulationResult result_;
  std::vector<RailProbe> rail_;
  std::vector<DofProbe> dofs_;
  std::vector<ContactProbe> contact_probes_;
  std::vector<SupportProbe> support_probes_;
  std::vector<std::vector<double>> full_rate_;  // [low-passed channel][step]
  std::vector<int> displacement_dofs_, motion_dofs_;
  std::vector<char> was_in_contact_;  // per support element, at the previous step
  double previous_rate_ = 0.0;        // penetration rate of the previous step, m/s
  // The output rows' channels (rail, DOF, contact, support probes in that order) and their
  // values at the last two recorded states (variable step).
  const bool variable_step_;
  std::vector<double*> outputs_;
  std::vector<double> values_, previous_values_, interpolated_;
  std::vector<double> previous_q_;  // load distribution at the last recorded state
  double previous_wheel_position_ = 0.0;
};

}  // namespace wt
