#include "model/simulation.h"

#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "base/errors.h"
#include "base/interrupt.h"
#include "integration/generalized_alpha.h"
#include "integration/modal_trapezoidal.h"
#include "model/case_io.h"
#include "post/filters.h"

namespace wt {

namespace {

WheelRailContactParams ContactParamsOf(const Case& c) {
  WheelRailContactParams p;
  p.contact = c.contact;
  p.wheel = c.wheel;
  p.rail = c.rail;
  p.speed = c.vehicle.speed_kmh / 3.6;
  p.start_position = c.vehicle.start_position;
  p.contact_damping =
      c.vehicle.contact_damper == ContactDamperMode::kContact ? c.vehicle.contact_damping : 0.0;
  p.duration = c.simulation.duration;
  return p;
}

}  // namespace

Simulation::Simulation(const Case& c) : case_(c) {
  track_ = std::make_unique<TrackModel>(case_.rail, case_.track);
  vehicle_ = std::make_unique<VehicleChain>(case_.vehicle, track_->dof_count());
  profile_ =
      std::make_unique<WheelProfile>(case_.wheel.radius, case_.wheel.defect, case_.wheel.harmonics);
  irregularity_ = std::make_unique<RailIrregularity>(case_.irregularity);
  contact_ = std::make_unique<WheelRailContact>(ContactParamsOf(case_), *track_,
                                                vehicle_->contact_dof(), *profile_, *irregularity_);
  const int n = track_->dof_count() + vehicle_->size();
  Triplets m, c_, k;
  track_->Assemble(&m, &c_, &k);
  vehicle_->Assemble(&m, &c_, &k);
  for (auto [matrix, list] : {std::pair{&system_.mass, &m}, std::pair{&system_.damping, &c_},
                              std::pair{&system_.stiffness, &k}}) {
    matrix->resize(n, n);
    matrix->setFromTriplets(list->begin(), list->end());
  }
  system_.constant_load = Eigen::VectorXd::Zero(n);
  track_->AddSelfWeight(case_.simulation.gravity, &system_.constant_load);
  vehicle_->AddGravity(case_.simulation.gravity, &system_.constant_load);
}

Simulation::~Simulation() = default;

double Simulation::RailDeflection(const Eigen::VectorXd& state, double x) const {
  int element;
  double xi;
  track_->Locate(x, &element, &xi);
  const HermiteShape shape = EvaluateHermite(xi, track_->element_length());
  double w = 0.0;
  const auto dofs = track_->element_dofs(element);
  for (int i = 0; i < 4; ++i)
    if (dofs[i] >= 0) w += shape.value[i] * state(dofs[i]);
  return w;
}

void Simulation::PrepareSolver() {
  if (case_.integration.solver != SolverKind::kModal || modes_) return;
  const int nt = track_->dof_count();
  ComplexModesOptions options;
  options.cutoff_hz = case_.integration.modal_cutoff_hz;
  options.basis_factor = case_.integration.modal_basis_factor;
  modes_ = ComplexModes::Shared(system_.mass.topLeftCorner(nt, nt),
                                system_.damping.topLeftCorner(nt, nt),
                                system_.stiffness.topLeftCorner(nt, nt), options);
}

namespace {

std::string FormatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Where a rail output channel reads from.
struct RailProbe {
  std::string label;
  int element = 0;
  Eigen::Vector4d shape;
  std::array<int, 4> dofs;
};

}  // namespace

SimulationResult Simulation::Run() {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult result;
  RunSummary& summary = result.summary;
  summary.dofs = dofs();
  summary.static_state = SolveStatic();

  const double dt = case_.simulation.time_step;
  const long steps = std::lround(case_.simulation.duration / dt);
  const int every = case_.output.every;
  const long outputs = steps / every + 1;

  // Rail probes: nodes and positions.
  std::vector<RailProbe> probes;
  auto add_probe = [&](const std::string& label, double x) {
    RailProbe p;
    p.label = label;
    double xi;
    track_->Locate(x, &p.element, &xi);
    p.shape = EvaluateHermite(xi, track_->element_length()).value;
    p.dofs = track_->element_dofs(p.element);
    probes.push_back(p);
  };
  // Output selections index into the model: check them even for a case built in code, which
  // has not been through ValidateCase.
  for (int node : case_.output.rail_nodes)
    if (node < 1 || node > track_->rail_nodes())
      throw InputError("case", "output.rail_nodes",
                       "node " + std::to_string(node) + " does not exist");
  for (double x : case_.output.rail_positions)
    if (x < 0 || x > track_->rail_length())
      throw InputError("case", "output.rail_positions", "position outside the rail");
  for (int sl : case_.output.sleepers)
    if (sl < 1 || sl > track_->sleepers())
      throw InputError("case", "output.sleepers",
                       "sleeper " + std::to_string(sl) + " does not exist" +
                           (track_->discrete_supports() ? "" : " (no discrete supports)"));
  for (int node : case_.output.rail_nodes)
    add_probe(std::string("node").append(std::to_string(node)), track_->node_position(node - 1));
  for (double x : case_.output.rail_positions) {
    std::string label = "x";
    label += FormatNumber(x);
    label += "m";
    add_probe(label, x);
  }

  auto make_group = [&](const std::string& file) {
    ChannelGroup g;
    g.file = file;
    return g;
  };
  ChannelGroup rail = make_group("rail.csv"), supports = make_group("track.csv"),
               vehicle = make_group("vehicle.csv"), contact = make_group("contact.csv");
  auto add = [&](ChannelGroup& g, const std::string& name, const std::string& unit) {
    g.channels.push_back(Channel{name, unit, std::vector<double>(outputs, 0.0)});
  };
  for (const RailProbe& p : probes) {
    add(rail, p.label + "_displacement", "m");
    add(rail, p.label + "_velocity", "m/s");
    add(rail, p.label + "_accel", "m/s^2");
  }
  std::vector<int> support_dofs;
  for (int sl : case_.output.sleepers) {
    add(supports, "sleeper" + std::to_string(sl) + "_displacement", "m");
    support_dofs.push_back(track_->sleeper_dof(sl - 1));
    for (int j = 0; j < track_->ballast_layers(); ++j) {
      add(supports,
          "sleeper" + std::to_string(sl) + "_ballast" + std::to_string(j + 1) + "_displacement",
          "m");
      support_dofs.push_back(track_->ballast_dof(sl - 1, j));
    }
  }
  add(vehicle, "wheel_position", "m");
  for (int i = 0; i < vehicle_->size(); ++i) {
    add(vehicle, vehicle_->name(i) + "_displacement", "m");
    add(vehicle, vehicle_->name(i) + "_accel", "m/s^2");
  }
  for (const auto& [name, unit] : {std::pair{"contact_force", "N"},
                                   {"penetration", "m"},
                                   {"penetration_rate", "m/s"},
                                   {"penetration_accel", "m/s^2"},
                                   {"contact_length", "m"},
                                   {"contact_position", "m"}})
    add(contact, name, unit);

  result.time.assign(outputs, 0.0);
  result.step_time.assign(steps + 1, 0.0);
  result.step_force.assign(steps + 1, 0.0);
  const bool distributed = case_.contact.model == ContactModel::kDistributed;
  const int load_every = case_.output.load_distribution_every;
  if (distributed) {
    result.load_offsets = contact_->ray_offsets();
    const long snapshots = steps / load_every + 1;
    result.load_times.reserve(snapshots);
    result.load_wheel_positions.reserve(snapshots);
    result.load_values.reserve(snapshots);
  }
  summary.accelerations.resize(vehicle_->size());
  for (int i = 0; i < vehicle_->size(); ++i) summary.accelerations[i].name = vehicle_->name(i);

  std::unique_ptr<TimeIntegrator> integrator = MakeIntegrator();
  std::vector<int> observed;
  for (const RailProbe& p : probes)
    for (int i = 0; i < 4; ++i)
      if (p.dofs[i] >= 0 && p.shape[i] != 0.0) observed.push_back(p.dofs[i]);
  for (int i = 0; i < vehicle_->size(); ++i) observed.push_back(vehicle_->dof(i));
  integrator->Observe(support_dofs, observed);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs());
  integrator->Initialize(0.0, summary.static_state.displacement, zero, zero);
  summary.integrator = integrator->name();

  // Rail accelerations are low-passed at the full rate and decimated afterwards: decimated
  // first, the undamped Nyquist-rate oscillation of the highest beam modes would alias.
  const double cutoff = case_.output.rail_accel_lowpass_hz;
  const bool filter_rail = cutoff > 0.0 && outputs > 16;
  std::vector<std::vector<double>> full_rate_accel(
      filter_rail ? probes.size() : 0, std::vector<double>(filter_rail ? steps + 1 : 0, 0.0));
  double previous_rate = contact_->accepted().penetration_rate;
  auto record = [&](long step) {
    const Eigen::VectorXd& u = integrator->displacement();
    const Eigen::VectorXd& v = integrator->velocity();
    const Eigen::VectorXd& a = integrator->acceleration();
    const ContactState& cs = contact_->accepted();
    const double t = integrator->time();
    result.step_time[step] = t;
    result.step_force[step] = cs.force;
    for (int i = 0; i < vehicle_->size(); ++i) {
      const double acc = std::abs(a(vehicle_->dof(i)));
      if (acc > summary.accelerations[i].max_abs_accel) {
        summary.accelerations[i].max_abs_accel = acc;
        summary.accelerations[i].time = t;
      }
    }
    if (cs.force > summary.peak_force) {
      summary.peak_force = cs.force;
      summary.peak_time = t;
    }
    const double rate_change = step == 0 ? 0.0 : (cs.penetration_rate - previous_rate) / dt;
    previous_rate = cs.penetration_rate;
    if (distributed && step % load_every == 0) {
      result.load_times.push_back(t);
      result.load_wheel_positions.push_back(cs.wheel_position);
      result.load_values.push_back(contact_->load_distribution());
    }
    if (filter_rail) {
      for (size_t i = 0; i < probes.size(); ++i) {
        double wa = 0.0;
        for (int k = 0; k < 4; ++k)
          if (probes[i].dofs[k] >= 0 && probes[i].shape[k] != 0.0)
            wa += probes[i].shape[k] * a(probes[i].dofs[k]);
        full_rate_accel[i][step] = wa;
      }
    }
    if (step % every != 0) return;
    const long row = step / every;
    result.time[row] = t;
    int c = 0;
    for (const RailProbe& p : probes) {
      double w = 0, wv = 0, wa = 0;
      for (int i = 0; i < 4; ++i) {
        if (p.dofs[i] < 0 || p.shape[i] == 0.0) continue;
        w += p.shape[i] * u(p.dofs[i]);
        wv += p.shape[i] * v(p.dofs[i]);
        wa += p.shape[i] * a(p.dofs[i]);
      }
      rail.channels[c++].values[row] = w;
      rail.channels[c++].values[row] = wv;
      rail.channels[c++].values[row] = wa;
    }
    for (size_t i = 0; i < support_dofs.size(); ++i)
      supports.channels[i].values[row] = u(support_dofs[i]);
    vehicle.channels[0].values[row] = cs.wheel_position;
    for (int i = 0; i < vehicle_->size(); ++i) {
      vehicle.channels[1 + 2 * i].values[row] = u(vehicle_->dof(i));
      vehicle.channels[2 + 2 * i].values[row] = a(vehicle_->dof(i));
    }
    const double values[] = {cs.force,    cs.penetration,    cs.penetration_rate,
                             rate_change, cs.contact_length, cs.position};
    for (int i = 0; i < 6; ++i) contact.channels[i].values[row] = values[i];
  };

  record(0);
  for (long step = 1; step <= steps; ++step) {
    integrator->Step();
    record(step);
    if ((step & 1023) == 0) ThrowIfInterrupted();
  }
  const IntegratorStats stats = integrator->stats();
  summary.steps = stats.steps;
  summary.newton_iterations = stats.newton_iterations;
  summary.max_newton_iterations = stats.max_newton_iterations;

  // Low-pass filtered rail accelerations (an accelerometer's band).
  if (filter_rail) {
    for (size_t i = 0; i < probes.size(); ++i) {
      const Channel& raw = rail.channels[3 * i + 2];
      Channel filtered{raw.name + "_lp" + FormatNumber(cutoff) + "Hz", "m/s^2", {}};
      const std::vector<double> full =
          LowPassZeroPhase(full_rate_accel[i], 1.0 / dt, cutoff, 4, "output.rail_accel_lowpass_hz");
      filtered.values.resize(outputs);
      for (long row = 0; row < outputs; ++row) filtered.values[row] = full[row * every];
      rail.channels.push_back(std::move(filtered));
    }
  }

  // Events.
  // Contact loss; intervals separated by less than kChatter of contact are one flight (the
  // force flickers near zero as the wheel leaves the flat's corner).
  constexpr double kChatter = 1e-4;  // s
  for (const ContactLossInterval& l : FindContactLoss(result.step_time, result.step_force)) {
    if (!summary.contact_loss.empty() && l.start_s - summary.contact_loss.back().end_s < kChatter)
      summary.contact_loss.back().end_s = l.end_s;
    else
      summary.contact_loss.push_back(l);
  }
  if (case_.wheel.defect.type != DefectType::kNone) {
    const double period =
        2 * std::numbers::pi * case_.wheel.radius / (case_.vehicle.speed_kmh / 3.6);
    std::vector<double> passages;
    for (int n = -1; n < 100000; ++n) {
      const double t = contact_->defect_passage_time(n);
      if (t > case_.simulation.duration) break;
      if (t >= 0.0) passages.push_back(t);
    }
    const double window = 0.25 * period;
    summary.impacts = FindFlatImpacts(result.step_time, result.step_force, passages, window);
    // The landing ends the first (merged) flight that starts in the passage's window.
    for (size_t i = 0; i < summary.impacts.size(); ++i) {
      summary.impacts[i].landing_s = std::nan("");
      for (const ContactLossInterval& l : summary.contact_loss) {
        if (std::abs(l.start_s - passages[i]) <= window) {
          if (l.end_s < case_.simulation.duration) summary.impacts[i].landing_s = l.end_s + dt;
          break;
        }
      }
    }
  } else {
    summary.impacts = FindLandingImpacts(result.step_time, result.step_force);
  }

  // Moved one by one: an initializer list would copy every channel.
  result.groups.reserve(4);
  for (ChannelGroup* g : {&rail, &supports, &vehicle, &contact})
    result.groups.push_back(std::move(*g));
  if (result.groups[1].channels.empty()) result.groups.erase(result.groups.begin() + 1);
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace wt
