#include "core/problem.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <set>
#include <thread>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "core/sensors.h"
#include "model/case_io.h"
#include "post/filters.h"

namespace wt::calib {
namespace {

constexpr double kStandardGravity = 9.81;  // m/s^2, the "g" of traces and targets
// A zone widened for a fitted flat length reaches 5 % past the flat's corners, so that both
// corners lie inside it rather than on its edge.
constexpr double kFlatZoneMargin = 1.05;
constexpr const char* kFlatLengthKey = "wheel.defect.length";

std::string Exact(double x) { return FormatShortest(x); }

// Keeps the samples of a channel whose model time (measured time + offset) can lie in the
// simulated window [0, duration] at some offset the bounds allow: the others are compared with the
// model's end values at every offset, whatever the parameters, and only cost memory and time (a
// trace 3000 x longer than the run). Warns on stderr when that drops more than half of the samples.
void KeepSamplesInReach(const ChannelMap& map, const std::string& file, double duration,
                        std::vector<double>& time, std::vector<double>& values) {
  const double lo = map.offset.fit ? map.offset.lower : map.offset.initial;
  const double hi = map.offset.fit ? map.offset.upper : map.offset.initial;
  const double from = -hi, to = duration - lo;  // model time t + offset in [0, duration]
  const auto first = std::lower_bound(time.begin(), time.end(), from);
  const auto last = std::upper_bound(first, time.end(), to);
  const size_t begin = static_cast<size_t>(first - time.begin());
  const size_t end = static_cast<size_t>(last - time.begin());
  const size_t total = time.size(), kept = end - begin;
  const std::string reach = " samples lie outside the simulated window [0, " + Exact(duration) +
                            "] s at every offset in [" + Exact(lo) + ", " + Exact(hi) + "] s";
  if (kept < 2)
    throw InputError(file, map.column,
                     std::to_string(total - kept) + " of " + std::to_string(total) + reach +
                         ": fewer than 2 remain to fit (model time = measured time + offset)");
  if (kept == total) return;
  if (2 * kept < total)
    std::cerr << "wheeltrack: warning: " << file << ": " << map.column << ": " << total - kept
              << " of " << total << reach << "; only the " << kept
              << " in reach are fitted (and written to fitted_" << map.column << ".csv)\n";
  time.erase(last, time.end());
  time.erase(time.begin(), time.begin() + static_cast<std::ptrdiff_t>(begin));
  values.erase(values.begin() + static_cast<std::ptrdiff_t>(end), values.end());
  values.erase(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(begin));
  time.shrink_to_fit();
  values.shrink_to_fit();
}

}  // namespace

CalibrationProblem::CalibrationProblem(CalibrationSpec spec) : spec_(std::move(spec)) {
  LoadBaseCase();
  AddModelParameters();
  for (const TraceSpec& t : spec_.traces) traces_.push_back(ReadMeasuredTrace(TraceRequestOf(t)));
  for (size_t ti = 0; ti < spec_.traces.size(); ++ti)
    for (const ChannelMap& map : spec_.traces[ti].channels) AddChannel(traces_[ti], map);
  traces_.clear();  // each channel keeps its samples in reach of the window (channels_)
  traces_.shrink_to_fit();
  for (const Target& t : spec_.targets) {
    if (t.kind == TargetKind::kMaxAccelG) {
      const auto& names = base_case_.vehicle.names;
      if (std::find(names.begin(), names.end(), t.mass) == names.end())
        throw InputError(spec_.source, "target.mass", "no vehicle mass named '" + t.mass + "'");
    }
  }
  int priors = 0;
  for (const FreeParameter& p : spec_.parameters) priors += p.prior_mean.has_value();
  num_residuals_ = num_trace_residuals_ + static_cast<int>(spec_.targets.size()) + priors;
  for (const ChannelData& c : channels_) {
    stated_sd_rows_.insert(stated_sd_rows_.end(), c.time.size(), c.map->noise_sd > 0 ? 1 : 0);
    if (!(c.map->noise_sd > 0)) weighted_channels_.push_back(c.map->column);
  }
  stated_sd_rows_.resize(num_residuals_, 1);  // targets and priors: each has its sd
  LoadFrequencyData();
  // Under MPI one thread per rank (the usual layout: one rank per core).
  threads_ = spec_.optimizer.threads > 0 ? spec_.optimizer.threads
             : ExecutorIsDistributed()
                 ? 1
                 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (num_parameters() == 0)  // LoadCalibrationSpec refuses such a spec; a spec built in code
    throw InputError(spec_.source, "parameter",
                     "nothing to fit: no [[parameter]] and no channel with offset.fit or "
                     "gain.fit = true");
  if (num_residuals_ < num_parameters())
    throw InputError(spec_.source, "parameter",
                     std::to_string(num_parameters()) + " free parameters but only " +
                         std::to_string(num_residuals_) + " residuals");
}

void CalibrationProblem::LoadBaseCase() {
  base_doc_ = ReadTomlFile(spec_.base_case);
  for (const std::string& o : spec_.set) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(spec_.source, "set", "'" + o + "': expected KEY=VALUE");
    SetCaseValue(base_doc_, o.substr(0, eq), o.substr(eq + 1), spec_.source + ": set");
  }
  // Free model parameters: each key must exist and take a real value; the base case is
  // loaded and fully validated once, with all of them at their initial values. Evaluations
  // then edit its typed fields (slots_) and check only the rules those concern.
  toml::table initial_doc = base_doc_;
  for (size_t i = 0; i < spec_.parameters.size(); ++i) {
    const FreeParameter& p = spec_.parameters[i];
    const std::string where = "parameter[" + std::to_string(i) + "].key";
    const std::string base_key = p.key.substr(0, p.key.find('['));
    const auto* field = CaseSchema().Find(base_key);
    if (!IsSleeperOverrideKey(p.key) &&
        (!field || (field->kind != "real" && field->kind != "real list")))
      throw InputError(spec_.source, where,
                       "'" + p.key + "' is not a real-valued case key" +
                           (field ? " (it is a " + field->kind + ")" : ""));
    try {
      SetCaseValue(initial_doc, p.key, Exact(p.initial), spec_.source);
    } catch (const InputError& e) {
      throw InputError(spec_.source, where, "'" + p.key + "' cannot be set: " + e.reason());
    }
  }
  WidenZoneForInitialFlat(initial_doc);
  base_case_ = CaseFromToml(initial_doc, spec_.base_case);
  for (const FreeParameter& p : spec_.parameters) {
    changed_paths_.push_back(p.key);
    if (IsSleeperOverrideKey(p.key)) {
      std::optional<ParameterSlot> slot = SleeperOverrideSlot(p.key, base_case_);
      if (!slot)
        throw InputError(spec_.source, p.key, "the sleeper override does not set this value");
      slots_.push_back(std::move(*slot));
      continue;
    }
    const std::optional<Schema<Case>::RealSlot> slot = CaseSchema().FindReal(p.key);
    // The key decoded into the case above, so it names a real value the case has.
    WT_CHECK(slot && slot->In(base_case_) != nullptr, "a free parameter without its case value");
    slots_.push_back(
        [slot = *slot](Case& c, double v, const std::string& source) { slot.Set(c, v, source); });
  }
  CheckFlatLengthZone();
}

void CalibrationProblem::WidenZoneForInitialFlat(toml::table& doc) const {
  // WidenZoneForFlat, applied to the tree of the initial values before it is decoded and
  // validated: a flat that starts longer than the base case's zone allows is not an error.
  for (const FreeParameter& p : spec_.parameters) {
    if (p.key != kFlatLengthKey) continue;
    const Case defaults;
    const double zone = doc.at_path("contact.zone_half_width")
                            .value<double>()
                            .value_or(defaults.contact.zone_half_width);
    if (zone < 0.5 * p.initial)
      SetCaseValue(doc, "contact.zone_half_width", Exact(kFlatZoneMargin * 0.5 * p.initial),
                   spec_.source);
  }
}

void CalibrationProblem::WidenZoneForFlat(Case& c) const {
  // The rule of case_validation.cc: a flat's corners must both fit in the contact zone.
  const bool flat =
      c.wheel.defect.type != DefectType::kNone && c.wheel.defect.type != DefectType::kTable;
  if (flat_length_parameter_ < 0 || !flat || c.contact.model == ContactModel::kPoint) return;
  const double half_length = 0.5 * c.wheel.defect.length;
  if (c.contact.zone_half_width < half_length)
    c.contact.zone_half_width = kFlatZoneMargin * half_length;
}

void CalibrationProblem::CheckFlatLengthZone() {
  for (size_t i = 0; i < spec_.parameters.size(); ++i)
    if (spec_.parameters[i].key == kFlatLengthKey) flat_length_parameter_ = static_cast<int>(i);
  if (flat_length_parameter_ < 0) return;
  changed_paths_.push_back("contact.zone_half_width");
  // The widest zone the fit can ask for (the length at its upper bound) must be one the case
  // takes: on the modelled rail, below the wheel radius, within the contact solve's elements.
  const FreeParameter& p = spec_.parameters[flat_length_parameter_];
  Case widest = base_case_;
  try {
    slots_[flat_length_parameter_](widest, p.upper, spec_.base_case);
    WidenZoneForFlat(widest);
    ValidateChangedFields(widest, changed_paths_, spec_.base_case);
  } catch (const InputError& e) {
    throw InputError(
        spec_.source, "parameter[" + std::to_string(flat_length_parameter_) + "].upper",
        "a flat length of " + Exact(p.upper) + " m needs contact.zone_half_width = " +
            Exact(std::max(base_case_.contact.zone_half_width, kFlatZoneMargin * 0.5 * p.upper)) +
            " m (the zone follows the fitted length), which the case does not "
            "allow: " +
            e.reason());
  }
}

void CalibrationProblem::AddModelParameters() {
  for (size_t i = 0; i < spec_.parameters.size(); ++i) {
    const FreeParameter& p = spec_.parameters[i];
    ParameterInfo info;
    info.kind = ParameterInfo::Kind::kModel;
    info.name = p.key;
    info.log = p.scale == Scale::kLog || (p.scale == Scale::kAuto && IsLogByDefault(p.key));
    info.lower = info.log ? std::log(p.lower) : p.lower;
    info.upper = info.log ? std::log(p.upper) : p.upper;
    info.initial = info.log ? std::log(p.initial) : p.initial;
    info.allow_at_bound = p.allow_at_bound;
    model_parameter_index_.push_back(static_cast<int>(parameters_.size()));
    parameters_.push_back(info);
  }
}

void CalibrationProblem::AddChannel(const Trace& trace, const ChannelMap& map) {
  const double duration = base_case_.simulation.duration;
  const double model_rate = 1.0 / base_case_.simulation.time_step;
  const TraceChannel* column = trace.Find(map.column);
  if (!column)
    throw InputError(trace.file, map.column, "the trace has no channel '" + map.column + "'");
  const std::string expected = UnitOf(map.output);
  double unit_factor = 1.0;
  if (column->unit == "g" && expected == "m/s^2") {
    unit_factor = kStandardGravity;
  } else if (column->unit != expected) {
    throw InputError(trace.file, map.column,
                     "unit '" + column->unit + "' does not match the mapped output, which is in " +
                         expected + (expected == "m/s^2" ? " (or g)" : ""));
  }
  ChannelData c;
  c.map = &map;
  c.unit = column->unit;
  c.time = trace.time;
  c.values = column->values;
  for (double& v : c.values) v *= unit_factor;
  const double span = trace.time.back() - trace.time.front();
  if (span < 0.9 * duration - 1e-12)
    throw InputError(trace.file, map.column,
                     "the trace covers " + Exact(span) + " s, shorter than the simulated window " +
                         Exact(duration) + " s");
  const double rate = (trace.time.size() - 1) / span;
  c.rate_hz = rate;
  c.cutoff_hz = map.lowpass_hz > 0 ? map.lowpass_hz : 0.4 * rate;
  if (c.cutoff_hz >= 0.5 * model_rate)
    throw InputError(spec_.source, "trace.channel.lowpass_hz",
                     "cut-off above the model's Nyquist frequency");
  c.scale = map.noise_sd > 0 ? 1.0 / (map.noise_sd * unit_factor) : map.weight / unit_factor;
  const int channel = static_cast<int>(channels_.size());
  if (map.offset.fit) {
    c.offset_index = static_cast<int>(parameters_.size());
    const double origin = map.offset.initial;
    parameters_.push_back({ParameterInfo::Kind::kOffset, map.column + ".offset", false,
                           map.offset.lower - origin, map.offset.upper - origin, 0.0, channel,
                           map.offset.allow_at_bound, origin});
  }
  if (map.gain.fit) {
    c.gain_index = static_cast<int>(parameters_.size());
    parameters_.push_back({ParameterInfo::Kind::kGain, map.column + ".gain", false, map.gain.lower,
                           map.gain.upper, map.gain.initial, channel, map.gain.allow_at_bound});
  }
  CheckMapping(map);
  CheckWindow(trace, map);
  KeepSamplesInReach(map, trace.file, duration, c.time, c.values);
  num_trace_residuals_ += static_cast<int>(c.time.size());
  channels_.push_back(std::move(c));
}

std::vector<double> CalibrationProblem::InitialPoint() const {
  std::vector<double> u;
  for (const ParameterInfo& p : parameters_) u.push_back(p.initial);
  return u;
}

double CalibrationProblem::ToPhysical(int i, double u) const {
  return parameters_[i].log ? std::exp(u) : u + parameters_[i].origin;
}

double CalibrationProblem::ToScaled(int i, double x) const {
  return parameters_[i].log ? std::log(x) : x - parameters_[i].origin;
}

std::vector<double> CalibrationProblem::ModelValues(std::span<const double> u) const {
  std::vector<double> values;
  for (int index : model_parameter_index_) values.push_back(ToPhysical(index, u[index]));
  return values;
}

toml::table CalibrationProblem::CaseTableAt(std::span<const double> u) const {
  toml::table doc = base_doc_;
  const std::vector<double> values = ModelValues(u);
  for (size_t i = 0; i < values.size(); ++i)
    SetCaseValue(doc, spec_.parameters[i].key, Exact(values[i]), spec_.source);
  return doc;
}

CalibrationSpec CalibrationProblem::SpecAt(std::span<const double> u) const {
  CalibrationSpec spec = spec_;
  auto at = [&](int index, double lower, double upper) {
    return std::clamp(ToPhysical(index, u[index]), lower, upper);
  };
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    FreeParameter& p = spec.parameters[i];
    p.initial = at(model_parameter_index_[i], p.lower, p.upper);
  }
  // channels_ follow the spec's traces and channels in order (the constructor's loops).
  size_t k = 0;
  for (TraceSpec& t : spec.traces) {
    for (ChannelMap& map : t.channels) {
      const ChannelData& c = channels_[k++];
      if (c.offset_index >= 0) {
        map.offset.initial = at(c.offset_index, map.offset.lower, map.offset.upper);
        map.align_offset = false;  // already aligned by this fit
      }
      if (c.gain_index >= 0) map.gain.initial = at(c.gain_index, map.gain.lower, map.gain.upper);
    }
  }
  return spec;
}

Case CalibrationProblem::CaseAt(std::span<const double> u) const {
  return CaseWith(ModelValues(u));
}

Case CalibrationProblem::CaseWith(const std::vector<double>& model_values) const {
  Case c = base_case_;
  for (size_t i = 0; i < model_values.size(); ++i) slots_[i](c, model_values[i], spec_.base_case);
  WidenZoneForFlat(c);
  ValidateChangedFields(c, changed_paths_, spec_.base_case);
  return c;
}

std::shared_ptr<const CalibrationProblem::ModelOutputs> CalibrationProblem::ComputeModel(
    const std::vector<double>& model_values) const {
  auto out = std::make_shared<ModelOutputs>();
  try {
    const Case c = CaseWith(model_values);
    if (needs_simulation_) {
      std::vector<SensorRequest> requests;
      for (const ChannelData& ch : channels_) requests.push_back({*ch.map, ch.cutoff_hz});
      SensorSeries series = SimulateSensors(c, requests);
      out->summary = std::move(series.summary);
      out->time = std::move(series.time);
      out->channel = std::move(series.channel);
    }
    if (frfs_) out->frf = frfs_->Compute(c);
    if (decays_) out->decay = decays_->Compute(c);
    out->ok = true;
  } catch (const Interrupted&) {
    out->ok = false;
    out->error = "interrupted";
    out->interrupted = true;  // not cached: the same point may be evaluated again
  } catch (const std::exception& e) {
    out->ok = false;
    out->error = e.what();
  }
  return out;
}

std::shared_ptr<const CalibrationProblem::ModelOutputs> CalibrationProblem::RunModel(
    const std::vector<double>& model_values) const {
  bool noted = false;  // run elsewhere and counted then: the serial run had it cached here
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(model_values);
    if (keep_model_runs_ && it != cache_.end() && !it->second->remote)
      model_runs_.push_back({model_values, it->second->ok, false, it->second->error});
    if (it != cache_.end() && !it->second->remote) return it->second;
    noted = it != cache_.end();
  }
  std::shared_ptr<const ModelOutputs> out = ComputeModel(model_values);
  std::lock_guard<std::mutex> lock(mutex_);
  if (keep_model_runs_)
    model_runs_.push_back({model_values, out->ok, out->interrupted, out->error});
  if (out->interrupted) return out;
  if (noted) {
    auto it = cache_.find(model_values);
    if (it != cache_.end()) it->second = out;  // in place: the cache's order stays the serial one
    return out;
  }
  CountAndCacheRun(model_values, out);
  return out;
}

void CalibrationProblem::CountAndCacheRun(const std::vector<double>& model_values,
                                          std::shared_ptr<const ModelOutputs> run) const {
  ++simulations_;
  if (!run->ok) ++failed_simulations_;
  if (cache_.size() >= kCacheSize && !cache_order_.empty()) {
    cache_.erase(cache_order_.front());
    cache_order_.erase(cache_order_.begin());
  }
  if (cache_.emplace(model_values, std::move(run)).second) cache_order_.push_back(model_values);
}

void CalibrationProblem::Record(std::span<const double> u, double cost, const std::string& status,
                                double wall, const char* purpose) const {
  EvaluationRecord r;
  for (int i = 0; i < num_parameters(); ++i) r.physical.push_back(ToPhysical(i, u[i]));
  r.cost = cost;
  r.status = status;
  r.wall_s = wall;
  r.purpose = purpose;
  std::lock_guard<std::mutex> lock(mutex_);
  r.index = static_cast<long>(log_.size());
  if (status != "ok") ++failures_;
  log_.push_back(std::move(r));
}

bool CalibrationProblem::Residuals(std::span<const double> u, std::span<double> residuals,
                                   std::string* error, const char* purpose, double band_hz) const {
  const auto start = std::chrono::steady_clock::now();
  std::string status;
  const double cost =
      Evaluate(u, residuals, band_hz, &CalibrationProblem::RunModel, &status, nullptr);
  Record(u, cost, status,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), purpose);
  if (status == "ok") return true;
  if (error) *error = status;
  return false;
}

double CalibrationProblem::Evaluate(std::span<const double> u, std::span<double> residuals,
                                    double band_hz, ModelRunner run, std::string* status,
                                    std::shared_ptr<const ModelOutputs>* model_used) const {
  for (int i = 0; i < num_parameters(); ++i) {
    if (!std::isfinite(u[i]) || u[i] < parameters_[i].lower - 1e-12 ||
        u[i] > parameters_[i].upper + 1e-12) {
      *status = parameters_[i].name + " is outside its bounds";
      return NAN;
    }
  }
  const std::shared_ptr<const ModelOutputs> model = (this->*run)(ModelValues(u));
  if (model_used) *model_used = model;
  if (!model->ok) {
    *status = model->error;
    return NAN;
  }
  int row = 0;
  std::vector<double> shifted;
  for (size_t k = 0; k < channels_.size(); ++k) {
    const ChannelData& c = channels_[k];
    const double offset =
        c.offset_index >= 0 ? ToPhysical(c.offset_index, u[c.offset_index]) : c.map->offset.initial;
    const double gain = c.gain_index >= 0 ? u[c.gain_index] : c.map->gain.initial;
    shifted.resize(c.time.size());
    for (size_t i = 0; i < c.time.size(); ++i) shifted[i] = c.time[i] + offset;
    std::vector<double> simulated = ResampleLinear(model->time, model->channel[k], shifted);
    if (band_hz > 0 && band_hz < c.cutoff_hz && band_hz < 0.45 * c.rate_hz) {
      simulated = LowPassZeroPhase(simulated, c.rate_hz, band_hz, 4, "band_hz");
      const std::vector<double>& measured = MeasuredInBand(k, band_hz);
      for (size_t i = 0; i < c.time.size(); ++i)
        residuals[row++] = (gain * simulated[i] - measured[i]) * c.scale;
      continue;
    }
    for (size_t i = 0; i < c.time.size(); ++i)
      residuals[row++] = (gain * simulated[i] - c.values[i]) * c.scale;
  }
  const RunSummary& s = model->summary;
  for (const Target& t : spec_.targets) {
    double value = NAN;
    std::string missing;
    switch (t.kind) {
      case TargetKind::kMaxAccelG:
        for (const MassPeak& m : s.accelerations)
          if (m.name == t.mass) value = m.max_abs_accel / kStandardGravity;
        break;
      case TargetKind::kImpactTime:
        if (t.index < static_cast<int>(s.impacts.size()))
          value = s.impacts[t.index].time_s;
        else
          missing = "the run has no impact number " + std::to_string(t.index);
        break;
      case TargetKind::kPeakForce:
        value = s.peak_force;
        break;
      case TargetKind::kContactLossDuration:
        if (t.index < static_cast<int>(s.contact_loss.size()))
          value = s.contact_loss[t.index].end_s - s.contact_loss[t.index].start_s;
        else
          value = 0.0;  // no flight: duration zero
        break;
    }
    if (!std::isfinite(value)) {
      *status = missing.empty() ? "a target could not be evaluated" : missing;
      return NAN;
    }
    residuals[row++] = (value - t.value) / t.sd;
  }
  for (size_t i = 0; i < spec_.parameters.size(); ++i) {
    const FreeParameter& p = spec_.parameters[i];
    if (!p.prior_mean) continue;
    const double x = ToPhysical(model_parameter_index_[i], u[model_parameter_index_[i]]);
    residuals[row++] = (x - *p.prior_mean) / *p.prior_sd;
  }
  FrequencyResiduals(*model, residuals.subspan(row));
  double cost = 0.0;
  for (double r : residuals) cost += 0.5 * r * r;
  *status = "ok";
  return cost;
}

const std::vector<double>& CalibrationProblem::MeasuredInBand(size_t channel,
                                                              double band_hz) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = band_measured_.find({channel, band_hz});
  if (it == band_measured_.end()) {
    const ChannelData& c = channels_[channel];
    it = band_measured_
             .emplace(std::make_pair(channel, band_hz),
                      LowPassZeroPhase(c.values, c.rate_hz, band_hz, 4, "band_hz"))
             .first;
  }
  return it->second;  // map nodes stay put: the reference outlives the lock
}

double CalibrationProblem::max_channel_cutoff_hz() const {
  double cutoff = 0.0;
  for (const ChannelData& c : channels_) cutoff = std::max(cutoff, c.cutoff_hz);
  return cutoff;
}

std::vector<FittedChannel> CalibrationProblem::FittedTraces(std::span<const double> u) const {
  std::vector<FittedChannel> result;
  const std::shared_ptr<const ModelOutputs> model = RunModel(ModelValues(u));
  if (!model->ok) return result;
  for (size_t k = 0; k < channels_.size(); ++k) {
    const ChannelData& c = channels_[k];
    const double offset =
        c.offset_index >= 0 ? ToPhysical(c.offset_index, u[c.offset_index]) : c.map->offset.initial;
    const double gain = c.gain_index >= 0 ? u[c.gain_index] : c.map->gain.initial;
    FittedChannel f;
    f.column = c.map->column;
    f.unit = UnitOf(c.map->output);
    f.time = c.time;
    f.measured = c.values;
    std::vector<double> shifted(c.time.size());
    for (size_t i = 0; i < c.time.size(); ++i) shifted[i] = c.time[i] + offset;
    f.simulated = ResampleLinear(model->time, model->channel[k], shifted);
    for (size_t i = 0; i < c.time.size(); ++i) {
      f.simulated[i] *= gain;
      f.residual.push_back((f.simulated[i] - f.measured[i]) * c.scale);
    }
    result.push_back(std::move(f));
  }
  return result;
}

RunSummary CalibrationProblem::SummaryAt(std::span<const double> u) const {
  return RunModel(ModelValues(u))->summary;
}

std::vector<EvaluationRecord> CalibrationProblem::evaluations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return log_;
}

long CalibrationProblem::failures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failures_;
}

long CalibrationProblem::simulations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return simulations_;
}

long CalibrationProblem::failed_simulations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failed_simulations_;
}

}  // namespace wt::calib
