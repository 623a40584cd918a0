#include "calibrate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "ceres/ceres_solver.h"
#include "core/sensors.h"
#include "io/case_io.h"
#include "io/errors.h"
#include "io/interrupt.h"
#include "io/run_output.h"
#include "nlopt/nlopt_solver.h"
#include "post/filters.h"

namespace wt::calib {
namespace fs = std::filesystem;

std::string MethodName(Method method) { return NloptMethodName(method); }

namespace {

bool IsCeres(Method m) {
  return m == Method::kCeresLevenbergMarquardt || m == Method::kCeresDogleg;
}
bool IsGlobal(Method m) {
  return m == Method::kDirectL || m == Method::kCrs2 || m == Method::kIsres || m == Method::kMlsl;
}

// Latin-hypercube starts in optimiser coordinates; the first is the initial point.
std::vector<std::vector<double>> DesignStarts(const CalibrationProblem& problem, int starts,
                                              unsigned seed) {
  std::vector<std::vector<double>> design{problem.InitialPoint()};
  const int n = problem.num_parameters(), extra = starts - 1;
  if (extra <= 0) return design;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<double>> columns(n);
  for (int j = 0; j < n; ++j) {
    std::vector<int> strata(extra);
    for (int k = 0; k < extra; ++k) strata[k] = k;
    std::shuffle(strata.begin(), strata.end(), random);
    const ParameterInfo& p = problem.parameters()[j];
    for (int k = 0; k < extra; ++k)
      columns[j].push_back(p.lower + (strata[k] + uniform(random)) / extra * (p.upper - p.lower));
  }
  for (int k = 0; k < extra; ++k) {
    std::vector<double> u(n);
    for (int j = 0; j < n; ++j) u[j] = columns[j][k];
    design.push_back(u);
  }
  return design;
}

}  // namespace

CalibrationRun RunCalibration(const CalibrationProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  const OptimizerSettings& settings = problem.spec().optimizer;
  CalibrationRun run;
  const int starts = IsGlobal(settings.method) ? 1 : settings.starts;
  for (const std::vector<double>& u0 : DesignStarts(problem, starts, settings.seed)) {
    if (InterruptRequested()) break;
    SolverOutcome outcome = IsCeres(settings.method) ? SolveWithCeres(problem, u0, settings)
                                                     : SolveWithNlopt(problem, u0, settings);
    std::cerr << "calibrate: start " << run.starts.size() + 1 << "/" << starts << ": cost "
              << outcome.cost << " (" << outcome.termination << ")\n";
    if (run.starts.empty() || (std::isfinite(outcome.cost) && !(outcome.cost >= run.best.cost)))
      run.best = outcome;
    run.starts.push_back(std::move(outcome));
  }
  if (!run.best.u.empty()) run.analysis = AnalyzeFit(problem, run.best.u);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

namespace {

toml::array ToArray(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(std::isfinite(x) ? x : 0.0);
  return a;
}

toml::table ResultTable(const CalibrationProblem& problem, const CalibrationRun& run) {
  const FitAnalysis& a = run.analysis;
  toml::table t;
  t.insert("name", problem.spec().name);
  t.insert("method", MethodName(problem.spec().optimizer.method));
  t.insert("termination", run.best.termination);
  t.insert("success", run.best.success && run.analysis.converged);
  t.insert("converged", run.analysis.converged);
  t.insert("cost", std::isfinite(run.best.cost) ? run.best.cost : -1.0);
  t.insert("residuals", problem.num_residuals());
  t.insert("iterations", run.best.iterations);
  t.insert("wall_time_s", run.wall_s);
  const auto evaluations = problem.evaluations();
  t.insert("evaluations", static_cast<int64_t>(evaluations.size()));
  t.insert("failures", static_cast<int64_t>(problem.failures()));
  t.insert("cost_history", ToArray(run.best.cost_history));
  toml::array parameters;
  for (const ParameterEstimate& e : a.parameters) {
    toml::table p{{"name", e.name},
                  {"scale", e.log ? "log" : "linear"},
                  {"initial", e.initial},
                  {"lower", e.lower},
                  {"upper", e.upper},
                  {"value", e.value},
                  {"well_determined", e.well_determined},
                  {"at_bound", e.at_bound},
                  {"sensitivity", e.sensitivity}};
    if (std::isfinite(e.standard_error)) {
      p.insert("standard_error", e.standard_error);
      p.insert("relative_error", e.relative_error);
    }
    for (const FreeParameter& f : problem.spec().parameters) {
      if (f.key == e.name && f.prior_mean)
        p.insert("prior", toml::table{{"mean", *f.prior_mean}, {"sd", *f.prior_sd}});
    }
    parameters.push_back(p);
  }
  t.insert("parameters", parameters);
  if (a.jacobian_ok) {
    toml::array correlation;
    for (int i = 0; i < a.correlation.rows(); ++i) {
      toml::array row;
      for (int j = 0; j < a.correlation.cols(); ++j) row.push_back(a.correlation(i, j));
      correlation.push_back(row);
    }
    t.insert("correlation", correlation);
    t.insert("condition_number", std::isfinite(a.condition_number) ? a.condition_number : 1e300);
    t.insert("s2", a.s2);
    if (std::isfinite(a.residual_lag1_autocorrelation))
      t.insert("residual_lag1_autocorrelation", a.residual_lag1_autocorrelation);
  }
  toml::array warnings;
  for (const std::string& w : a.warnings) warnings.push_back(w);
  t.insert("warnings", warnings);
  toml::array starts;
  for (const SolverOutcome& s : run.starts)
    starts.push_back(toml::table{{"cost", std::isfinite(s.cost) ? s.cost : -1.0},
                                 {"termination", s.termination},
                                 {"iterations", s.iterations}});
  t.insert("starts", starts);
  // Targets at the fit.
  if (!problem.spec().targets.empty() && !run.best.u.empty()) {
    const RunSummary s = problem.SummaryAt(run.best.u);
    t.insert("fitted_summary", SummaryTable(problem.CaseAt(run.best.u), s));
    // Each target with the model's value at the fit.
    toml::array targets;
    const std::vector<std::string> kinds = {"max_accel_g", "impact_time", "peak_force",
                                            "contact_loss_duration"};
    for (const Target& target : problem.spec().targets) {
      double fitted = NAN;
      switch (target.kind) {
        case TargetKind::kMaxAccelG:
          for (const MassPeak& m : s.accelerations)
            if (m.name == target.mass) fitted = m.max_abs_accel / 9.81;
          break;
        case TargetKind::kImpactTime:
          if (target.index < static_cast<int>(s.impacts.size()))
            fitted = s.impacts[target.index].time_s;
          break;
        case TargetKind::kPeakForce:
          fitted = s.peak_force;
          break;
        case TargetKind::kContactLossDuration:
          fitted = target.index < static_cast<int>(s.contact_loss.size())
                       ? s.contact_loss[target.index].end_s - s.contact_loss[target.index].start_s
                       : 0.0;
          break;
      }
      toml::table entry{{"kind", kinds[static_cast<int>(target.kind)]},
                        {"value", target.value},
                        {"sd", target.sd}};
      if (!target.mass.empty()) entry.insert("mass", target.mass);
      if (target.kind == TargetKind::kImpactTime || target.kind == TargetKind::kContactLossDuration)
        entry.insert("index", target.index);
      if (std::isfinite(fitted)) entry.insert("fitted", fitted);
      targets.push_back(entry);
    }
    t.insert("targets", targets);
  }
  return t;
}

void WriteEvaluations(const fs::path& path, const CalibrationProblem& problem) {
  std::string text = "index,purpose";
  for (const ParameterInfo& p : problem.parameters()) text += "," + p.name;
  text += ",cost,status,wall_time_s\n";
  for (const EvaluationRecord& r : problem.evaluations()) {
    text += std::to_string(r.index) + "," + r.purpose;
    for (double x : r.physical) {
      text += ",";
      AppendNumber(&text, x);
    }
    text += ",";
    if (std::isfinite(r.cost)) AppendNumber(&text, r.cost);
    std::string status = r.status;
    for (char& c : status)
      if (c == ',' || c == '\n' || c == '"') c = ';';
    text += "," + status + ",";
    AppendNumber(&text, r.wall_s);
    text += "\n";
  }
  WriteText(path, text);
}

}  // namespace

int RunCalibrateCommand(const CalibrateOptions& options) {
  CalibrationSpec spec = LoadCalibrationSpec(options.spec_file, options.overrides);
  const fs::path out = options.out.empty() ? fs::path("runs") / spec.name : fs::path(options.out);
  CalibrationProblem problem(spec);
  StagedDirectory staged(out, options.overwrite);
  std::cerr << "calibrate: " << problem.num_parameters() << " parameters, "
            << problem.num_residuals() << " residuals, method "
            << MethodName(problem.spec().optimizer.method) << "\n";
  const CalibrationRun run = RunCalibration(problem);
  WriteText(staged.path() / "calibration.json", ToJson(ResultTable(problem, run)));
  WriteEvaluations(staged.path() / "evaluations.csv", problem);
  if (!run.best.u.empty()) {
    for (const FittedChannel& f : problem.FittedTraces(run.best.u)) {
      std::vector<Channel> channels = {{"measured", f.unit, f.measured},
                                       {"simulated", f.unit, f.simulated},
                                       {"residual", "sd", f.residual}};
      WriteCsv(staged.path() / ("fitted_" + f.column + ".csv"), f.time, channels);
    }
    WriteText(staged.path() / "case.fitted.toml", CaseToToml(problem.CaseAt(run.best.u)));
  }
  staged.Commit();
  std::ostringstream report;
  report << "calibration " << spec.name << ": " << run.best.termination << ", cost "
         << run.best.cost << ", " << problem.evaluations().size() << " simulations ("
         << problem.failures() << " failed), " << run.wall_s << " s\n";
  for (const ParameterEstimate& e : run.analysis.parameters)
    report << "  " << e.name << " = " << e.value << " +- " << e.standard_error
           << (e.well_determined ? "" : "  (poorly determined)") << "\n";
  for (const std::string& w : run.analysis.warnings) report << "  warning: " << w << "\n";
  report << "results: " << staged.target().string()
         << "/ (calibration.json, evaluations.csv, fitted_*.csv, case.fitted.toml)\n";
  std::cout << report.str();
  if (InterruptRequested()) return 130;
  return run.best.success && run.analysis.converged ? 0 : 4;
}

namespace {

// NAME=OUTPUT[:LOCATION]: rail_accel:node=71, rail_accel:x=3.8, sleeper_displacement:sleeper=8,
// mass_accel:contact_mass, contact_force.
ChannelMap ParseChannel(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--channel", text, "expected NAME=OUTPUT[:LOCATION]");
  ChannelMap m;
  m.column = text.substr(0, eq);
  std::string rest = text.substr(eq + 1), location;
  if (const size_t colon = rest.find(':'); colon != std::string::npos) {
    location = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  const std::vector<std::pair<std::string, OutputKind>> kinds = {
      {"rail_accel", OutputKind::kRailAccel},
      {"rail_displacement", OutputKind::kRailDisplacement},
      {"sleeper_displacement", OutputKind::kSleeperDisplacement},
      {"mass_accel", OutputKind::kMassAccel},
      {"mass_displacement", OutputKind::kMassDisplacement},
      {"contact_force", OutputKind::kContactForce}};
  bool found = false;
  for (const auto& [name, kind] : kinds)
    if (name == rest) {
      m.output = kind;
      found = true;
    }
  if (!found) throw InputError("--channel", text, "unknown output '" + rest + "'");
  auto number = [&](const std::string& prefix) {
    try {
      return std::stod(location.substr(prefix.size()));
    } catch (...) {
      throw InputError("--channel", text, "cannot read the location '" + location + "'");
    }
  };
  if (m.output == OutputKind::kRailAccel || m.output == OutputKind::kRailDisplacement) {
    if (location.rfind("node=", 0) == 0)
      m.node = static_cast<int>(number("node="));
    else if (location.rfind("x=", 0) == 0)
      m.position = number("x=");
    else
      throw InputError("--channel", text, "a rail output needs node=N or x=METRES");
  } else if (m.output == OutputKind::kSleeperDisplacement) {
    if (location.rfind("sleeper=", 0) != 0)
      throw InputError("--channel", text, "a sleeper output needs sleeper=N");
    m.sleeper = static_cast<int>(number("sleeper="));
  } else if (m.output != OutputKind::kContactForce) {
    if (location.empty()) throw InputError("--channel", text, "a mass output needs the mass name");
    m.mass = location;
  }
  return m;
}

}  // namespace

int RunSynthCommand(const SynthOptions& options) {
  const Case c = LoadCase(options.case_file, options.overrides);
  if (options.channels.empty()) throw InputError("--channel", "", "give at least one channel");
  if (!(options.rate_hz > 0) || options.rate_hz >= 0.5 / c.simulation.time_step)
    throw InputError("--rate", std::to_string(options.rate_hz),
                     "must be > 0 and below the model's Nyquist frequency");
  if (options.out.empty()) throw InputError("--out", "", "give the output CSV file");
  if (fs::exists(options.out) && !options.overwrite)
    throw InputError(options.out, "--out", "the file exists; pass --overwrite");
  std::vector<SensorRequest> requests;
  for (const std::string& text : options.channels)
    requests.push_back({ParseChannel(text), 0.4 * options.rate_hz});
  const SensorSeries series = SimulateSensors(c, requests);
  // Measured time t_k = k / rate, where the model time t_k + offset lies in the run.
  std::vector<double> time, shifted;
  for (long k = 0;; ++k) {
    const double t = k / options.rate_hz;
    if (t + options.offset_s > c.simulation.duration) break;
    if (t + options.offset_s < 0) continue;
    time.push_back(t);
    shifted.push_back(t + options.offset_s);
  }
  std::mt19937 random(options.seed);
  std::vector<Channel> channels;
  for (size_t k = 0; k < requests.size(); ++k) {
    std::vector<double> values = ResampleLinear(series.time, series.channel[k], shifted);
    double rms = 0;
    for (double v : values) rms += v * v;
    rms = std::sqrt(rms / values.size());
    const double sd = options.noise + options.noise_fraction * rms;
    std::normal_distribution<double> noise(0.0, sd > 0 ? sd : 1.0);
    if (sd > 0)
      for (double& v : values) v += noise(random);
    channels.push_back({requests[k].map.column, UnitOf(requests[k].map.output), values});
    std::cerr << "synth: " << requests[k].map.column << ": rms " << rms << " "
              << channels.back().unit << ", noise sd " << sd << "\n";
  }
  const fs::path target = fs::absolute(options.out);
  const fs::path partial = target.string() + ".partial";
  WriteCsv(partial, time, channels);
  fs::rename(partial, target);
  std::cout << "synthetic trace: " << target.string() << " (" << time.size() << " rows, "
            << channels.size() << " channels)\n";
  return 0;
}

}  // namespace wt::calib
