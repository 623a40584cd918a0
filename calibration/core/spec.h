// The calibration spec (a TOML file like the case files): the base case, the free parameters,
// the measured traces with their sensor models, the scalar targets and the optimiser.
// Every key is declared once in CalibrationSpecSchema() (spec.cc).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

#include "base/schema.h"
#include "io/measured_file.h"

namespace wt::calib {

enum class Scale { kAuto, kLinear, kLog };

struct FreeParameter {
  std::string key;  // a case key, e.g. "track.support.pad_stiffness" or "...ballast_stiffness[0]"
  double initial = 0.0, lower = 0.0, upper = 0.0;  // physical units of the key
  Scale scale = Scale::kAuto;  // auto: log for stiffness and damping keys, else linear
  std::optional<double> prior_mean, prior_sd;
  bool allow_at_bound = false;  // true: ending at a bound does not make the fit unsuccessful
};

// A nuisance parameter of a sensor (time offset, gain).
struct Nuisance {
  double initial = 0.0, lower = 0.0, upper = 0.0;
  bool fit = false;
  bool allow_at_bound = false;  // true: ending at a bound does not make the fit unsuccessful
};

enum class OutputKind {
  kRailAccel,
  kRailDisplacement,
  kSleeperDisplacement,
  kSleeperAccel,
  kMassAccel,
  kMassDisplacement,
  kContactForce
};

struct ChannelMap {
  std::string column;    // header name in the CSV; the channel's name
  std::string variable;  // .mat variable (struct.field) or HDF5 dataset path; empty: column
  std::string unit;      // .mat/HDF5: the channel's unit (empty: the file's attribute)
  OutputKind output = OutputKind::kRailAccel;
  int node = 0;             // rail node (1-based), for rail outputs (or position >= 0)
  double position = -1.0;   // m, rail position instead of a node
  int sleeper = 0;          // 1-based, for sleeper outputs
  std::string mass;         // vehicle mass name, for mass outputs
  double lowpass_hz = 0.0;  // anti-alias cut-off; 0 = 0.4 x the sampling rate
  double noise_sd = 0.0;    // in the channel's unit; 0 = use weight
  double weight = 1.0;      // used when noise_sd = 0
  Nuisance offset{0.0, -0.005, 0.005, false};  // s: model time = measured time + offset
  Nuisance gain{1.0, 0.5, 2.0, false};
  bool align_offset = true;  // Strategy::kStaged aligns a fitted offset before the fit
};

// A measured trace file (docs/calibration.md, "Measured data formats").
struct TraceSpec {
  std::string file;                               // CSV, .mat or HDF5, relative to the spec
  MeasuredFormat format = MeasuredFormat::kAuto;  // kAuto: by the extension (io/measured_file.h)
  // .mat/HDF5: the time vector's variable or dataset, or a sample rate and a start time.
  std::string time;
  std::optional<double> rate_hz;  // Hz
  std::optional<double> start_s;  // s
  std::vector<ChannelMap> channels;
};

enum class TargetKind { kMaxAccelG, kImpactTime, kPeakForce, kContactLossDuration };

struct Target {
  TargetKind kind = TargetKind::kMaxAccelG;
  std::string mass;  // for max_accel_g
  int index = 0;     // impact or contact-loss number (0-based) for impact_time / loss duration
  double value = 0.0, sd = 1.0;
};

// How a measured FRF enters the residuals (docs/calibration.md, "Hammer tests and other
// frequency-domain data").
enum class FrfResidual { kLogMagnitude, kComplex, kMagnitudePhase };

// A measured frequency response ([[frf]]): column <column> of `file` (io/frf_csv.h), the
// response at `respond` to a force at `excite` (track points, frequency/track_point.h).
struct FrfSpec {
  std::string file;                               // CSV, .mat or HDF5, relative to the spec
  MeasuredFormat format = MeasuredFormat::kAuto;  // kAuto: by the extension (io/measured_file.h)
  std::string column;     // the <id>; empty: the file's only FRF (CSV) or the variable
  std::string variable;   // .mat/HDF5: the complex FRF's variable or dataset; empty: column
  std::string frequency;  // .mat/HDF5: the frequency vector's variable or dataset (Hz)
  std::string unit;       // .mat/HDF5: m/N, m/s/N or m/s^2/N (empty: the file's attribute)
  std::string excite;     // e.g. "rail:node=156"
  std::string respond;    // e.g. "sleeper:16"
  FrfResidual residual = FrfResidual::kLogMagnitude;
  std::vector<double> band_hz;  // [lo, hi] Hz; empty = every frequency of the file
  // log_magnitude and the magnitude rows of magnitude_phase: the sd of ln|H| (the relative
  // magnitude noise); complex: the sd of Re and Im relative to |H_measured|. 0 = use weight.
  double noise_sd = 0.0;
  double phase_noise_deg = 0.0;  // deg, sd of the phase rows of magnitude_phase (with noise_sd)
  double weight = 1.0;           // when noise_sd = 0 (phase rows in rad x weight)
};

// A measured track decay rate ([[decay_rate]]): one-third-octave bands of `file`
// ("band_centre [Hz],decay_rate [dB/m]"), the force at `excite` (a rail point), the responses at
// positions_m from it (empty: EN 15461's positions; frequency/decay_rate.h).
struct DecayRateSpec {
  std::string file;
  std::string excite;
  std::vector<double> positions_m;
  std::vector<double> band_hz;  // [lo, hi] Hz of the band centres fitted; empty = all
  double noise_sd = 0.0;        // dB/m; 0 = use weight
  double weight = 1.0;          // m/dB, when noise_sd = 0
};

enum class Method {
  kCeresLevenbergMarquardt,
  kCeresDogleg,
  kBobyqa,
  kCobyla,
  kSbplx,
  kNelderMead,
  kDirectL,
  kCrs2,
  kIsres,
  kMlsl
};
enum class RobustLoss { kNone, kHuber, kCauchy };
// How each start proceeds (docs/calibration.md, "The strategy"):
//  kStaged: (1) each fitted offset aligned by the energy envelopes at the start's parameters,
//    (2) one fit per band of band_stages_hz, if any (residuals low-passed there; local methods
//    only), (3) the fit of the full-band residuals from the last stage's point;
//  kDirect: (3) alone, from the start as given.
enum class Strategy { kStaged, kDirect };

struct OptimizerSettings {
  Method method = Method::kCeresLevenbergMarquardt;
  Strategy strategy = Strategy::kStaged;
  double envelope_hz = 200.0;  // Hz, cut-off of the envelopes that align the offsets
  // Hz, increasing: the continuation's bands before the full band (none by default: measured
  // not to help once the offsets are aligned, docs/calibration.md). Bands at or above every
  // channel's anti-alias cut-off are skipped.
  std::vector<double> band_stages_hz;
  int max_evaluations = 300;  // residual evaluations per start (Jacobian columns included)
  int max_iterations = 50;
  int starts = 4;  // at most: the initial point, then a seeded space-filling design
  // End the starts at the first successful fit (converged, s^2 in its band, no parameter on a
  // bound): a start that fails is followed by the next.
  bool stop_at_success = true;
  int seed = 1;
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_scale = 1.0;         // residuals are in units of sd
  int threads = 0;                   // finite-difference columns in parallel; 0 = all cores
  double relative_tolerance = 1e-6;  // on the cost (finite-difference noise is ~1e-8)
  double fd_relative_step = 1e-4;    // of the range in optimiser coordinates; docs/calibration.md
  // The noise test: s^2 must lie inside the two-sided chi-squared band of this significance
  // (1e-3: the 99.9 % band) for the degrees of freedom of the residuals with a stated sd.
  double noise_test_significance = 1e-3;
  // A parameter ending within this fraction of its range (optimiser coordinates) of a bound is
  // "at a bound"; unless its allow_at_bound is set, the fit is then not successful.
  double bound_tolerance = 1e-3;
};

struct CalibrationSpec {
  int format_version = 1;
  std::string name = "calibration";
  std::string base_case;         // resolved to an absolute path by LoadCalibrationSpec
  std::vector<std::string> set;  // extra case overrides, KEY=VALUE
  std::vector<FreeParameter> parameters;
  std::vector<TraceSpec> traces;
  std::vector<Target> targets;
  std::vector<FrfSpec> frfs;
  std::vector<DecayRateSpec> decay_rates;
  OptimizerSettings optimizer;
  // The fraction of the simulated window [0, duration] a trace must cover (model time =
  // measured time + offset, at the most favourable offset within its bounds).
  double min_window_coverage = 0.9;
  std::string source;  // the spec file
};

const Schema<CalibrationSpec>& CalibrationSpecSchema();
// Reads and validates a spec; paths become absolute (relative to the spec's folder).
CalibrationSpec LoadCalibrationSpec(const std::string& path,
                                    const std::vector<std::string>& overrides = {});
// The same from a tree (the Python module's dict): `source` names it in messages, relative
// paths resolve against the folder `relative_to` ("" = the current directory).
CalibrationSpec CalibrationSpecFromToml(toml::table doc, const std::string& source,
                                        const std::string& relative_to,
                                        const std::vector<std::string>& overrides = {});
std::string CalibrationReference();  // Markdown table of the spec keys
// docs/calibration-reference.md: a title, an introduction and the table.
std::string CalibrationReferenceDocument();

bool IsLogByDefault(const std::string& key);

// What the readers of io/measured_file.h need from a [[trace]] and an [[frf]].
MeasuredTraceRequest TraceRequestOf(const TraceSpec& trace);
MeasuredFrfRequest FrfRequestOf(const FrfSpec& frf);

}  // namespace wt::calib
