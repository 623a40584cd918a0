// wheeltrack bench: one calibration evaluation timed as a calibration runs it, and a whole spec.
#include "cli/bench_eval.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <streambuf>

#include "base/errors.h"
#include "base/format.h"
#include "core/problem.h"  // calibration/
#include "core/sensors.h"
#include "model/case_io.h"
#include "model/simulation.h"
#include "post/filters.h"
#include "run_calibration.h"

namespace wt {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

double MedianOf(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// As bench.cc prints its figures: 6 significant digits.
Json Rounded6(double value) { return RoundToSignificant(value, 6); }

// The support parameters a support calibration frees (the twin's, data/calibration/
// twin-rail-accel.toml), and the relative step of each per evaluation: evaluation k (1-based)
// multiplies parameter p by 1 + kParameterSteps[p] k. The steps differ so that no two
// parameters move together, and no set repeats one an earlier run of the process used.
constexpr std::array<const char*, 3> kParameterKeys = {"track.support.pad_stiffness",
                                                       "track.support.pad_damping",
                                                       "track.support.ballast_stiffness[0]"};
constexpr std::array<double, 3> kParameterSteps = {0.0137, -0.0113, 0.0171};

// `base` with evaluation k's parameters (k = 0: the case's own), checked as a calibration's
// typed edits are (ValidateChangedFields).
Case CaseAtStep(const Case& base, int k, const std::string& source) {
  Case c = base;
  SupportParams& s = c.track.support;
  s.pad_stiffness *= 1.0 + kParameterSteps[0] * k;
  s.pad_damping *= 1.0 + kParameterSteps[1] * k;
  if (!s.ballast_stiffness.empty()) s.ballast_stiffness[0] *= 1.0 + kParameterSteps[2] * k;
  ValidateChangedFields(c, {kParameterKeys.begin(), kParameterKeys.end()}, source);
  return c;
}

// One evaluation of the problem's model: its setup (assembly, modes), the run recording the
// sensors at every step, their anti-alias low-pass and the resampling at the trace's times
// (CalibrationProblem::RunModel and Residuals).
struct SensorEvaluation {
  double setup_s = 0.0, total_s = 0.0;
  std::vector<std::vector<double>> samples;  // per request, at the trace's times
};

SensorEvaluation EvaluateSensors(const Case& base, int k, const std::string& source,
                                 const std::vector<calib::SensorRequest>& requests,
                                 const std::vector<double>& trace_time) {
  SensorEvaluation e;
  const Clock::time_point start = Clock::now();
  const Case c = CaseAtStep(base, k, source);
  Simulation simulation(c);
  simulation.PrepareSolver();
  const Clock::time_point setup_done = Clock::now();
  const calib::SensorSeries series = calib::SensorSeriesFrom(
      simulation.Run(calib::SensorOutputRequest(requests)), requests, c.simulation.time_step);
  for (const std::vector<double>& channel : series.channel)
    e.samples.push_back(ResampleLinear(series.time, channel, trace_time));
  e.setup_s = SecondsBetween(start, setup_done);
  e.total_s = SecondsBetween(start, Clock::now());
  return e;
}

double Rms(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
}

// The sensors of the evaluation in case `c`, with the fallbacks of bench_eval.h noted in *note.
std::vector<calib::SensorRequest> EvalSensors(const Case& c, std::string* note) {
  const double cutoff_hz = 0.4 * kEvalTraceRateHz;
  calib::SensorRequest rail;
  rail.map.output = calib::OutputKind::kRailAccel;
  rail.map.node = kEvalRailNode;
  rail.cutoff_hz = cutoff_hz;
  const int rail_nodes = (c.track.sleepers - 1) * c.track.elements_per_bay + 1;
  if (rail_nodes < kEvalRailNode) {
    rail.map.node = (rail_nodes + 1) / 2;
    *note += "the case has " + std::to_string(rail_nodes) + " rail nodes: rail node " +
             std::to_string(rail.map.node) + " (the middle) instead of " +
             std::to_string(kEvalRailNode) + "; ";
  }
  calib::SensorRequest mass;
  mass.map.output = calib::OutputKind::kMassAccel;
  mass.map.mass = kEvalMass;
  mass.cutoff_hz = cutoff_hz;
  const std::vector<std::string>& names = c.vehicle.names;
  if (std::find(names.begin(), names.end(), kEvalMass) == names.end()) {
    WT_CHECK(!names.empty(), "a vehicle without masses");
    mass.map.mass = names.front();
    *note += std::string("no vehicle mass '") + kEvalMass + "': '" + names.front() + "' instead; ";
  }
  return {rail, mass};
}

// Why the case cannot be evaluated as a calibration would (empty: it can).
std::string WhyNotEvaluable(const Case& c) {
  const double model_rate = 1.0 / c.simulation.time_step;
  if (0.4 * kEvalTraceRateHz >= 0.5 * model_rate)
    return "the anti-alias cut-off " + FormatShortest(0.4 * kEvalTraceRateHz) +
           " Hz lies above the model's Nyquist frequency (time step " +
           FormatShortest(c.simulation.time_step) + " s): no evaluation measured";
  if (c.simulation.duration * kEvalTraceRateHz < 2.0)
    return "the run is shorter than two trace samples: no evaluation measured";
  return "";
}

}  // namespace

const std::vector<std::string>& DefaultEvalSettings() {
  static const std::vector<std::string> settings = {"integration.solver=modal",
                                                    "integration.modal_basis_reuse=true",
                                                    "integration.max_step_factor=16"};
  return settings;
}

std::vector<std::string> EvalSettings(const std::vector<std::string>& eval_set) {
  auto key_of = [](const std::string& s) {
    const std::string key = s.substr(0, s.find('='));
    const size_t first = key.find_first_not_of(" \t"), last = key.find_last_not_of(" \t");
    return first == std::string::npos ? std::string() : key.substr(first, last - first + 1);
  };
  std::vector<std::string> settings = DefaultEvalSettings();
  for (const std::string& s : eval_set) {
    auto same_key = [&](const std::string& t) { return key_of(t) == key_of(s); };
    const auto it = std::find_if(settings.begin(), settings.end(), same_key);
    if (it != settings.end())
      *it = s;
    else
      settings.push_back(s);
  }
  return settings;
}

bool EvalBenchOptions::IsValid(std::string* why) const {
  for (const std::string& s : eval_settings) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      if (why) *why = "'" + s + "': expected KEY=VALUE";
      return false;
    }
  }
  return true;
}

EvalFigures MeasureEvaluations(const EvalBenchOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("--eval-set", "", why);
  EvalFigures f;
  std::vector<std::string> eval_overrides = options.overrides;
  eval_overrides.insert(eval_overrides.end(), options.eval_settings.begin(),
                        options.eval_settings.end());
  const Case eval_case = LoadCase(options.case_file, eval_overrides);
  Case direct_case = LoadCase(options.case_file, options.overrides);
  direct_case.integration.solver = SolverKind::kDirect;
  f.note = WhyNotEvaluable(eval_case);
  if (f.note.empty()) f.note = WhyNotEvaluable(direct_case);
  if (!f.note.empty()) return f;
  const std::vector<calib::SensorRequest> requests = EvalSensors(eval_case, &f.note);
  for (const calib::SensorRequest& r : requests)
    f.channels.push_back(calib::SensorChannelId(r.map));
  // The trace's sample times over the window (offset 0).
  std::vector<double> trace_time;
  const auto samples = static_cast<long>(eval_case.simulation.duration * kEvalTraceRateHz) + 1;
  for (long i = 0; i < samples; ++i)
    trace_time.push_back(static_cast<double>(i) / kEvalTraceRateHz);

  if (options.log) std::cerr << "bench: a calibration's evaluations (" << kEvalRepeats << ")...\n";
  EvaluateSensors(eval_case, 0, options.case_file, requests, trace_time);  // first, untimed
  std::vector<double> totals, setups;
  SensorEvaluation last;
  for (int k = 1; k <= kEvalRepeats; ++k) {
    last = EvaluateSensors(eval_case, k, options.case_file, requests, trace_time);
    totals.push_back(last.total_s);
    setups.push_back(last.setup_s);
  }
  f.eval_s = MedianOf(totals);
  f.setup_s = MedianOf(setups);

  if (options.log) std::cerr << "bench: the last evaluation with the direct solver...\n";
  const SensorEvaluation direct =
      EvaluateSensors(direct_case, kEvalRepeats, options.case_file, requests, trace_time);
  for (size_t k = 0; k < requests.size(); ++k) {
    std::vector<double> difference(trace_time.size());
    for (size_t i = 0; i < trace_time.size(); ++i)
      difference[i] = last.samples[k][i] - direct.samples[k][i];
    const double reference = Rms(direct.samples[k]);
    f.rel_rms.push_back(reference > 0 ? Rms(difference) / reference : Rms(difference));
    f.max_rel_rms = std::max(f.max_rel_rms, f.rel_rms.back());
  }
  f.measured = true;
  return f;
}

void AddEvalJson(const EvalBenchOptions& options, const EvalFigures& f, double direct_s,
                 Json* json) {
  Json& j = *json;
  j["eval_settings"] = options.eval_settings;
  j["eval_s"] = f.measured ? Rounded6(f.eval_s) : Json();
  j["eval_setup_s"] = f.measured ? Rounded6(f.setup_s) : Json();
  j["eval_ratio"] = f.measured ? Rounded6(direct_s / f.eval_s) : Json();
  j["eval_max_rel_rms"] = f.measured ? Rounded6(f.max_rel_rms) : Json();
  Json per_channel = Json::object();
  for (size_t k = 0; k < f.rel_rms.size(); ++k) per_channel[f.channels[k]] = Rounded6(f.rel_rms[k]);
  j["eval_rel_rms"] = f.measured ? per_channel : Json();
  if (!f.note.empty()) {
    std::string note = f.note;
    while (!note.empty() && (note.back() == ' ' || note.back() == ';')) note.pop_back();
    j["eval_note"] = note;
  }
}

namespace {

// Drops what is written to std::cerr while it lives (calibrate's progress lines under --quiet).
class SilencedStderr {
 public:
  explicit SilencedStderr(bool silence) : saved_(silence ? std::cerr.rdbuf(&sink_) : nullptr) {}
  ~SilencedStderr() {
    if (saved_) std::cerr.rdbuf(saved_);
  }
  SilencedStderr(const SilencedStderr&) = delete;
  SilencedStderr& operator=(const SilencedStderr&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return traits_type::not_eof(c); }
  };
  NullBuffer sink_;
  std::streambuf* saved_;
};

}  // namespace

CalibrationFigures MeasureCalibration(const std::string& spec_file, bool quiet) {
  CalibrationFigures f;
  f.spec = spec_file;
  const Clock::time_point start = Clock::now();
  // calibrate's path (cli/calibrate.cc, RunCalibrateCommand) without its output folder.
  const calib::CalibrationSpec spec = calib::LoadCalibrationSpec(spec_file);
  const calib::CalibrationProblem problem(spec);
  calib::CalibrationRun run;
  {
    const SilencedStderr silenced(quiet);
    run = calib::RunCalibration(problem);
  }
  f.wall_s = SecondsBetween(start, Clock::now());
  f.evaluations = static_cast<long>(problem.evaluations().size());
  f.success = run.Successful();
  for (const calib::ParameterEstimate& e : run.analysis.parameters)
    f.values.emplace_back(e.name, e.value);
  f.s2 = run.analysis.s2;
  return f;
}

Json CalibrationJson(const CalibrationFigures& f) {
  Json values = Json::object();
  for (const auto& [name, value] : f.values) values[name] = value;
  return Json{{"spec", f.spec},
              {"wall_s", Rounded6(f.wall_s)},
              {"evaluations", static_cast<int64_t>(f.evaluations)},
              {"per_evaluation_s", f.evaluations > 0 ? Rounded6(f.wall_s / f.evaluations) : Json()},
              {"success", f.success},
              {"values", std::move(values)},
              {"s2", std::isfinite(f.s2) ? Json(f.s2) : Json()}};
}

}  // namespace wt
