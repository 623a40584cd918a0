#include "cli/calibrate.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "base/errors.h"
#include "base/interrupt.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "run_calibration.h"

namespace wt::calib {
namespace fs = std::filesystem;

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

}  // namespace wt::calib
