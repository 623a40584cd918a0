#include "model/recorder.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "base/interrupt.h"
#include "post/filters.h"

namespace wt {

namespace {

using Q = ChannelQuantity;

// w = N(xi) . q_e over the element's existing DOFs (eq. 1), in the shape functions' order.
template <typename Probe>
double Interpolate(const Probe& p, const Eigen::VectorXd& x) {
  double w = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (p.dofs[i] < 0 || p.shape[i] == 0.0) continue;
    w += p.shape[i] * x(p.dofs[i]);
  }
  return w;
}

double ContactValue(Q quantity, const ContactState& cs, double rate_change) {
  switch (quantity) {
    case Q::kWheelPosition:
      return cs.wheel_position;
    case Q::kContactForce:
      return cs.force;
    case Q::kPenetration:
      return cs.penetration;
    case Q::kPenetrationRate:
      return cs.penetration_rate;
    case Q::kPenetrationAccel:
      return rate_change;
    case Q::kContactLength:
      return cs.contact_length;
    case Q::kContactPosition:
      return cs.position;
    default:
      WT_CHECK(false, "not a contact channel");
  }
}

// max(0, gap - d): how far a one-sided element is from touching (0 in contact); 0 if two-sided.
double Opening(const SupportLaw& law, const SupportElementState& state) {
  return law.one_sided() ? std::max(0.0, law.gap - state.compression) : 0.0;
}

double SupportValue(Q quantity, const SupportLaw& law, const SupportElementState& state) {
  switch (quantity) {
    case Q::kSupportForce:
      return state.force;
    case Q::kSupportCompression:
      return state.compression;
    case Q::kSupportOpening:
      return Opening(law, state);
    case Q::kSupportContact:
      return state.in_contact ? 1.0 : 0.0;
    default:
      WT_CHECK(false, "not a support channel");
  }
}

// Transitions per element reserved up front (more are rare: a chattering contact).
constexpr size_t kReservedTransitions = 16;

}  // namespace

RunRecorder::RunRecorder(const OutputLayout& layout, const TrackModel& track,
                         const VehicleChain& vehicle, const WheelRailContact& contact,
                         const NonlinearSupports* supports, long steps, double time_step, int every,
                         int load_distribution_every, bool variable_step)
    : vehicle_(vehicle),
      contact_(contact),
      supports_(supports),
      time_step_(time_step),
      every_(every),
      load_every_(load_distribution_every),
      snapshots_(load_distribution_every > 0),
      variable_step_(variable_step) {
  WT_CHECK(every >= 1 && steps >= 0, "recorder stride");
  const long outputs = steps / every + 1;
  ThrowIfInterrupted();
  result_.time.assign(outputs, 0.0);
  result_.step_time.assign(steps + 1, 0.0);
  ThrowIfInterrupted();
  result_.step_force.assign(steps + 1, 0.0);
  if (snapshots_) {
    result_.load_offsets = contact.ray_offsets();
    const long snapshots = steps / load_every_ + 1;
    result_.load_times.reserve(snapshots);
    result_.load_wheel_positions.reserve(snapshots);
    result_.load_values.reserve(snapshots);
  }
  for (const std::string& file : layout.files()) result_.groups.push_back({file, {}});
  // One channel at a time, the signal checked before each: a long run's buffers take seconds
  // to allocate and fill (8M steps: ~4 GB), which a Ctrl-C must not wait for.
  for (const ChannelInfo& c : layout.channels()) {
    ThrowIfInterrupted();
    result_.groups[c.group].channels.push_back(
        Channel{c.label, c.unit, std::vector<double>(outputs, 0.0)});
  }
  for (const ChannelInfo& c : layout.channels()) {
    double* const out = result_.groups[c.group].channels[c.column].values.data();
    if (c.is_rail()) {
      RailProbe p;
      const double x = c.node > 0 ? track.node_position(c.node - 1) : c.position;
      int element;
      double xi;
      track.Locate(x, &element, &xi);
      p.shape = EvaluateHermite(xi, track.element_length()).value;
      p.dofs = track.element_dofs(element);
      p.vector = static_cast<int>(c.quantity) - static_cast<int>(Q::kRailDisplacement);
      p.out = out;
      p.lowpass_hz = c.lowpass_hz;
      if (c.lowpass_hz > 0) {
        p.full_rate = static_cast<int>(full_rate_.size());
        full_rate_.emplace_back(steps + 1, 0.0);
      }
      for (int i = 0; i < 4; ++i)
        if (p.dofs[i] >= 0 && p.shape[i] != 0.0) motion_dofs_.push_back(p.dofs[i]);
      rail_.push_back(p);
    } else if (c.quantity == Q::kSleeperDisplacement) {
      dofs_.push_back({track.sleeper_dof(c.sleeper - 1), false, out});
      displacement_dofs_.push_back(dofs_.back().dof);
    } else if (c.quantity == Q::kSleeperAccel) {
      dofs_.push_back({track.sleeper_dof(c.sleeper - 1), true, out});
      motion_dofs_.push_back(dofs_.back().dof);
    } else if (c.quantity == Q::kBallastDisplacement) {
      dofs_.push_back({track.ballast_dof(c.sleeper - 1, c.layer - 1), false, out});
      displacement_dofs_.push_back(dofs_.back().dof);
    } else if (c.quantity >= Q::kSupportForce && c.quantity <= Q::kSupportContact) {
      WT_CHECK(supports && c.support_index >= 0 &&
                   c.support_index < static_cast<int>(supports->elements().size()),
               "a support channel without its element");
      support_probes_.push_back({c.quantity, c.support_index, out});
    } else if (c.quantity == Q::kMassDisplacement || c.quantity == Q::kMassAccel) {
      dofs_.push_back({vehicle.dof(c.mass_index), c.quantity == Q::kMassAccel, out});
    } else {
      contact_probes_.push_back({c.quantity, out});
    }
  }
  for (const RailProbe& p : rail_)
    if (p.full_rate < 0) outputs_.push_back(p.out);
  for (const DofProbe& p : dofs_) outputs_.push_back(p.out);
  for (const ContactProbe& p : contact_probes_) outputs_.push_back(p.out);
  for (const SupportProbe& p : support_probes_) outputs_.push_back(p.out);
  values_.assign(outputs_.size(), 0.0);
  previous_values_.assign(outputs_.size(), 0.0);
  interpolated_.assign(outputs_.size(), 0.0);
  if (snapshots_ && variable_step_) previous_q_.assign(contact.ray_offsets().size(), 0.0);
  // The vehicle's motion always: the summary's peak accelerations.
  for (int i = 0; i < vehicle.size(); ++i) motion_dofs_.push_back(vehicle.dof(i));
  result_.summary.accelerations.resize(vehicle.size());
  for (int i = 0; i < vehicle.size(); ++i) result_.summary.accelerations[i].name = vehicle.name(i);
  if (!supports) return;
  for (const SupportElement& e : supports->elements()) {
    SupportElementSummary s;
    s.sleeper = e.sleeper + 1;
    s.element = e.name;
    s.gap = e.law.gap;
    s.one_sided = e.law.one_sided();
    s.closes_s.reserve(kReservedTransitions);
    s.opens_s.reserve(kReservedTransitions);
    result_.summary.supports.push_back(std::move(s));
  }
  was_in_contact_.assign(supports->elements().size(), 1);
}

void RunRecorder::TrackSupports(long step, double t) {
  const std::vector<SupportElement>& elements = supports_->elements();
  const std::vector<SupportElementState>& states = supports_->accepted();
  for (size_t i = 0; i < elements.size(); ++i) {
    const SupportElementState& state = states[i];
    SupportElementSummary& s = result_.summary.supports[i];
    const double opening = Opening(elements[i].law, state);
    if (step == 0) {
      s.in_contact_at_start = state.in_contact;
      was_in_contact_[i] = state.in_contact;
      s.max_force = state.force;
      s.max_force_time = t;
      s.min_opening = s.max_opening = opening;
      continue;
    }
    if (state.in_contact != static_cast<bool>(was_in_contact_[i])) {
      (state.in_contact ? s.closes_s : s.opens_s).push_back(t);
      was_in_contact_[i] = state.in_contact;
    }
    if (state.force > s.max_force) {
      s.max_force = state.force;
      s.max_force_time = t;
    }
    s.min_opening = std::min(s.min_opening, opening);
    s.max_opening = std::max(s.max_opening, opening);
  }
}

void RunRecorder::TrackPeaks(double t, const Eigen::VectorXd& a, const ContactState& cs) {
  RunSummary& summary = result_.summary;
  for (int i = 0; i < vehicle_.size(); ++i) {
    const double acc = std::abs(a(vehicle_.dof(i)));
    if (acc > summary.accelerations[i].max_abs_accel) {
      summary.accelerations[i].max_abs_accel = acc;
      summary.accelerations[i].time = t;
    }
  }
  if (cs.force > summary.peak_force) {
    summary.peak_force = cs.force;
    summary.peak_time = t;
  }
}

void RunRecorder::Record(long step, const TimeIntegrator& integrator, int span) {
  WT_CHECK(span == 1 || (variable_step_ && span > 1 && step - span >= 0),
           "a span without variable_step");
  const Eigen::VectorXd& a = integrator.acceleration();
  const ContactState& cs = contact_.accepted();
  const double t = integrator.time();
  result_.step_time[step] = t;
  result_.step_force[step] = cs.force;
  TrackPeaks(t, a, cs);
  if (supports_) TrackSupports(step, t);
  const double elapsed = span == 1 ? time_step_ : span * time_step_;
  const double rate_change = step == 0 ? 0.0 : (cs.penetration_rate - previous_rate_) / elapsed;
  previous_rate_ = cs.penetration_rate;
  // Low-passed channels: every step, filtered in Finish.
  for (const RailProbe& p : rail_)
    if (p.full_rate >= 0) full_rate_[p.full_rate][step] = Interpolate(p, a);
  const bool row_due = step % every_ == 0;
  if (row_due || variable_step_) ComputeValues(integrator, cs, rate_change);
  if (span > 1) FillSpan(step, span, cs);
  if (snapshots_ && step % load_every_ == 0) {
    result_.load_times.push_back(t);
    result_.load_wheel_positions.push_back(cs.wheel_position);
    result_.load_values.push_back(contact_.load_distribution());
  }
  if (row_due) WriteRow(step / every_, t, values_);
  if (!variable_step_) return;
  std::copy(values_.begin(), values_.end(), previous_values_.begin());
  if (snapshots_) {
    const std::vector<double>& q = contact_.load_distribution();
    std::copy(q.begin(), q.end(), previous_q_.begin());
  }
  previous_wheel_position_ = cs.wheel_position;
}

void RunRecorder::FillSpan(long step, int span, const ContactState& cs) {
  // Support states (open/closed) must not be interpolated: NonlinearSupports gives no
  // SmoothUntil hint, so a run with supports takes only fine steps.
  WT_CHECK(supports_ == nullptr, "a step longer than time_step in a run with nonlinear supports");
  const long start = step - span;
  const double t0 = result_.step_time[start], t1 = result_.step_time[step];
  auto lerp = [](double a, double b, double w) { return a + w * (b - a); };
  for (long s = start + 1; s < step; ++s) {
    const double w = static_cast<double>(s - start) / span;
    result_.step_time[s] = lerp(t0, t1, w);
    result_.step_force[s] = lerp(result_.step_force[start], result_.step_force[step], w);
    for (std::vector<double>& series : full_rate_) series[s] = lerp(series[start], series[step], w);
  }
  std::vector<double>& row = interpolated_;
  for (long s = (start / every_ + 1) * every_; s < step; s += every_) {
    const double w = static_cast<double>(s - start) / span;
    for (size_t i = 0; i < values_.size(); ++i) row[i] = lerp(previous_values_[i], values_[i], w);
    WriteRow(s / every_, lerp(t0, t1, w), row);
  }
  if (!snapshots_) return;
  const std::vector<double>& q = contact_.load_distribution();
  for (long s = (start / load_every_ + 1) * load_every_; s < step; s += load_every_) {
    const double w = static_cast<double>(s - start) / span;
    result_.load_times.push_back(lerp(t0, t1, w));
    result_.load_wheel_positions.push_back(lerp(previous_wheel_position_, cs.wheel_position, w));
    std::vector<double> values(q.size());
    for (size_t k = 0; k < q.size(); ++k) values[k] = lerp(previous_q_[k], q[k], w);
    result_.load_values.push_back(std::move(values));
  }
}

void RunRecorder::ComputeValues(const TimeIntegrator& integrator, const ContactState& cs,
                                double rate_change) {
  const Eigen::VectorXd* state[] = {&integrator.displacement(), &integrator.velocity(),
                                    &integrator.acceleration()};
  size_t i = 0;
  for (const RailProbe& p : rail_)
    if (p.full_rate < 0) values_[i++] = Interpolate(p, *state[p.vector]);
  for (const DofProbe& p : dofs_) values_[i++] = (*state[p.acceleration ? 2 : 0])(p.dof);
  for (const ContactProbe& p : contact_probes_)
    values_[i++] = ContactValue(p.quantity, cs, rate_change);
  for (const SupportProbe& p : support_probes_)
    values_[i++] = SupportValue(p.quantity, supports_->elements()[p.element].law,
                                supports_->accepted()[p.element]);
}

void RunRecorder::WriteRow(long row, double t, const std::vector<double>& values) {
  result_.time[row] = t;
  for (size_t i = 0; i < outputs_.size(); ++i) outputs_[i][row] = values[i];
}

void RunRecorder::Finish(SimulationResult* result) {
  const long outputs = static_cast<long>(result_.time.size());
  for (const RailProbe& p : rail_) {
    if (p.full_rate < 0) continue;
    // An accelerometer's band: zero-phase at the full rate, then decimated.
    const std::vector<double> full = LowPassZeroPhase(
        full_rate_[p.full_rate], 1.0 / time_step_, p.lowpass_hz, 4, "output.rail_accel_lowpass_hz");
    for (long row = 0; row < outputs; ++row) p.out[row] = full[row * every_];
  }
  result->time = std::move(result_.time);
  result->groups = std::move(result_.groups);
  result->step_time = std::move(result_.step_time);
  result->step_force = std::move(result_.step_force);
  result->load_times = std::move(result_.load_times);
  result->load_offsets = std::move(result_.load_offsets);
  result->load_wheel_positions = std::move(result_.load_wheel_positions);
  result->load_values = std::move(result_.load_values);
  result->summary.accelerations = std::move(result_.summary.accelerations);
  result->summary.peak_force = result_.summary.peak_force;
  result->summary.peak_time = result_.summary.peak_time;
  result->summary.supports = std::move(result_.summary.supports);
}

}  // namespace wt
