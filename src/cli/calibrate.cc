#include "cli/calibrate.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "base/json.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "run_calibration.h"
#include "study/executor.h"

namespace wt::calib {
namespace fs = std::filesystem;

namespace {

constexpr int kExitNotConverged = 4;
constexpr int kExitFitDoesNotDescribeData = 5;

// A cost or condition number for the file: a non-finite value would be null.
double FiniteOr(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

Json FiniteArray(const std::vector<double>& values) {
  Json array = Json::array();
  for (double x : values) array.push_back(FiniteOr(x, 0.0));
  return array;
}

// Each estimate with its bounds, standard error and prior.
Json ParametersJson(const CalibrationProblem& problem, const FitAnalysis& a) {
  Json parameters = Json::array();
  for (const ParameterEstimate& e : a.parameters) {
    Json p = {{"name", e.name},
              {"scale", e.log ? "log" : "linear"},
              {"initial", e.initial},
              {"lower", e.lower},
              {"upper", e.upper},
              {"value", e.value},
              {"well_determined", e.well_determined},
              {"at_bound", e.at_bound},
              {"allow_at_bound", e.allowed_at_bound},
              {"sensitivity", e.sensitivity}};
    if (std::isfinite(e.standard_error)) {
      p["standard_error"] = e.standard_error;
      p["relative_error"] = e.relative_error;
    }
    for (const FreeParameter& f : problem.spec().parameters) {
      if (f.key == e.name && f.prior_mean)
        p["prior"] = {{"mean", *f.prior_mean}, {"sd", *f.prior_sd}};
    }
    parameters.push_back(std::move(p));
  }
  return parameters;
}

// The correlation matrix and the figures of the Jacobian at the fit, into `t`.
void AddJacobianFigures(const FitAnalysis& a, Json* t) {
  Json correlation = Json::array();
  for (int i = 0; i < a.correlation.rows(); ++i) {
    Json row = Json::array();
    for (int j = 0; j < a.correlation.cols(); ++j) row.push_back(a.correlation(i, j));
    correlation.push_back(std::move(row));
  }
  (*t)["correlation"] = std::move(correlation);
  (*t)["condition_number"] = FiniteOr(a.condition_number, 1e300);
  (*t)["s2"] = a.s2;
  if (std::isfinite(a.residual_lag1_autocorrelation))
    (*t)["residual_lag1_autocorrelation"] = a.residual_lag1_autocorrelation;
}

// The chi-squared test of s^2 against the stated noise.
Json NoiseTestJson(const NoiseTest& t) {
  if (!t.applied) return Json{{"applied", false}, {"reason", t.not_applied}};
  return Json{{"applied", true},
              {"s2", t.s2},
              {"degrees_of_freedom", t.degrees_of_freedom},
              {"significance", t.significance},
              {"band", Json::array({t.lower, t.upper})},
              {"verdict", t.above   ? "above"
                          : t.below ? "below"
                                    : "inside"}};
}

// What a start did before its fit: the aligned offsets, and the cost of each stage.
void AddStartLog(const StartLog& log, Json* start) {
  if (!log.alignment.empty() || !log.alignment_error.empty()) {
    Json aligned = Json::array();
    for (const OffsetAlignment& a : log.alignment)
      aligned.push_back(Json{{"name", a.name},
                             {"from_s", a.from},
                             {"offset_s", a.offset},
                             {"envelope_correlation", FiniteOr(a.correlation, -2.0)}});
    (*start)["alignment"] = std::move(aligned);
    if (!log.alignment_error.empty()) (*start)["alignment_error"] = log.alignment_error;
  }
  if (log.polish) (*start)["polish"] = true;
  Json stages = Json::array();
  for (const StageSummary& st : log.stages)
    stages.push_back(Json{{"band_hz", st.band_hz},
                          {"cost", FiniteOr(st.cost, -1.0)},
                          {"evaluations", static_cast<int64_t>(st.evaluations)},
                          {"termination", st.termination}});
  (*start)["stages"] = std::move(stages);
}

// The starts (each with its initial point) and the spread of those that reached the best.
void AddStarts(const CalibrationProblem& problem, const CalibrationRun& run, Json* t) {
  auto physical = [&](const std::vector<double>& u) {
    Json values = Json::object();
    for (int j = 0; j < problem.num_parameters() && j < static_cast<int>(u.size()); ++j)
      values[problem.parameters()[j].name] = problem.ToPhysical(j, u[j]);
    return values;
  };
  Json starts = Json::array();
  for (size_t k = 0; k < run.starts.size(); ++k) {
    const SolverOutcome& s = run.starts[k];
    Json start{
        {"cost", FiniteOr(s.cost, -1.0)}, {"termination", s.termination},
        {"iterations", s.iterations},     {"evaluations", static_cast<int64_t>(s.evaluations)},
        {"initial", physical(s.start)},   {"value", physical(s.u)}};
    if (k < run.start_logs.size()) AddStartLog(run.start_logs[k], &start);
    starts.push_back(std::move(start));
  }
  (*t)["starts"] = std::move(starts);
  (*t)["starts_skipped"] = run.starts_skipped;
  (*t)["best_start"] = run.best_start + 1;  // 1-based, as in the progress lines
  const StartSpread& spread = run.spread;
  if (spread.starts.empty()) return;
  Json members = Json::array(), ranges = Json::object();
  for (int k : spread.starts) members.push_back(k + 1);
  for (int j = 0; j < problem.num_parameters(); ++j)
    ranges[problem.parameters()[j].name] = Json::array({spread.min[j], spread.max[j]});
  (*t)["start_spread"] = Json{{"cost_tolerance", spread.cost_tolerance},
                              {"starts", std::move(members)},
                              {"cost", Json::array({spread.cost_min, spread.cost_max})},
                              {"parameters", std::move(ranges)}};
}

// A spec that frees only gaps: the screening and the hanging sleeper (core/hanging_sleeper.h).
void AddHangingSleeper(const CalibrationProblem& problem, const CalibrationRun& run, Json* t) {
  if (run.gap_screening.empty()) return;
  const GapScreening& s = run.gap_screening[0];
  Json candidates = Json::array();
  for (size_t c = 0; c < s.candidates.size(); ++c) {
    Json grid = Json::array(), cost = Json::array();
    for (int k = 0; k < kGapScreeningPoints; ++k) {
      grid.push_back(s.grid[c * kGapScreeningPoints + k]);
      cost.push_back(FiniteOr(s.cost[c * kGapScreeningPoints + k], -1.0));
    }
    candidates.push_back(Json{{"name", problem.parameters()[s.candidates[c]].name},
                              {"gap_m", std::move(grid)},
                              {"cost", std::move(cost)}});
  }
  (*t)["gap_screening"] = std::move(candidates);
  const HangingSleeper h = DescribeHangingSleeper(problem, run.analysis);
  if (!h.found) return;
  Json hanging{{"parameter", run.analysis.parameters[h.parameter].name},
               {"sleepers", h.sleepers},
               {"gap_m", h.gap},
               {"others_max_gap_m", h.others_max},
               {"never_closes", h.never_closes},
               {"resolution_m", h.resolution},
               {"summary", h.line}};
  if (std::isfinite(h.standard_error)) hanging["standard_error_m"] = h.standard_error;
  if (std::isfinite(h.noise_standard_error))
    hanging["noise_standard_error_m"] = h.noise_standard_error;
  (*t)["hanging_sleeper"] = std::move(hanging);
}

// The model's value of `target` in the summary at the fit (NaN when it has none).
double FittedValue(const Target& target, const RunSummary& s) {
  switch (target.kind) {
    case TargetKind::kMaxAccelG:
      for (const MassPeak& m : s.accelerations)
        if (m.name == target.mass) return m.max_abs_accel / 9.81;
      return NAN;
    case TargetKind::kImpactTime:
      return target.index < static_cast<int>(s.impacts.size()) ? s.impacts[target.index].time_s
                                                               : NAN;
    case TargetKind::kPeakForce:
      return s.peak_force;
    case TargetKind::kContactLossDuration:
      return target.index < static_cast<int>(s.contact_loss.size())
                 ? s.contact_loss[target.index].end_s - s.contact_loss[target.index].start_s
                 : 0.0;
  }
  return NAN;
}

// Each target with the model's value at the fit.
Json TargetsJson(const CalibrationProblem& problem, const RunSummary& s) {
  Json targets = Json::array();
  const std::vector<std::string> kinds = {"max_accel_g", "impact_time", "peak_force",
                                          "contact_loss_duration"};
  for (const Target& target : problem.spec().targets) {
    const double fitted = FittedValue(target, s);
    Json entry = {
        {"kind", kinds[static_cast<int>(target.kind)]}, {"value", target.value}, {"sd", target.sd}};
    if (!target.mass.empty()) entry["mass"] = target.mass;
    if (target.kind == TargetKind::kImpactTime || target.kind == TargetKind::kContactLossDuration)
      entry["index"] = target.index;
    if (std::isfinite(fitted)) entry["fitted"] = fitted;
    targets.push_back(std::move(entry));
  }
  return targets;
}

// calibration.json: the outcome, the estimates, the analysis of the fit and the targets.
Json ResultJson(const CalibrationProblem& problem, const CalibrationRun& run) {
  const FitAnalysis& a = run.analysis;
  Json t = Json::object();
  t["name"] = problem.spec().name;
  t["method"] = MethodName(problem.spec().optimizer.method);
  t["termination"] = run.best.termination;
  t["success"] = run.Successful();
  t["converged"] = run.best.success && run.analysis.converged;
  t["describes_data"] = run.analysis.DescribesData();
  t["noise_test"] = NoiseTestJson(run.analysis.noise);
  t["cost"] = FiniteOr(run.best.cost, -1.0);
  t["residuals"] = problem.num_residuals();
  t["iterations"] = run.best.iterations;
  t["wall_time_s"] = run.wall_s;
  t["evaluations"] = static_cast<int64_t>(problem.evaluations().size());
  t["failures"] = static_cast<int64_t>(problem.failures());
  t["simulations"] = static_cast<int64_t>(problem.simulations());
  t["failed_simulations"] = static_cast<int64_t>(problem.failed_simulations());
  t["cost_history"] = FiniteArray(run.best.cost_history);
  t["parameters"] = ParametersJson(problem, a);
  if (a.jacobian_ok) AddJacobianFigures(a, &t);
  t["warnings"] = a.warnings;
  AddStarts(problem, run, &t);
  AddHangingSleeper(problem, run, &t);
  if (!run.best.u.empty()) {
    Json frfs = Json::array();
    for (const FittedFrf& f : problem.FittedFrfs(run.best.u))
      frfs.push_back({{"name", f.name},
                      {"id", f.id},
                      {"unit", f.unit},
                      {"excite", f.excite},
                      {"respond", f.respond},
                      {"file", "fitted_" + f.name + ".csv"}});
    if (!frfs.empty()) t["frfs"] = std::move(frfs);
    Json decay_rates = Json::array();
    for (const FittedDecayRate& d : problem.FittedDecayRates(run.best.u))
      decay_rates.push_back(
          {{"name", d.name}, {"excite", d.excite}, {"file", "fitted_" + d.name + ".csv"}});
    if (!decay_rates.empty()) t["decay_rates"] = std::move(decay_rates);
  }
  if (!problem.spec().targets.empty() && !run.best.u.empty()) {
    const RunSummary s = problem.SummaryAt(run.best.u);
    t["fitted_summary"] = Json(SummaryJson(problem.CaseAt(run.best.u), s));
    t["targets"] = TargetsJson(problem, s);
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
      AppendSignificant(&text, x, kCsvDigits);
    }
    text += ",";
    if (std::isfinite(r.cost)) AppendSignificant(&text, r.cost, kCsvDigits);
    text += ',';
    text += CsvSafeField(r.status);
    text += ',';
    AppendSignificant(&text, r.wall_s, kCsvDigits);
    text += "\n";
  }
  WriteText(path, text);
}

// fitted_frf<k>.csv: the measured and fitted magnitude (the measured quantity's unit) and phase
// (deg) of one [[frf]] at its fitted frequencies.
void WriteFittedFrf(const fs::path& folder, const FittedFrf& f) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  std::vector<Channel> channels = {{"measured.magnitude", f.unit, {}},
                                   {"measured.phase", "deg", {}},
                                   {"fitted.magnitude", f.unit, {}},
                                   {"fitted.phase", "deg", {}}};
  for (size_t k = 0; k < f.frequency_hz.size(); ++k) {
    channels[0].values.push_back(std::abs(f.measured[k]));
    channels[1].values.push_back(std::arg(f.measured[k]) * kDegPerRad);
    channels[2].values.push_back(std::abs(f.fitted[k]));
    channels[3].values.push_back(std::arg(f.fitted[k]) * kDegPerRad);
  }
  WriteCsv(folder / ("fitted_" + f.name + ".csv"), f.frequency_hz, channels, "frequency [Hz]");
}

void WriteCalibrationFolder(const fs::path& folder, const CalibrationSpec& spec,
                            const CalibrationProblem& problem, const CalibrationRun& run) {
  // Keys sorted at every level (nlohmann::json's std::map), as calibration.json always had them.
  WriteText(folder / "calibration.json", ToJson(nlohmann::json(ResultJson(problem, run))));
  WriteEvaluations(folder / "evaluations.csv", problem);
  if (run.best.u.empty()) return;
  for (const FittedChannel& f : problem.FittedTraces(run.best.u)) {
    std::vector<Channel> channels = {{"measured", f.unit, f.measured},
                                     {"simulated", f.unit, f.simulated},
                                     {"residual", "sd", f.residual}};
    WriteCsv(folder / ("fitted_" + f.column + ".csv"), f.time, channels);
  }
  for (const FittedFrf& f : problem.FittedFrfs(run.best.u)) WriteFittedFrf(folder, f);
  for (const FittedDecayRate& d : problem.FittedDecayRates(run.best.u))
    WriteCsv(folder / ("fitted_" + d.name + ".csv"), d.centre_hz,
             std::vector<Channel>{{"measured", "dB/m", d.measured}, {"fitted", "dB/m", d.fitted}},
             "band_centre [Hz]");
  WriteText(folder / "case.fitted.toml", CaseToToml(problem.CaseAt(run.best.u)));
  std::ostringstream seeded;
  seeded << "# The spec " << spec.source
         << " with every initial value at this fit: calibrate it again to restart from here.\n"
         << CalibrationSpecSchema().Encode(problem.SpecAt(run.best.u)) << "\n";
  WriteText(folder / "spec.fitted.toml", seeded.str());
}

std::string ReportLines(const CalibrationSpec& spec, const CalibrationProblem& problem,
                        const CalibrationRun& run, const std::string& folder) {
  std::ostringstream report;
  report << "calibration " << spec.name << ": " << run.best.termination << ", cost "
         << run.best.cost << ", " << problem.evaluations().size() << " evaluations, "
         << problem.simulations() << " simulations (" << problem.failed_simulations()
         << " failed), " << run.wall_s << " s\n";
  for (const ParameterEstimate& e : run.analysis.parameters)
    report << "  " << e.name << " = " << e.value << " +- " << e.standard_error
           << (e.well_determined ? "" : "  (poorly determined)") << "\n";
  if (!run.gap_screening.empty()) {
    const HangingSleeper h = DescribeHangingSleeper(problem, run.analysis);
    if (h.found) report << "  " << h.line << "\n";
  }
  for (const std::string& w : run.analysis.warnings) report << "  warning: " << w << "\n";
  if (!folder.empty())
    report << "results: " << folder
           << "/ (calibration.json, evaluations.csv, fitted_*.csv, case.fitted.toml, "
              "spec.fitted.toml)\n";
  return report.str();
}

}  // namespace

CalibrationOutcome Calibrate(const CalibrateOptions& options) {
  CalibrationSpec spec =
      options.spec_tree
          ? CalibrationSpecFromToml(*options.spec_tree, options.spec_file, "", options.overrides)
          : LoadCalibrationSpec(options.spec_file, options.overrides);
  const fs::path out = options.out.empty() ? fs::path("runs") / spec.name : fs::path(options.out);
  CalibrationProblem problem(spec);
  // Under mpirun every rank builds the same problem; independent starts (StartsRunApart) or
  // else the Jacobian's model columns (core/problem.h, SetColumnExecutor) go over the ranks,
  // one or the other (one executor at a time). The other ranks serve them, print and write
  // nothing, and exit 0 (MpiSession::RunRank reports their errors).
  std::unique_ptr<Executor> executor;
  const bool starts_apart = StartsRunApart(spec.optimizer);
  if (ExecutorIsDistributed()) {
    TaskHandler handler = [&problem](const std::string& request) {
      return problem.ColumnTask(request);
    };
    if (starts_apart)
      handler = [&spec](const std::string& request) { return StartTask(spec, request); };
    executor = MakeExecutor(std::move(handler), problem.threads());
    if (!executor->coordinator()) {
      executor->Serve();
      return CalibrationOutcome{};
    }
    if (!starts_apart) problem.SetColumnExecutor(executor.get());
    std::cerr << "calibrate: the " << (starts_apart ? "starts" : "Jacobian's model columns")
              << " over " << executor->processes() << " processes (" << executor->workers()
              << " workers)\n";
  }
  std::optional<StagedDirectory> staged;
  if (options.write_folder)
    staged.emplace(out, StagingOptions{options.overwrite, options.force_delete, "calibrate"});
  std::cerr << "calibrate: " << problem.num_parameters() << " parameters, "
            << problem.num_residuals() << " residuals, method "
            << MethodName(problem.spec().optimizer.method) << "\n";
  const CalibrationRun run = RunCalibration(problem, starts_apart ? executor.get() : nullptr);
  CalibrationOutcome outcome;
  if (staged) {
    WriteCalibrationFolder(staged->path(), spec, problem, run);
    staged->Commit();
    outcome.folder = staged->target().string();
  }
  outcome.result = nlohmann::json(ResultJson(problem, run));
  for (const ParameterInfo& p : problem.parameters()) outcome.parameter_names.push_back(p.name);
  for (const EvaluationRecord& r : problem.evaluations()) {
    outcome.evaluation_values.push_back(r.physical);
    outcome.evaluation_cost.push_back(std::isfinite(r.cost) ? r.cost : NAN);
    outcome.evaluation_wall_s.push_back(r.wall_s);
    outcome.evaluation_purpose.push_back(r.purpose);
    outcome.evaluation_status.push_back(r.status);
  }
  outcome.report = ReportLines(spec, problem, run, outcome.folder);
  // docs/user-guide.md, "Exit codes": 4 not converged, 5 converged but the fit does not
  // describe the data (s^2 above the noise band, a parameter on a bound).
  if (InterruptRequested())
    outcome.exit_code = 130;
  else if (!(run.best.success && run.analysis.converged))
    outcome.exit_code = kExitNotConverged;
  else
    outcome.exit_code = run.analysis.DescribesData() ? 0 : kExitFitDoesNotDescribeData;
  return outcome;
}

int RunCalibrateCommand(const CalibrateOptions& options) {
  const CalibrationOutcome outcome = Calibrate(options);
  std::cout << outcome.report;
  return outcome.exit_code;
}

}  // namespace wt::calib
