// What a run of the model returns: the summary figures, the recorded channels (by name, see
// output_layout.h) and the full-rate series the events are found in.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "io/run_folder.h"
#include "model/output_layout.h"
#include "post/events.h"

namespace wt {

struct StaticState {
  double wheel_load = 0.0;            // N, contact force at equilibrium
  double penetration = 0.0;           // m, largest penetration
  double rail_deflection = 0.0;       // m, rail under the wheel centre
  double contact_displacement = 0.0;  // m, of the contact mass
  Eigen::VectorXd displacement;       // the full static state
};

// One CSV file worth of channels sharing the time column; Channel::name is the CSV label.
struct ChannelGroup {
  std::string file;  // e.g. "rail.csv"
  std::vector<Channel> channels;
};

struct MassPeak {
  std::string name;
  double max_abs_accel = 0.0;  // m/s^2
  double time = 0.0;           // s
};

// One nonlinear support element over the run, from its accepted state at every step (not the
// output stride): when it closes (comes into contact) and opens, its peak force, its opening.
struct SupportElementSummary {
  int sleeper = 0;      // 1-based
  std::string element;  // "pad", "ballast1", ..., "subgrade"
  double gap = 0.0;     // m, the law's gap
  bool one_sided = false;
  bool in_contact_at_start = true;  // at t = 0, the static equilibrium
  // Times (s) of the first step in contact after an open one, and of the first open step.
  std::vector<double> closes_s, opens_s;
  double max_force = 0.0, max_force_time = 0.0;  // N (compressive), s
  // max(0, gap - compression) over the run, m (0 and 0 for a two-sided element).
  double min_opening = 0.0, max_opening = 0.0;
};

struct RunSummary {
  int dofs = 0;
  StaticState static_state;
  double peak_force = 0.0, peak_time = 0.0;  // N, s
  std::vector<MassPeak> accelerations;
  std::vector<ImpactEvent> impacts;
  std::vector<ContactLossInterval> contact_loss;
  std::vector<SupportElementSummary> supports;  // the nonlinear support elements; empty if none
  double wall_time = 0.0;                       // s
  long steps = 0;
  long steps_taken = 0;  // the steps solved: fewer than `steps` with a variable step
  long newton_iterations = 0;
  int max_newton_iterations = 0;
  std::string integrator;
};

struct SimulationResult {
  RunSummary summary;
  OutputLayout layout;               // the recorded channels: ids, labels, units, files
  std::vector<double> time;          // output times (s)
  std::vector<ChannelGroup> groups;  // one per layout file, e.g. rail.csv, track.csv, ...
  // Full-rate contact force, for events and calibration.
  std::vector<double> step_time, step_force;
  // q(x) snapshots (distributed contact): offsets from the wheel centre and values.
  std::vector<double> load_times, load_offsets, load_wheel_positions;
  std::vector<std::vector<double>> load_values;  // [snapshot][ray], N/m

  // The series of channel `id` (output_layout.h). Throws a one-line InputError naming the id
  // when the run did not record it.
  const Channel& Find(std::string_view id) const {
    const ChannelInfo& c = layout.Find(id);
    return groups[c.group].channels[c.column];
  }
};

}  // namespace wt
