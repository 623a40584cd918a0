#include "model/simulation.h"

#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <numbers>

#include "base/errors.h"
#include "base/interrupt.h"
#include "integration/generalized_alpha.h"
#include "integration/modal_trapezoidal.h"
#include "model/case_io.h"
#include "model/recorder.h"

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
  if (NonlinearSupports::Any(case_.track)) supports_ = std::make_unique<NonlinearSupports>(*track_);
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
  options.reuse_basis = case_.integration.modal_basis_reuse;
  modes_ = ComplexModes::Shared(system_.mass.topLeftCorner(nt, nt),
                                system_.damping.topLeftCorner(nt, nt),
                                system_.stiffness.topLeftCorner(nt, nt), options);
}

OutputDimensions Simulation::output_dimensions() const {
  OutputDimensions d;
  d.rail_nodes = track_->rail_nodes();
  d.rail_length = track_->rail_length();
  d.sleepers = track_->sleepers();
  d.discrete_supports = track_->discrete_supports();
  d.ballast_layers = track_->ballast_layers();
  for (int i = 0; i < vehicle_->size(); ++i) d.masses.push_back(vehicle_->name(i));
  if (supports_)
    for (const SupportElement& e : supports_->elements())
      d.nonlinear_supports.push_back({e.sleeper + 1, e.name});
  return d;
}

OutputRequest Simulation::DefaultOutputRequest() const {
  return CaseOutputRequest(case_, output_dimensions());
}

SimulationResult Simulation::Run() { return Record(DefaultOutputRequest(), true); }

SimulationResult Simulation::Run(const OutputRequest& request) { return Record(request, false); }

void Simulation::CheckCaseOutputs() const {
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
}

SimulationResult Simulation::Record(const OutputRequest& request, bool check_case_outputs) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::string invalid;
  if (!request.IsValid(&invalid)) throw InputError("output request", "", invalid);
  SimulationResult result;
  RunSummary& summary = result.summary;
  summary.dofs = dofs();
  summary.static_state = SolveStatic();
  if (check_case_outputs) CheckCaseOutputs();
  result.layout = OutputLayout(request.channels, output_dimensions(), request.files);

  const double dt = case_.simulation.time_step;
  const long steps = std::lround(case_.simulation.duration / dt);
  const bool distributed = case_.contact.model == ContactModel::kDistributed;
  const bool variable_step =
      case_.integration.solver == SolverKind::kModal && case_.integration.max_step_factor > 1;
  RunRecorder recorder(result.layout, *track_, *vehicle_, *contact_, supports_.get(), steps, dt,
                       request.every, distributed ? request.load_distribution_every : 0,
                       variable_step);
  std::unique_ptr<TimeIntegrator> integrator = MakeIntegrator();
  integrator->Observe(recorder.displacement_dofs(), recorder.motion_dofs());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs());
  integrator->Initialize(0.0, summary.static_state.displacement, zero, zero);
  Integrate(steps, integrator.get(), &recorder, variable_step);
  summary.integrator = integrator->name();  // after the run: a variable step's steps taken
  const IntegratorStats stats = integrator->stats();
  summary.steps = stats.steps;
  summary.steps_taken = stats.steps_taken > 0 ? stats.steps_taken : stats.steps;
  summary.newton_iterations = stats.newton_iterations;
  summary.max_newton_iterations = stats.max_newton_iterations;
  recorder.Finish(&result);
  FindEvents(&result);
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

void Simulation::Integrate(long steps, TimeIntegrator* integrator, RunRecorder* recorder,
                           bool variable_step) {
  recorder->Record(0, *integrator);
  if (!variable_step) {
    for (long step = 1; step <= steps; ++step) {
      integrator->Step();
      recorder->Record(step, *integrator);
      if ((step & 1023) == 0) ThrowIfInterrupted();
    }
    return;
  }
  // Up to the run's end, several steps of time_step at a time where the integrator can.
  long taken = 0;
  for (long step = 0; step < steps;) {
    integrator->LimitNextSpan(steps - step);
    integrator->Step();
    const int span = integrator->last_step_span();
    WT_CHECK(span >= 1 && span <= steps - step, "the integrator stepped past the run");
    step += span;
    recorder->Record(step, *integrator, span);
    if ((++taken & 1023) == 0) ThrowIfInterrupted();
  }
}

void Simulation::FindEvents(SimulationResult* result) const {
  RunSummary& summary = result->summary;
  const double dt = case_.simulation.time_step;
  // Contact loss; intervals separated by less than kChatter of contact are one flight (the
  // force flickers near zero as the wheel leaves the flat's corner).
  constexpr double kChatter = 1e-4;  // s
  for (const ContactLossInterval& l : FindContactLoss(result->step_time, result->step_force)) {
    if (!summary.contact_loss.empty() && l.start_s - summary.contact_loss.back().end_s < kChatter)
      summary.contact_loss.back().end_s = l.end_s;
    else
      summary.contact_loss.push_back(l);
  }
  if (case_.wheel.defect.type == DefectType::kNone) {
    summary.impacts = FindLandingImpacts(result->step_time, result->step_force);
    return;
  }
  const double period = 2 * std::numbers::pi * case_.wheel.radius / (case_.vehicle.speed_kmh / 3.6);
  std::vector<double> passages;
  for (int n = -1; n < 100000; ++n) {
    const double t = contact_->defect_passage_time(n);
    if (t > case_.simulation.duration) break;
    if (t >= 0.0) passages.push_back(t);
  }
  const double window = 0.25 * period;
  summary.impacts = FindFlatImpacts(result->step_time, result->step_force, passages, window);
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
}

}  // namespace wt
