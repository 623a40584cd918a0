// The calibration side of `wheeltrack bench` (issue 16): the time of one calibration evaluation
// (a new support-parameter set, its setup and run, the calibration's sensor model) under the
// "evaluation settings", its agreement with the direct solver, and a whole calibration spec run
// as `wheeltrack calibrate` runs it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/json.h"

namespace wt {

// The evaluation settings: the case overrides every timed evaluation runs with (bench's
// --eval-set replaces them). Defined here and nowhere else.
const std::vector<std::string>& DefaultEvalSettings();
// DefaultEvalSettings() with each KEY=VALUE of `eval_set` replacing the setting of its KEY
// (blanks around KEY ignored), or added after them.
std::vector<std::string> EvalSettings(const std::vector<std::string>& eval_set);

// The measured channels of an evaluation: a rail accelerometer at node 71 (the twin's sleeper 8,
// tests/calibration/twin_support.h) and the wheelset's acceleration. A case with fewer rail
// nodes takes its middle node, one without a "wheelset" its first (contact) mass; eval_note
// says so.
inline constexpr int kEvalRailNode = 71;
inline constexpr const char* kEvalMass = "wheelset";
// The trace's sampling rate (Hz): the anti-alias low-pass is at 0.4 x this, as
// calibration/core/problem.cc sets it for a trace sampled at this rate.
inline constexpr double kEvalTraceRateHz = 25600.0;
inline constexpr int kEvalRepeats = 5;  // timed evaluations (median)

struct EvalBenchOptions {
  std::string case_file;
  std::vector<std::string> overrides;      // bench's --set, for every run
  std::vector<std::string> eval_settings;  // DefaultEvalSettings() unless --eval-set
  bool log = true;                         // progress lines on stderr
  bool IsValid(std::string* why) const;    // every setting KEY=VALUE
};

struct EvalFigures {
  bool measured = false;              // false: `note` says why, the figures are not measured
  std::string note;                   // a fallback channel or why nothing was measured
  std::vector<std::string> channels;  // output-layout ids, e.g. "rail_accel:node=71"
  double eval_s = 0.0, setup_s = 0.0;
  std::vector<double> rel_rms;  // per channel: RMS(eval - direct) / RMS(direct)
  double max_rel_rms = 0.0;
};

// A first evaluation at the case's own values (untimed, as a calibration's first), then
// kEvalRepeats timed ones at new support parameters, then the direct solver at the last set.
// Throws InputError for a bad setting or case.
EvalFigures MeasureEvaluations(const EvalBenchOptions& options);
// The eval_* keys of bench's JSON into `json` (null figures with eval_note when not measured).
void AddEvalJson(const EvalBenchOptions& options, const EvalFigures& f, double direct_s,
                 Json* json);

struct CalibrationFigures {
  std::string spec;
  double wall_s = 0.0;  // spec load, problem set-up and RunCalibration, as calibrate does
  long evaluations = 0;
  bool success = false;
  std::vector<std::pair<std::string, double>> values;  // parameter name, fitted value
  double s2 = 0.0;
};

// Runs the spec through calibrate's code path (LoadCalibrationSpec, CalibrationProblem,
// RunCalibration), writing no folder. quiet: calibrate's progress lines are dropped. Throws
// InputError for a bad spec (calibrate's one-line error).
CalibrationFigures MeasureCalibration(const std::string& spec_file, bool quiet);
Json CalibrationJson(const CalibrationFigures& f);

}  // namespace wt
