// The simulator as a residual function r(u) for calibration, with no optimiser in sight.
//
// Optimiser coordinates u: one entry per free parameter, in spec order (u = log x for
// log-scaled ones, u = x otherwise), then, per trace channel in spec order, its time offset
// (s, relative to its initial value) and its gain (-) when they are fitted. Bounds apply to u.
//
// Residual layout (all dimensionless, in units of the standard deviation):
//   1. for each trace channel in spec order, for each of its samples i:
//        (gain * y_model(t_i + offset) - y_i) / noise_sd        (or * weight)
//      where y_model is the model output low-pass filtered at lowpass_hz and resampled
//      linearly at the measured times shifted by the offset. In a band-limited stage of the
//      strategy (band_hz > 0, below the channel's lowpass_hz) both the resampled model and
//      the measured samples are low-passed at band_hz first (the same zero-phase filter);
//   2. for each target: (model value - value) / sd;
//   3. for each free parameter with a prior: (x - prior_mean) / prior_sd;
//   4. for each [[frf]] in spec order, for each of its measured frequencies inside band_hz
//      (ascending), its 1 or 2 rows of core/frf_data.h: (ln|H| - ln|M|) / noise_sd for
//      log_magnitude; Re and Im of (H - M) / (noise_sd |M|) for complex; the log-magnitude
//      row and wrap(arg H - arg M) / phase_noise_deg (in rad) for magnitude_phase; H the exact
//      receptance of the case's linear track (frequency/frequency_response.h), M the measured
//      FRF as a receptance. Weight instead of 1/sd when noise_sd = 0;
//   5. for each [[decay_rate]] in spec order, for each of its bands inside band_hz (ascending):
//      (DR_model - DR_measured) / noise_sd in dB/m (core/decay_data.h; or * weight).
// A spec without traces and targets runs no time simulation: an evaluation is the frequency
// response alone (one complex sparse LU per frequency and excitation point).
#pragma once

#include <toml++/toml.h>

#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "core/decay_data.h"
#include "core/frf_data.h"
#include "core/override_slot.h"
#include "core/spec.h"
#include "io/trace_csv.h"
#include "model/case.h"
#include "model/case_io.h"
#include "model/simulation.h"
#include "study/executor.h"

namespace wt::calib {

struct ParameterInfo {
  enum class Kind { kModel, kOffset, kGain };
  Kind kind = Kind::kModel;
  std::string name;  // case key, or "<column>.offset" / "<column>.gain"
  bool log = false;
  double lower = 0, upper = 0, initial = 0;  // optimiser coordinates
  int channel = -1;                          // for nuisance parameters
  bool allow_at_bound = false;               // the spec's allow_at_bound
  // Offsets: physical = u + origin, origin = the spec's initial offset. Centred coordinates keep
  // Ceres' relative parameter tolerance on the offset's change, not on a trigger delay of
  // seconds (an offset of -12.3 s +- 2 ms would otherwise stop it after one step).
  double origin = 0.0;
};

// The offset of one channel found by AlignOffsets (core/alignment.h).
struct OffsetAlignment {
  int parameter = -1;        // index in parameters()
  std::string name;          // "<column>.offset"
  double from = 0.0;         // s, the offset before alignment
  double offset = 0.0;       // s, the aligned offset (physical)
  double correlation = NAN;  // of the envelopes at `offset`
};

struct EvaluationRecord {
  long index = 0;
  std::vector<double> physical;  // parameter values in physical units
  double cost = 0.0;             // 0.5 |r|^2, NaN if failed
  std::string status;            // "ok" or the failure
  double wall_s = 0.0;
  std::string purpose;  // "residual" or "jacobian"
};

// One channel's measured and simulated samples, for the fitted-traces output.
struct FittedChannel {
  std::string column, unit;
  std::vector<double> time, measured, simulated, residual;
};

class CalibrationProblem {
 public:
  // Loads the base case and the traces; throws InputError for bad input (missing channel,
  // wrong units, a trace shorter than the simulated window or covering less than
  // min_window_coverage of it at every offset within the bounds, a channel location the track
  // or the vehicle does not have, an unknown parameter key, a flat length whose contact zone
  // the case cannot take).
  explicit CalibrationProblem(CalibrationSpec spec);

  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  int num_residuals() const { return num_residuals_; }
  int num_trace_residuals() const { return num_trace_residuals_; }
  const std::vector<ParameterInfo>& parameters() const { return parameters_; }
  const CalibrationSpec& spec() const { return spec_; }
  std::vector<double> InitialPoint() const;
  double ToPhysical(int i, double u) const;
  double ToScaled(int i, double x) const;
  int threads() const { return threads_; }

  // r(u). Returns false and fills *error if the simulation fails (never throws for that).
  // Thread-safe.
  // band_hz > 0: the band-limited residuals of a strategy stage (layout above).
  bool Residuals(std::span<const double> u, std::span<double> residuals, std::string* error,
                 const char* purpose = "residual", double band_hz = 0.0) const;
  // Forward-difference Jacobian (column-major, m x n) around u with residuals r0 (of the same
  // band_hz), the model columns in parallel threads, or as tasks of the column executor; steps
  // go inwards at a bound.
  bool Jacobian(std::span<const double> u, std::span<const double> r0, std::span<double> jacobian,
                std::string* error, double band_hz = 0.0) const;
  // The Jacobian's model columns as tasks of `executor` (study/executor.h, e.g. over MPI
  // ranks) instead of this problem's threads; null: threads again. Every process must hold the
  // same problem (built from the same spec), the executor's handler calling ColumnTask. Not
  // owned. The nuisance columns (offsets, gains: no simulation) stay local. The evaluation
  // log, failures and simulation counts are kept as the serial run (threads = 1) keeps them
  // (problem_columns.cc).
  void SetColumnExecutor(Executor* executor) { column_executor_ = executor; }
  // The column executor's handler: one model column (a request of Jacobian) -> its perturbed
  // residuals and what the coordinator's bookkeeping needs. Touches no log, count or cache.
  // Thread-safe; never throws for a failed simulation.
  std::string ColumnTask(const std::string& request) const;
  // A model run as RunModel met it (a start run on another process, run_calibration.cc).
  struct ModelRun {
    std::vector<double> model_values;
    bool ok = false, interrupted = false;
    std::string error;
  };
  // From now on, keep every model run this problem asks for (cached or not), in order.
  void KeepModelRuns() { keep_model_runs_ = true; }
  std::vector<ModelRun> model_runs() const;
  // Books the evaluations and model runs of a start another process's problem made (built from
  // the same spec), as if this problem had made them: the log continues with `records`
  // (renumbered), the counts and the cache with `runs` (a run cached here counts nothing).
  void Adopt(const std::vector<EvaluationRecord>& records, const std::vector<ModelRun>& runs) const;
  // The highest anti-alias cut-off of the trace channels (Hz; 0 without traces): a band stage
  // at or above it changes nothing.
  double max_channel_cutoff_hz() const;

  // For each fitted offset with align_offset, the value within its bounds that best overlays the
  // channel's energy envelope (envelope_hz) on the model's at the model parameters of u (one
  // simulation, cached), with a grid of the finer of the measured and the model sampling intervals.
  // Empty, with *error filled, if the simulation fails.
  std::vector<OffsetAlignment> AlignOffsets(std::span<const double> u, double envelope_hz,
                                            std::string* error) const;

  // The base case with the model parameters of u applied (ready for simulate): typed edits
  // of the case loaded at construction, no TOML.
  Case CaseAt(std::span<const double> u) const;
  // The same as a TOML tree (the base case file with the values written as text).
  toml::table CaseTableAt(std::span<const double> u) const;
  // The spec with every free parameter's and fitted nuisance's initial value at u (physical,
  // clamped into its bounds) and align_offset false: a spec that starts where this fit ended
  // (spec.fitted.toml).
  CalibrationSpec SpecAt(std::span<const double> u) const;
  std::vector<FittedChannel> FittedTraces(std::span<const double> u) const;
  // Each [[frf]] measured and fitted at u (empty if the model fails there).
  std::vector<FittedFrf> FittedFrfs(std::span<const double> u) const;
  int num_frf_residuals() const { return frfs_ ? frfs_->num_residuals() : 0; }
  std::vector<FittedDecayRate> FittedDecayRates(std::span<const double> u) const;
  RunSummary SummaryAt(std::span<const double> u) const;

  std::vector<EvaluationRecord> evaluations() const;
  long failures() const;
  // Simulations actually run (offset and gain changes and repeated points reuse a cached run),
  // and how many of them failed.
  long simulations() const;
  long failed_simulations() const;

  // Residual rows whose scale is a stated standard deviation (trace channels with noise_sd,
  // targets, priors): the rows the noise test of AnalyzeFit uses. 1 = stated.
  const std::vector<char>& stated_sd_rows() const { return stated_sd_rows_; }
  // Columns of channels scaled by a weight only (no noise_sd).
  const std::vector<std::string>& weighted_channels() const { return weighted_channels_; }

 private:
  struct ModelOutputs {
    bool ok = false;
    std::string error;
    RunSummary summary;
    std::vector<double> time;                  // s, full rate
    std::vector<std::vector<double>> channel;  // filtered model output per trace channel
    std::vector<Eigen::MatrixXcd> frf;         // receptances per excitation (frf_data.h)
    std::vector<std::vector<double>> decay;    // dB/m per [[decay_rate]] (decay_data.h)
    bool interrupted = false;                  // never cached
    // Run by the column executor elsewhere: only ok and error are known here; computed (and
    // not counted: the serial run had it cached) when first needed (problem_columns.cc).
    bool remote = false;
  };
  // Construction steps: the base case and the typed slots of the free parameters, their
  // optimiser coordinates, one trace channel (its nuisance parameters), its mapping's check.
  void LoadBaseCase();
  void AddModelParameters();
  void AddChannel(const Trace& trace, const ChannelMap& map);
  void CheckMapping(const ChannelMap& map) const;
  void CheckWindow(const Trace& trace, const ChannelMap& map) const;
  // wheel.defect.length free: the index of its spec parameter, and the check at load that the
  // widest contact zone it needs (WidenZoneForFlat) is one the case allows.
  void CheckFlatLengthZone();
  // The [[frf]] entries (problem_frf.cc): read, checked on the track, their rows counted; with
  // only frequency-domain data, refuses a free parameter that does not change them.
  void LoadFrequencyData();
  void CheckFrequencyIdentifiable() const;
  void WidenZoneForFlat(Case& c) const;
  void WidenZoneForInitialFlat(toml::table& doc) const;

  // The base case with the model parameters at `model_values` (physical units): their range
  // checks and the rules they concern. Throws InputError.
  Case CaseWith(const std::vector<double>& model_values) const;
  std::shared_ptr<const ModelOutputs> RunModel(const std::vector<double>& model_values) const;
  // The simulation and frequency responses alone: no cache, no count.
  std::shared_ptr<const ModelOutputs> ComputeModel(const std::vector<double>& model_values) const;
  // RunModel's cache and counts as if it had run `model_values` with this outcome here.
  void NoteRemoteModelRun(const std::vector<double>& model_values, bool ok,
                          const std::string& error) const;
  // A model run not yet cached: counted (simulations, failures) and cached, the oldest of
  // kCacheSize entries dropped. Under mutex_.
  void CountAndCacheRun(const std::vector<double>& model_values,
                        std::shared_ptr<const ModelOutputs> run) const;
  // r(u) into residuals through `run` (RunModel or ComputeModel), recording nothing: the cost,
  // NaN on failure with *status the failure ("ok" otherwise); *model the run used (null when
  // u is outside its bounds).
  using ModelRunner =
      std::shared_ptr<const ModelOutputs> (CalibrationProblem::*)(const std::vector<double>&) const;
  double Evaluate(std::span<const double> u, std::span<double> residuals, double band_hz,
                  ModelRunner run, std::string* status,
                  std::shared_ptr<const ModelOutputs>* model) const;
  // ColumnTask's results for Jacobian's model columns in column order, through
  // column_executor_ (an empty string: not run, the run was interrupted).
  std::vector<std::string> MapModelColumns(std::span<const double> u,
                                           const std::vector<double>& step, double band_hz) const;
  std::vector<double> ModelValues(std::span<const double> u) const;
  void Record(std::span<const double> u, double cost, const std::string& status, double wall,
              const char* purpose) const;

  CalibrationSpec spec_;
  toml::table base_doc_;
  std::vector<ParameterInfo> parameters_;
  std::vector<int> model_parameter_index_;  // spec parameter -> u index
  struct ChannelData {
    const ChannelMap* map;
    std::vector<double> time, values;  // measured (SI)
    double scale;                      // 1/sd or weight
    int offset_index = -1, gain_index = -1;
    double cutoff_hz = 0.0;
    double rate_hz = 0.0;  // measured sampling rate (samples - 1) / span
    std::string unit;
  };
  std::vector<Trace> traces_;
  std::vector<ChannelData> channels_;
  int num_residuals_ = 0, num_trace_residuals_ = 0;
  int threads_ = 1;
  Case base_case_;                          // validated, parameters at their initial values
  std::vector<ParameterSlot> slots_;        // spec parameter -> its value in a Case
  std::vector<std::string> changed_paths_;  // spec parameter keys, for the validation
  int flat_length_parameter_ = -1;          // spec index of wheel.defect.length, if free
  std::vector<char> stated_sd_rows_;
  std::vector<std::string> weighted_channels_;
  std::unique_ptr<FrfMeasurements> frfs_;          // null without [[frf]]
  std::unique_ptr<DecayRateMeasurements> decays_;  // null without [[decay_rate]]
  // The frequency-domain rows (4. and 5.) of the model outputs into `rows`.
  void FrequencyResiduals(const ModelOutputs& model, std::span<double> rows) const;
  bool needs_simulation_ = true;  // false: no traces and no targets
  Executor* column_executor_ = nullptr;

  // The measured samples of a channel low-passed at a band stage's band, computed once.
  const std::vector<double>& MeasuredInBand(size_t channel, double band_hz) const;

  static constexpr size_t kCacheSize = 16;  // model runs kept (Jacobian columns, offsets)
  mutable std::mutex mutex_;
  mutable std::map<std::pair<size_t, double>, std::vector<double>> band_measured_;
  mutable std::map<std::vector<double>, std::shared_ptr<const ModelOutputs>> cache_;
  mutable std::vector<std::vector<double>> cache_order_;
  mutable std::vector<EvaluationRecord> log_;
  mutable long failures_ = 0;
  mutable long simulations_ = 0, failed_simulations_ = 0;
  bool keep_model_runs_ = false;
  mutable std::vector<ModelRun> model_runs_;
};

}  // namespace wt::calib
