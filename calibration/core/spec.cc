#include "core/spec.h"

#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "base/errors.h"
#include "io/toml_file.h"

namespace wt::calib {
namespace {

std::shared_ptr<const Schema<FreeParameter>> ParameterSchema() {
  auto s = std::make_shared<Schema<FreeParameter>>();
  using P = FreeParameter;
  s->Text(
      "key", "Case key to fit (any real-valued key; list elements as key[i]).",
      [](P & p) -> auto& { return p.key; });
  s->Real(
      "initial", "key's unit", Range::Any(), "Start value.",
      [](P & p) -> auto& { return p.initial; });
  s->Real(
      "lower", "key's unit", Range::Any(), "Lower bound.", [](P & p) -> auto& { return p.lower; });
  s->Real(
      "upper", "key's unit", Range::Any(), "Upper bound.", [](P & p) -> auto& { return p.upper; });
  s->Choice<Scale>(
      "scale", {{"auto", Scale::kAuto}, {"linear", Scale::kLinear}, {"log", Scale::kLog}},
      "Optimiser coordinate: auto = log for stiffness and damping keys.",
      [](P & p) -> auto& { return p.scale; });
  s->OptionalReal(
      "prior_mean", "key's unit", Range::Any(), "Mean of a Gaussian prior.",
      [](P & p) -> auto& { return p.prior_mean; });
  s->OptionalReal(
      "prior_sd", "key's unit", Range::Positive(), "Standard deviation of a Gaussian prior.",
      [](P & p) -> auto& { return p.prior_sd; });
  s->Bool(
      "allow_at_bound", "Ending at a bound is expected (not a failure of the fit; still reported).",
      [](P & p) -> auto& { return p.allow_at_bound; });
  return s;
}

template <class Owner>
void AddNuisance(Schema<Owner>& s, const std::string& name, const std::string& unit,
                 std::function<Nuisance&(Owner&)> ref) {
  s.Real(
      name + ".initial", unit, Range::Any(),
      "Start value of the " + name + ".", [ref](Owner & o) -> auto& { return ref(o).initial; });
  s.Real(
      name + ".lower", unit, Range::Any(),
      "Lower bound of the " + name + ".", [ref](Owner & o) -> auto& { return ref(o).lower; });
  s.Real(
      name + ".upper", unit, Range::Any(),
      "Upper bound of the " + name + ".", [ref](Owner & o) -> auto& { return ref(o).upper; });
  s.Bool(
      name + ".fit",
      "Fit the " + name + " (false: hold it at its initial value).", [ref](Owner & o) -> auto& {
        return ref(o).fit;
      });
  s.Bool(
      name + ".allow_at_bound",
      "Ending at a bound of the " + name + " is expected (not a failure of the fit).",
      [ref](Owner & o) -> auto& { return ref(o).allow_at_bound; });
}

std::shared_ptr<const Schema<ChannelMap>> ChannelSchema() {
  auto s = std::make_shared<Schema<ChannelMap>>();
  using C = ChannelMap;
  s->Text(
      "column", "Column name in the CSV header (without the unit); the channel's name.",
      [](C & c) -> auto& { return c.column; });
  s->Text(
      "variable",
      ".mat/HDF5: the variable (a struct field as meas.s8) or dataset path (/sensors/s8); "
      "default: column.",
      [](C & c) -> auto& { return c.variable; });
  s->Text(
      "unit",
      ".mat/HDF5: the channel's unit (s, m, m/s, m/s^2, g, N, N/m, rad, -); default: the "
      "dataset's unit attribute; both given must agree.",
      [](C & c) -> auto& { return c.unit; });
  s->Choice<OutputKind>(
      "output",
      {{"rail_accel", OutputKind::kRailAccel},
       {"rail_displacement", OutputKind::kRailDisplacement},
       {"sleeper_displacement", OutputKind::kSleeperDisplacement},
       {"sleeper_accel", OutputKind::kSleeperAccel},
       {"mass_accel", OutputKind::kMassAccel},
       {"mass_displacement", OutputKind::kMassDisplacement},
       {"contact_force", OutputKind::kContactForce}},
      "Model output the channel measures.", [](C & c) -> auto& { return c.output; });
  s->Integer(
      "node", Range::AtLeast(0), "Rail node (1-based) of a rail output (0: use position).",
      [](C & c) -> auto& { return c.node; });
  s->Real(
      "position", "m", Range::Any(), "Rail position of a rail output (when node = 0).",
      [](C & c) -> auto& { return c.position; });
  s->Integer(
      "sleeper", Range::AtLeast(0), "Sleeper (1-based) of a sleeper output.",
      [](C & c) -> auto& { return c.sleeper; });
  s->Text(
      "mass", "Vehicle mass name of a mass output.", [](C & c) -> auto& { return c.mass; });
  s->Real(
      "lowpass_hz", "Hz", Range::NonNegative(),
      "Anti-alias low-pass of the model output before resampling; 0 = 0.4 x the sampling "
      "rate.",
      [](C & c) -> auto& { return c.lowpass_hz; });
  s->Real(
      "noise_sd", "channel unit", Range::NonNegative(),
      "Noise standard deviation; residuals are divided by it (0: use weight).",
      [](C & c) -> auto& { return c.noise_sd; });
  s->Real(
      "weight", "1/channel unit", Range::Positive(), "Residual weight when noise_sd = 0.",
      [](C & c) -> auto& { return c.weight; });
  AddNuisance<C>(*s, "offset", "s", [](C& c) -> Nuisance& { return c.offset; });
  AddNuisance<C>(*s, "gain", "-", [](C& c) -> Nuisance& { return c.gain; });
  s->Bool(
      "align_offset",
      "With the staged strategy, a fitted offset is first aligned by the energy envelopes "
      "(false: it starts from offset.initial, e.g. in a spec.fitted.toml).",
      [](C & c) -> auto& { return c.align_offset; });
  return s;
}

const std::vector<std::pair<std::string, MeasuredFormat>> kFormats = {
    {"auto", MeasuredFormat::kAuto},
    {"csv", MeasuredFormat::kCsv},
    {"mat", MeasuredFormat::kMat},
    {"hdf5", MeasuredFormat::kHdf5}};

std::shared_ptr<const Schema<TraceSpec>> TraceSchema() {
  auto s = std::make_shared<Schema<TraceSpec>>();
  s->Text(
      "file",
      "CSV file (time column first; header 'name [unit]'), MATLAB .mat (v5, v7, v7.3) or HDF5 "
      "file, relative to the spec.",
      [](TraceSpec & t) -> auto& { return t.file; });
  s->Choice<MeasuredFormat>(
      "format", kFormats, "File format; auto: by the extension (.csv, .mat, .h5, .hdf5).",
      [](TraceSpec & t) -> auto& { return t.format; });
  s->Text(
      "time",
      ".mat/HDF5: the time vector's variable or dataset (s); leave out for rate_hz (or a "
      "rate_hz attribute on the datasets).",
      [](TraceSpec & t) -> auto& { return t.time; });
  s->OptionalReal(
      "rate_hz", "Hz", Range::Positive(),
      ".mat/HDF5 without time: the sample rate, t_i = start_s + i / rate_hz (default: the "
      "datasets' rate_hz attribute).",
      [](TraceSpec & t) -> auto& { return t.rate_hz; });
  s->OptionalReal(
      "start_s", "s", Range::Any(),
      ".mat/HDF5 without time: the first sample's time (default: the datasets' start_s "
      "attribute, else 0).",
      [](TraceSpec & t) -> auto& { return t.start_s; });
  s->Tables<ChannelMap>(
      "channel", "Channels of this file and the outputs they measure.", ChannelSchema(),
      [](TraceSpec & t) -> auto& { return t.channels; });
  return s;
}

std::shared_ptr<const Schema<Target>> TargetSchema() {
  auto s = std::make_shared<Schema<Target>>();
  s->Choice<TargetKind>(
      "kind",
      {{"max_accel_g", TargetKind::kMaxAccelG},
       {"impact_time", TargetKind::kImpactTime},
       {"peak_force", TargetKind::kPeakForce},
       {"contact_loss_duration", TargetKind::kContactLossDuration}},
      "Scalar figure of the run.", [](Target & t) -> auto& { return t.kind; });
  s->Text(
      "mass", "Vehicle mass name (max_accel_g).", [](Target & t) -> auto& { return t.mass; });
  s->Integer(
      "index", Range::AtLeast(0),
      "Impact or contact-loss number, 0-based (impact_time, contact_loss_duration).",
      [](Target & t) -> auto& { return t.index; });
  s->Real(
      "value", "g, s or N", Range::Any(), "Target value.",
      [](Target & t) -> auto& { return t.value; });
  s->Real(
      "sd", "g, s or N", Range::Positive(), "Its standard deviation.",
      [](Target & t) -> auto& { return t.sd; });
  return s;
}

std::shared_ptr<const Schema<FrfSpec>> FrfSchema() {
  auto s = std::make_shared<Schema<FrfSpec>>();
  using F = FrfSpec;
  s->Text(
      "file",
      "FRF CSV (\"frequency [Hz]\" first; \"<id>.real/.imag\" or \"<id>.magnitude/.phase\" "
      "columns in m/N, m/s/N or m/s^2/N), or a .mat or HDF5 file, relative to the spec.",
      [](F & f) -> auto& { return f.file; });
  s->Choice<MeasuredFormat>(
      "format", kFormats, "File format; auto: by the extension (.csv, .mat, .h5, .hdf5).",
      [](F & f) -> auto& { return f.format; });
  s->Text(
      "column",
      "The <id> of the FRF in the file (CSV: may be left out when the file holds one; "
      ".mat/HDF5: default the variable).",
      [](F & f) -> auto& { return f.column; });
  s->Text(
      "variable",
      ".mat/HDF5: the complex FRF's variable (struct.field) or dataset path; default: column.",
      [](F & f) -> auto& { return f.variable; });
  s->Text(
      "frequency", ".mat/HDF5: the frequency vector's variable or dataset (Hz; required).",
      [](F & f) -> auto& { return f.frequency; });
  s->Text(
      "unit",
      ".mat/HDF5: the FRF's unit, m/N, m/s/N or m/s^2/N (default: the dataset's unit "
      "attribute; both given must agree).",
      [](F & f) -> auto& { return f.unit; });
  s->Text(
      "excite", "Track point of the force: rail:node=N, rail:x=X, sleeper:S, ballast:S:layer=L.",
      [](F & f) -> auto& { return f.excite; });
  s->Text(
      "respond", "Track point of the response (same syntax as excite).",
      [](F & f) -> auto& { return f.respond; });
  s->Choice<FrfResidual>(
      "residual",
      {{"log_magnitude", FrfResidual::kLogMagnitude},
       {"complex", FrfResidual::kComplex},
       {"magnitude_phase", FrfResidual::kMagnitudePhase}},
      "Residual rows per frequency: ln|H| (one), Re and Im relative to |H_measured| (two), or "
      "ln|H| and the phase (two).",
      [](F & f) -> auto& { return f.residual; });
  s->RealList(
      "band_hz", "Hz", Range::Positive(),
      "[lowest, highest] frequency fitted (default: every frequency of the file).",
      [](F & f) -> auto& { return f.band_hz; });
  s->Real(
      "noise_sd", "-", Range::NonNegative(),
      "Noise sd: of ln|H| (log_magnitude, magnitude_phase), of Re and Im relative to "
      "|H_measured| (complex); 0 = use weight.",
      [](F & f) -> auto& { return f.noise_sd; });
  s->Real(
      "phase_noise_deg", "deg", Range::NonNegative(),
      "Noise sd of the phase rows of magnitude_phase (required there with noise_sd).",
      [](F & f) -> auto& { return f.phase_noise_deg; });
  s->Real(
      "weight", "-", Range::Positive(), "Residual weight when noise_sd = 0 (phase rows: per rad).",
      [](F & f) -> auto& { return f.weight; });
  return s;
}

std::shared_ptr<const Schema<DecayRateSpec>> DecayRateSchema() {
  auto s = std::make_shared<Schema<DecayRateSpec>>();
  using D = DecayRateSpec;
  s->Text(
      "file",
      "Decay-rate CSV (\"band_centre [Hz]\" first, a \"decay_rate [dB/m]\" column; others "
      "ignored), relative to the spec.",
      [](D & d) -> auto& { return d.file; });
  s->Text(
      "excite", "Rail point of the force: rail:node=N or rail:x=X.",
      [](D & d) -> auto& { return d.excite; });
  s->RealList(
      "positions_m", "m", Range::NonNegative(),
      "Response positions from the force along +x, increasing from 0 (default: EN 15461's).",
      [](D & d) -> auto& { return d.positions_m; });
  s->RealList(
      "band_hz", "Hz", Range::Positive(),
      "[lowest, highest] band centre fitted (default: every band of the file).",
      [](D & d) -> auto& { return d.band_hz; });
  s->Real(
      "noise_sd", "dB/m", Range::NonNegative(),
      "Noise sd of each band's decay rate; 0 = use weight.",
      [](D & d) -> auto& { return d.noise_sd; });
  s->Real(
      "weight", "m/dB", Range::Positive(), "Residual weight when noise_sd = 0.",
      [](D & d) -> auto& { return d.weight; });
  return s;
}

void AddOptimizerKeys(Schema<CalibrationSpec>& s);

Schema<CalibrationSpec> MakeSchema() {
  Schema<CalibrationSpec> s;
  using S = CalibrationSpec;
  s.Integer(
      "format_version", Range::Closed(1, 1), "Spec format version (required).",
      [](S & c) -> auto& { return c.format_version; });
  s.Text(
      "name", "Name of the calibration.", [](S & c) -> auto& { return c.name; });
  s.Text(
      "base_case", "Case file to start from, relative to the spec (required).",
      [](S & c) -> auto& { return c.base_case; });
  s.TextList(
      "set", "Extra case overrides, KEY=VALUE, applied before the free parameters.",
      [](S & c) -> auto& { return c.set; });
  s.Tables<FreeParameter>(
      "parameter", "A free parameter.", ParameterSchema(),
      [](S & c) -> auto& { return c.parameters; });
  s.Tables<TraceSpec>(
      "trace", "A measured trace file.", TraceSchema(), [](S & c) -> auto& { return c.traces; });
  s.Tables<Target>(
      "target", "A scalar target.", TargetSchema(), [](S & c) -> auto& { return c.targets; });
  s.Tables<FrfSpec>(
      "frf", "A measured frequency response (a hammer test).", FrfSchema(),
      [](S & c) -> auto& { return c.frfs; });
  s.Tables<DecayRateSpec>(
      "decay_rate", "A measured track decay rate (EN 15461, one-third-octave bands).",
      DecayRateSchema(), [](S & c) -> auto& { return c.decay_rates; });
  AddOptimizerKeys(s);
  s.Real(
      "min_window_coverage", "-", Range{0.0, 1.0, true, false},
      "Fraction of the simulated window each trace must cover (model time = measured time "
      "+ offset).",
      [](S & c) -> auto& { return c.min_window_coverage; });
  return s;
}

void AddOptimizerKeys(Schema<CalibrationSpec>& s) {
  using S = CalibrationSpec;
  s.Choice<Method>(
      "optimizer.method",
      {{"ceres_lm", Method::kCeresLevenbergMarquardt},
       {"ceres_dogleg", Method::kCeresDogleg},
       {"bobyqa", Method::kBobyqa},
       {"cobyla", Method::kCobyla},
       {"sbplx", Method::kSbplx},
       {"neldermead", Method::kNelderMead},
       {"direct_l", Method::kDirectL},
       {"crs2", Method::kCrs2},
       {"isres", Method::kIsres},
       {"mlsl", Method::kMlsl}},
      "Optimiser: Ceres (least squares with our Jacobian) or NLopt.",
      [](S & c) -> auto& { return c.optimizer.method; });
  s.Choice<Strategy>(
      "optimizer.strategy", {{"staged", Strategy::kStaged}, {"direct", Strategy::kDirect}},
      "Per start: staged = align the offsets, fit in the bands of band_stages_hz, then the full "
      "band; direct = the full band from the start as given.",
      [](S & c) -> auto& { return c.optimizer.strategy; });
  s.Real(
      "optimizer.envelope_hz", "Hz", Range::Positive(),
      "Low-pass cut-off of the energy envelopes that align each fitted offset (staged).",
      [](S & c) -> auto& { return c.optimizer.envelope_hz; });
  s.RealList(
      "optimizer.band_stages_hz", "Hz", Range::Positive(),
      "Bands of a continuation (staged, local methods), increasing; the residuals are "
      "low-passed at each in turn before the full band. Default none.",
      [](S & c) -> auto& { return c.optimizer.band_stages_hz; });
  s.Integer(
      "optimizer.max_evaluations", Range::Closed(1, 1000000),
      "Limit on residual evaluations per start (Jacobian columns included).",
      [](S & c) -> auto& { return c.optimizer.max_evaluations; });
  s.Integer(
      "optimizer.max_iterations", Range::Closed(1, 100000), "Ceres iteration limit.",
      [](S & c) -> auto& { return c.optimizer.max_iterations; });
  s.Integer(
      "optimizer.starts", Range::Closed(1, 1000),
      "Starts at most: the initial values, then a seeded Latin-hypercube design over the "
      "bounds (1 = the initial values only).",
      [](S & c) -> auto& { return c.optimizer.starts; });
  s.Bool(
      "optimizer.stop_at_success",
      "End the starts at the first successful fit (false: run them all, for the spread of "
      "their minima).",
      [](S & c) -> auto& { return c.optimizer.stop_at_success; });
  s.Integer(
      "optimizer.seed", Range::AtLeast(0), "Seed of the design and of NLopt.",
      [](S & c) -> auto& { return c.optimizer.seed; });
  s.Choice<RobustLoss>(
      "optimizer.robust_loss",
      {{"none", RobustLoss::kNone}, {"huber", RobustLoss::kHuber}, {"cauchy", RobustLoss::kCauchy}},
      "Robust loss on the trace residuals (Ceres).",
      [](S & c) -> auto& { return c.optimizer.robust_loss; });
  s.Real(
      "optimizer.robust_scale", "sd", Range::Positive(), "Scale of the robust loss.",
      [](S & c) -> auto& { return c.optimizer.robust_scale; });
  s.Integer(
      "optimizer.threads", Range::Closed(0, 4096),
      "Threads for Jacobian columns and starts (0 = all cores).",
      [](S & c) -> auto& { return c.optimizer.threads; });
  s.Real(
      "optimizer.relative_tolerance", "-", Range::Positive(),
      "Stop when the cost changes by less than this fraction.",
      [](S & c) -> auto& { return c.optimizer.relative_tolerance; });
  s.Real(
      "optimizer.fd_relative_step", "-", Range{1e-9, 0.1, false, false},
      "Finite-difference step, relative to the scaled parameter.",
      [](S & c) -> auto& { return c.optimizer.fd_relative_step; });
  s.Real(
      "optimizer.noise_test_significance", "-", Range{0.0, 0.5, true, true},
      "Significance of the chi-squared band s^2 must fall in (1e-3: the 99.9 % band).",
      [](S & c) -> auto& { return c.optimizer.noise_test_significance; });
  s.Real(
      "optimizer.bound_tolerance", "-", Range{0.0, 0.5, false, true},
      "A parameter this close to a bound (fraction of its range) is at the bound.",
      [](S & c) -> auto& { return c.optimizer.bound_tolerance; });
}

// The format of a [[trace]] (resolved from the extension) and the keys that belong to it: a CSV
// names its columns and units in its header, a .mat or HDF5 file needs its time base.
void CheckTraceFormat(const std::string& path, size_t i, TraceSpec& t) {
  const std::string where = "trace[" + std::to_string(i) + "]";
  // Resolved for the checks only: the spec keeps "auto" (spec.fitted.toml does not pin it).
  if (ResolveMeasuredFormat(t.format, t.file) == MeasuredFormat::kCsv) {
    for (const auto& [key, given] :
         {std::pair{"time", !t.time.empty()}, std::pair{"rate_hz", t.rate_hz.has_value()},
          std::pair{"start_s", t.start_s.has_value()}})
      if (given)
        throw InputError(path, where + "." + key,
                         "only for .mat and HDF5 files (a CSV has its time column)");
    for (const ChannelMap& c : t.channels)
      if (!c.variable.empty() || !c.unit.empty())
        throw InputError(path, where + ".channel." + c.column,
                         std::string(c.unit.empty() ? "variable" : "unit") +
                             " is only for .mat and HDF5 files (a CSV names its columns and "
                             "units in its header)");
    return;
  }
  if (!t.time.empty() && (t.rate_hz || t.start_s))
    throw InputError(path, where + (t.rate_hz ? ".rate_hz" : ".start_s"),
                     "give either time (a time vector) or rate_hz and start_s, not both");
  for (const ChannelMap& c : t.channels)
    if (c.column.empty())
      throw InputError(path, where + ".channel.column",
                       "name the channel (column; also its default variable)");
}

// An [[frf]] entry: its file (made absolute), points, band and noise.
void CheckFrf(const std::string& path, size_t i, FrfSpec& f,
              const std::function<std::string(const std::string&)>& resolve) {
  const std::string where = "frf[" + std::to_string(i) + "]";
  if (f.file.empty()) throw InputError(path, where + ".file", "an FRF needs a file");
  f.file = resolve(f.file);
  if (f.excite.empty()) throw InputError(path, where + ".excite", "give the excitation point");
  if (f.respond.empty()) throw InputError(path, where + ".respond", "give the response point");
  if (!f.band_hz.empty() && (f.band_hz.size() != 2 || !(f.band_hz[0] < f.band_hz[1])))
    throw InputError(path, where + ".band_hz", "expected [lowest, highest] with lowest < highest");
  if (f.residual == FrfResidual::kMagnitudePhase && f.noise_sd > 0 && !(f.phase_noise_deg > 0))
    throw InputError(path, where + ".phase_noise_deg",
                     "magnitude_phase with noise_sd needs the phase noise sd too (> 0)");
  const bool csv = ResolveMeasuredFormat(f.format, f.file) == MeasuredFormat::kCsv;
  for (const auto& [key, given] :
       {std::pair{"variable", !f.variable.empty()}, std::pair{"frequency", !f.frequency.empty()},
        std::pair{"unit", !f.unit.empty()}})
    if (csv && given)
      throw InputError(path, where + "." + key,
                       "only for .mat and HDF5 files (a CSV names its columns and units)");
  if (!csv && f.frequency.empty())
    throw InputError(path, where + ".frequency",
                     "a .mat or HDF5 FRF needs the frequency vector's variable or dataset");
  if (!csv && f.variable.empty() && f.column.empty())
    throw InputError(path, where + ".variable", "name the FRF's variable or dataset");
}

}  // namespace

bool IsLogByDefault(const std::string& key) {
  return key.find("stiffness") != std::string::npos || key.find("damping") != std::string::npos;
}

MeasuredTraceRequest TraceRequestOf(const TraceSpec& trace) {
  MeasuredTraceRequest request;
  request.file = trace.file;
  request.format = ResolveMeasuredFormat(trace.format, trace.file);
  request.time = trace.time;
  request.rate_hz = trace.rate_hz;
  request.start_s = trace.start_s;
  for (const ChannelMap& c : trace.channels)
    request.channels.push_back({c.column, c.variable, c.unit});
  return request;
}

MeasuredFrfRequest FrfRequestOf(const FrfSpec& frf) {
  MeasuredFrfRequest request;
  request.file = frf.file;
  request.format = ResolveMeasuredFormat(frf.format, frf.file);
  request.id = frf.column;
  request.variable = frf.variable;
  request.frequency = frf.frequency;
  request.unit = frf.unit;
  return request;
}

const Schema<CalibrationSpec>& CalibrationSpecSchema() {
  static const Schema<CalibrationSpec> schema = MakeSchema();
  return schema;
}

CalibrationSpec LoadCalibrationSpec(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  return CalibrationSpecFromToml(ReadTomlFile(path), path,
                                 std::filesystem::path(path).parent_path().string(), overrides);
}

CalibrationSpec CalibrationSpecFromToml(toml::table doc, const std::string& path,
                                        const std::string& relative_to,
                                        const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set", o, "expected KEY=VALUE");
    SetByPath(doc, o.substr(0, eq), o.substr(eq + 1));
  }
  CalibrationSpec spec;
  CalibrationSpecSchema().Decode(doc, spec, path, {"format_version", "base_case"});
  spec.source = path;
  const std::filesystem::path folder(relative_to);
  auto resolve = [&](const std::string& file) {
    const std::filesystem::path p(file);
    return std::filesystem::absolute(p.is_absolute() ? p : folder / p).lexically_normal().string();
  };
  spec.base_case = resolve(spec.base_case);
  for (size_t i = 0; i < spec.traces.size(); ++i) {
    TraceSpec& t = spec.traces[i];
    if (t.file.empty()) throw InputError(path, "trace.file", "a trace needs a file");
    t.file = resolve(t.file);
    if (t.channels.empty())
      throw InputError(path, "trace.channel", t.file + ": map at least one channel");
    CheckTraceFormat(path, i, t);
  }
  const std::vector<double>& bands = spec.optimizer.band_stages_hz;
  for (size_t i = 1; i < bands.size(); ++i)
    if (!(bands[i] > bands[i - 1]))
      throw InputError(path, "optimizer.band_stages_hz", "the bands must increase");
  // Something must be free: a [[parameter]], or a channel's fitted offset or gain (a spec of
  // offsets only aligns the traces). With nothing free the optimisers have no variable (Ceres
  // aborts on a parameter block of size 0): refused here, before any file is written.
  bool any_nuisance_fitted = false;
  for (const TraceSpec& t : spec.traces)
    for (const ChannelMap& c : t.channels) any_nuisance_fitted |= c.offset.fit || c.gain.fit;
  if (spec.parameters.empty() && !any_nuisance_fitted)
    throw InputError(path, "parameter",
                     "nothing to fit: no [[parameter]] and no channel with offset.fit or "
                     "gain.fit = true");
  if (spec.traces.empty() && spec.targets.empty() && spec.frfs.empty() && spec.decay_rates.empty())
    throw InputError(
        path, "target",
        "nothing to fit to: give a [[trace]], a [[target]], an [[frf]] or a [[decay_rate]]");
  for (size_t i = 0; i < spec.frfs.size(); ++i) CheckFrf(path, i, spec.frfs[i], resolve);
  for (size_t i = 0; i < spec.decay_rates.size(); ++i) {
    DecayRateSpec& d = spec.decay_rates[i];
    const std::string where = "decay_rate[" + std::to_string(i) + "]";
    if (d.file.empty()) throw InputError(path, where + ".file", "a decay rate needs a file");
    d.file = resolve(d.file);
    if (d.excite.empty()) throw InputError(path, where + ".excite", "give the force's rail point");
    if (!d.band_hz.empty() && (d.band_hz.size() != 2 || !(d.band_hz[0] < d.band_hz[1])))
      throw InputError(path, where + ".band_hz",
                       "expected [lowest, highest] with lowest < highest");
  }
  std::set<std::string> keys;
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const FreeParameter& p = spec.parameters[i];
    const std::string where = "parameter[" + std::to_string(i) + "]";
    if (p.key.empty()) throw InputError(path, where + ".key", "a free parameter needs a key");
    if (!keys.insert(p.key).second)
      throw InputError(path, where + ".key", "'" + p.key + "' is listed as free twice");
    if (!(p.lower < p.upper))
      throw InputError(path, where + ".lower",
                       "lower bound must be below the upper bound for " + p.key);
    if (p.initial < p.lower || p.initial > p.upper)
      throw InputError(path, where + ".initial",
                       "initial value of " + p.key + " is outside its bounds");
    const bool log = p.scale == Scale::kLog || (p.scale == Scale::kAuto && IsLogByDefault(p.key));
    if (log && p.lower <= 0)
      throw InputError(path, where + ".lower",
                       "a log-scaled parameter needs a positive lower bound (" + p.key + ")");
    if (p.prior_mean.has_value() != p.prior_sd.has_value())
      throw InputError(path, where + ".prior_sd", "a prior needs both prior_mean and prior_sd");
  }
  for (const TraceSpec& t : spec.traces) {
    for (const ChannelMap& c : t.channels) {
      for (const Nuisance* n : {&c.offset, &c.gain}) {
        if (!(n->lower <= n->initial && n->initial <= n->upper))
          throw InputError(path, "trace.channel." + c.column,
                           "a sensor nuisance initial value is outside its bounds");
        if (n->fit && !(n->lower < n->upper))
          throw InputError(path, "trace.channel." + c.column,
                           "lower bound must be below the upper bound");
      }
    }
  }
  return spec;
}

std::string CalibrationReference() {
  std::ostringstream out;
  out << CalibrationSpecSchema().Reference(CalibrationSpec{});
  return out.str();
}

std::string CalibrationReferenceDocument() {
  return "# Calibration spec reference\n\n"
         "Generated by `wheeltrack config-reference --calibration` from the declarations in "
         "`calibration/core/spec.cc`; a test checks that this file matches them. A spec is a "
         "TOML file; `[[parameter]]`, `[[trace]]` (with `[[trace.channel]]`), `[[target]]`, "
         "`[[frf]]` and `[[decay_rate]]` are arrays of tables. See docs/calibration.md for the "
         "method.\n\n" +
         CalibrationReference();
}

}  // namespace wt::calib
