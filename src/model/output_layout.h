// The output channels of a run, by name. A channel id is a quantity and a location:
//
//   rail_displacement:node=71   rail_velocity:x=3.8   rail_accel:node=71
//   rail_accel:node=71:lowpass_hz=5000             (zero-phase low-pass at the full rate)
//   sleeper_displacement:sleeper=8   ballast_displacement:sleeper=8:layer=1
//   sleeper_accel:sleeper=8
//   support_force:sleeper=8:element=ballast1   support_compression:sleeper=8:element=ballast1
//   support_opening:sleeper=8:element=ballast1   support_contact:sleeper=8:element=ballast1
//                                                  (nonlinear support elements only)
//   wheel_position   mass_displacement:wheelset   mass_accel:wheelset
//   contact_force   penetration   penetration_rate   penetration_accel
//   contact_length   contact_position
//
// (nodes, sleepers and layers 1-based, x in metres along the rail, masses by their
// vehicle.names, support elements pad | ballast1..ballastL | subgrade: SupportElementName). Each
// channel has a unit, the file it is written to and its CSV column label (the labels of the run
// folder, e.g. "node71_accel" in rail.csv). A caller asks for channels with an OutputRequest;
// Simulation::Run computes those and no other.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/case.h"

namespace wt {

// What a channel measures and how it is computed from the state of a step.
enum class ChannelQuantity {
  kRailDisplacement,     // w at a rail point: Hermite interpolation of the rail DOFs (eq. 1)
  kRailVelocity,         // dw/dt, the same interpolation of the velocities
  kRailAccel,            // d2w/dt2, the same interpolation of the accelerations
  kSleeperDisplacement,  // the sleeper DOF
  kBallastDisplacement,  // a ballast layer's DOF under a sleeper
  kSleeperAccel,         // the sleeper DOF's acceleration (a sleeper accelerometer)
  kWheelPosition,        // x of the wheel centre (contact state)
  kMassDisplacement,     // a vehicle mass DOF
  kMassAccel,            // its acceleration
  kContactForce,         // total wheel-rail force (eq. 11)
  kPenetration,          // largest penetration over the rays
  kPenetrationRate,      // its rate
  kPenetrationAccel,     // backward difference of the rate over one time step (derived)
  kContactLength,        // length of the contact patch
  kContactPosition,      // x of the contact centre
  // A nonlinear support element (track/nonlinear_supports.h), from its accepted state:
  kSupportForce,        // N(d, d'), compressive positive
  kSupportCompression,  // d = u_above - u_below (m, positive down: the element shortens)
  kSupportOpening,      // max(0, gap - d) of a one-sided element (0 in contact); 0 if two-sided
  kSupportContact,      // 1 in contact, 0 open
};

struct ChannelInfo {
  std::string id;     // canonical id, e.g. "rail_accel:node=71"
  std::string label;  // CSV column name, e.g. "node71_accel"
  std::string unit;   // e.g. "m/s^2"
  std::string file;   // e.g. "rail.csv"
  ChannelQuantity quantity = ChannelQuantity::kContactForce;
  // The location; which fields apply depends on the quantity.
  int node = 0;                                                // 1-based rail node, 0 = position
  double position = std::numeric_limits<double>::quiet_NaN();  // m along the rail
  int sleeper = 0;                                             // 1-based
  int layer = 0;                                               // 1-based ballast layer
  std::string mass;                                            // vehicle mass name
  int mass_index = -1;                                         // its index in vehicle.names
  std::string element;     // support element: "pad", "ballast1", ..., "subgrade"
  int support_index = -1;  // its index in OutputDimensions::nonlinear_supports
  // Zero-phase Butterworth low-pass (order 4, post/filters.h) of the full-rate series before
  // decimation, Hz; 0 = the raw series.
  double lowpass_hz = 0.0;
  // Where the series is stored: SimulationResult::groups[group].channels[column].
  int group = 0, column = 0;

  bool is_rail() const { return quantity <= ChannelQuantity::kRailAccel; }
};

// One support element: its sleeper (1-based) and SupportElementName ("pad", "ballast1", ...).
struct SupportElementKey {
  int sleeper = 0;
  std::string element;
};

// What a channel id may name in one model (Simulation::output_dimensions()).
struct OutputDimensions {
  int rail_nodes = 0;
  double rail_length = 0.0;  // m
  int sleepers = 0;
  bool discrete_supports = true;
  int ballast_layers = 0;
  std::vector<std::string> masses;  // vehicle.names, top to bottom
  // The nonlinear support elements, in NonlinearSupports::elements() order (empty when every
  // support is linear): the only elements the support_* channels may name.
  std::vector<SupportElementKey> nonlinear_supports;
};

// Parses one id: fills the quantity, unit, file, location, canonical id and label. Throws a
// one-line InputError("channel", id, reason) for an unknown quantity or a malformed location.
ChannelInfo ParseChannelId(std::string_view id);
// ParseChannelId, then checks the location against the model (and sets mass_index). Throws a
// one-line InputError("channel", id, reason) for a location that is not in the model too.
ChannelInfo ResolveChannel(std::string_view id, const OutputDimensions& dimensions);

// The canonical id of a rail channel at a node (node > 0) or at a position x (m).
std::string RailChannelId(ChannelQuantity quantity, int node, double x, double lowpass_hz = 0.0);

// The channels of a run, grouped by file: files in the order of their first channel, each
// file's columns in the order of the ids.
class OutputLayout {
 public:
  OutputLayout() = default;
  // Throws InputError (ResolveChannel) for a bad id. An id given twice gets two columns (as
  // output.rail_nodes = [71, 71] always had); Find returns the first. `files` come
  // first (OutputRequest::files).
  OutputLayout(std::span<const std::string> ids, const OutputDimensions& dimensions,
               std::span<const std::string> files = {});

  const std::vector<ChannelInfo>& channels() const { return channels_; }
  const std::vector<std::string>& files() const { return files_; }
  // The channel of `id` (canonical or not: "x=3.80" finds "x=3.8"). Throws a one-line
  // InputError("channel", id, ...) when the layout has no such channel.
  const ChannelInfo& Find(std::string_view id) const;
  const ChannelInfo* TryFind(std::string_view id) const;

 private:
  std::vector<ChannelInfo> channels_;
  std::vector<std::string> files_;
};

// What a caller wants recorded: the channels, the output stride and the q(x) snapshots.
struct OutputRequest {
  // Channel ids (see above), in output order.
  std::vector<std::string> channels;
  // Record every n-th time step (the output rate is 1 / (every time_step)); >= 1.
  int every = 1;
  // Steps between snapshots of the distributed contact's load q(x) (load_distribution.csv);
  // 0 = none. Ignored for the point contact.
  int load_distribution_every = 0;
  // Files that come first, in this order, and are written even when no channel goes to them
  // (a case's rail.csv, which holds the time column alone when the case has no rail point).
  std::vector<std::string> files;

  bool IsValid(std::string* error) const;
};

// What the case's [output] section asks for, which is what a run folder holds: for each rail
// point (output.rail_nodes, then output.rail_positions) displacement, velocity and
// acceleration; the low-passed accelerations (output.rail_accel_lowpass_hz, when > 0 and the
// run has more than 16 output rows); per output sleeper its displacement and its ballast
// layers'; the wheel position and each mass's displacement and acceleration; the six contact
// channels; per nonlinear support element its force, opening and contact (the DOF budget keeps
// them few; none on a linear track). Stride output.every, q(x) snapshots every
// output.load_distribution_every steps.
OutputRequest CaseOutputRequest(const Case& c, const OutputDimensions& dimensions);

}  // namespace wt
