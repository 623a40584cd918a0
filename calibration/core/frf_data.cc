#include "core/frf_data.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "base/format.h"
#include "io/frf_csv.h"
#include "io/measured_file.h"
#include "model/track_at_rest.h"

namespace wt::calib {
namespace {

constexpr double kPi = 3.14159265358979323846;

FrfQuantity QuantityOfUnit(const std::string& unit) {
  if (unit == kFrfUnits[1]) return FrfQuantity::kMobility;
  if (unit == kFrfUnits[2]) return FrfQuantity::kAccelerance;
  return FrfQuantity::kReceptance;
}

// The phase difference a - b (rad) in (-pi, pi].
double WrappedDifference(double a, double b) {
  double d = std::remainder(a - b, 2 * kPi);
  if (d <= -kPi) d += 2 * kPi;
  return d;
}

// A column named as a track point (what receptance, hammer and synth write) is the response at
// that point: fitting it as another point's is a mix-up, not a model.
void CheckColumnNamesResponse(const std::string& column, const TrackPoint& respond,
                              const std::string& source, const std::string& where) {
  TrackPoint named;
  try {
    named = ParseTrackPoint(column);
  } catch (const InputError&) {
    return;  // a user's own name: nothing to compare
  }
  if (named.id() != respond.id())
    throw InputError(source, where + ".respond",
                     "'" + respond.id() + "', but the column '" + column + "' is the response at " +
                         named.id() + " (a column named as a track point must be that response)");
}

}  // namespace

FrfMeasurements::FrfMeasurements(const std::vector<FrfSpec>& entries, const std::string& source,
                                 const Case& base)
    : source_(source) {
  if (entries.empty()) return;
  const TrackFrequencyResponse response(base.rail, base.track);
  for (size_t i = 0; i < entries.size(); ++i) {
    const FrfSpec& spec = entries[i];
    const std::string where = "frf[" + std::to_string(i) + "]";
    const FrfTable table = ReadMeasuredFrf(FrfRequestOf(spec));
    const FrfSeries* series = nullptr;
    if (spec.column.empty()) {
      if (table.series.size() != 1)
        throw InputError(source, where + ".column",
                         spec.file + " holds " + std::to_string(table.series.size()) +
                             " FRFs: name the one to fit (column = \"" + table.series[0].id +
                             "\", ...)");
      series = &table.series[0];
    } else if (!(series = table.Find(spec.column))) {
      throw InputError(source, where + ".column",
                       spec.file + " has no FRF '" + spec.column + "' (no " + spec.column +
                           ".real/.imag or .magnitude/.phase columns)");
    }
    Entry e;
    e.spec = spec;
    e.id = series->id;
    e.unit = series->unit;
    e.quantity = QuantityOfUnit(e.unit);
    TrackPoint excite, respond;
    for (auto [text, point, key] : {std::tuple{&spec.excite, &excite, ".excite"},
                                    std::tuple{&spec.respond, &respond, ".respond"}}) {
      try {
        *point = ParseTrackPoint(*text, source);
        WeightsOf(response.track(), *point, source);
      } catch (const InputError& error) {
        throw InputError(source, where + key, "'" + *text + "': " + error.reason());
      }
    }
    CheckColumnNamesResponse(series->id, respond, source, where);
    for (size_t j = 0; j < i; ++j)
      if (entries[j].file == spec.file && entries_[j].id == series->id &&
          entries[j].excite == spec.excite && entries[j].respond == spec.respond)
        throw InputError(source, where,
                         "repeats frf[" + std::to_string(j) + "] (" + spec.file + ", " +
                             series->id + "): the same data would count twice");
    const double lo = spec.band_hz.empty() ? 0.0 : spec.band_hz[0];
    const double hi = spec.band_hz.empty() ? INFINITY : spec.band_hz[1];
    for (size_t k = 0; k < table.frequency_hz.size(); ++k) {
      const double f = table.frequency_hz[k];
      if (f < lo || f > hi) continue;
      const std::complex<double> m = series->values[k];
      if (!(std::abs(m) > 0))
        throw InputError(source, where,
                         spec.file + ": the FRF is zero at " + FormatShortest(f) +
                             " Hz (its logarithm is undefined)");
      e.frequency_hz.push_back(f);
      e.measured.push_back(m);
      const std::complex<double> receptance = ToReceptance(m, f, e.quantity);
      e.log_measured_magnitude.push_back(std::log(std::abs(receptance)));
      e.measured_phase.push_back(std::arg(receptance));
    }
    if (e.frequency_hz.empty())
      throw InputError(source, where + ".band_hz",
                       "no frequency of " + spec.file + " lies in the band [" + FormatShortest(lo) +
                           ", " + FormatShortest(hi) + "] Hz");
    const bool stated = spec.noise_sd > 0;
    e.scale = stated ? 1.0 / spec.noise_sd : spec.weight;
    e.phase_scale = stated ? 1.0 / (spec.phase_noise_deg * kPi / 180.0) : spec.weight;
    e.rows_per_frequency = spec.residual == FrfResidual::kLogMagnitude ? 1 : 2;
    num_residuals_ += e.rows_per_frequency * static_cast<int>(e.frequency_hz.size());
    // The excitation group: one solve per frequency for all of its responses.
    auto group = std::find_if(groups_.begin(), groups_.end(),
                              [&](const Group& g) { return g.excite.id() == excite.id(); });
    if (group == groups_.end()) group = groups_.insert(groups_.end(), Group{excite, {}, {}});
    e.group = static_cast<int>(group - groups_.begin());
    e.response = static_cast<int>(group->responses.size());
    group->responses.push_back(respond);
    group->frequency_hz.insert(group->frequency_hz.end(), e.frequency_hz.begin(),
                               e.frequency_hz.end());
    entries_.push_back(std::move(e));
  }
  for (Group& g : groups_) {
    std::sort(g.frequency_hz.begin(), g.frequency_hz.end());
    g.frequency_hz.erase(std::unique(g.frequency_hz.begin(), g.frequency_hz.end()),
                         g.frequency_hz.end());
  }
  for (Entry& e : entries_) {
    const std::vector<double>& all = groups_[e.group].frequency_hz;
    for (double f : e.frequency_hz)
      e.group_rows.push_back(
          static_cast<int>(std::lower_bound(all.begin(), all.end(), f) - all.begin()));
  }
}

std::vector<char> FrfMeasurements::StatedRows() const {
  std::vector<char> rows;
  for (const Entry& e : entries_)
    rows.insert(rows.end(), e.rows_per_frequency * e.frequency_hz.size(),
                e.spec.noise_sd > 0 ? 1 : 0);
  return rows;
}

std::vector<std::string> FrfMeasurements::WeightedEntries() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < entries_.size(); ++i)
    if (!(entries_[i].spec.noise_sd > 0)) names.push_back("frf[" + std::to_string(i) + "]");
  return names;
}

std::vector<Eigen::MatrixXcd> FrfMeasurements::Compute(const Case& c) const {
  std::vector<Eigen::MatrixXcd> model;
  if (entries_.empty()) return model;
  // Nonlinear supports: the track of small motions about its rest state (model/track_at_rest.h).
  const TrackFrequencyResponse response(
      c.rail, SolveTrackAtRest(c.rail, c.track, c.simulation.gravity).linearized);
  for (const Group& g : groups_)
    model.push_back(response.Receptance(g.excite, g.responses, g.frequency_hz, source_));
  return model;
}

void FrfMeasurements::EntryResiduals(const Entry& e, const Eigen::MatrixXcd& model,
                                     std::span<double> rows) const {
  size_t row = 0;
  for (size_t k = 0; k < e.frequency_hz.size(); ++k) {
    const std::complex<double> h = model(e.group_rows[k], e.response);
    switch (e.spec.residual) {
      case FrfResidual::kLogMagnitude:
        rows[row++] = (std::log(std::abs(h)) - e.log_measured_magnitude[k]) * e.scale;
        break;
      case FrfResidual::kComplex: {
        const std::complex<double> m = ToReceptance(e.measured[k], e.frequency_hz[k], e.quantity);
        const std::complex<double> d = (h - m) * (e.scale / std::abs(m));
        rows[row++] = d.real();
        rows[row++] = d.imag();
        break;
      }
      case FrfResidual::kMagnitudePhase:
        rows[row++] = (std::log(std::abs(h)) - e.log_measured_magnitude[k]) * e.scale;
        rows[row++] = WrappedDifference(std::arg(h), e.measured_phase[k]) * e.phase_scale;
        break;
    }
  }
}

void FrfMeasurements::Residuals(const std::vector<Eigen::MatrixXcd>& model,
                                std::span<double> rows) const {
  size_t row = 0;
  for (const Entry& e : entries_) {
    const size_t n = e.rows_per_frequency * e.frequency_hz.size();
    EntryResiduals(e, model[e.group], rows.subspan(row, n));
    row += n;
  }
}

std::vector<FittedFrf> FrfMeasurements::Fitted(const std::vector<Eigen::MatrixXcd>& model) const {
  std::vector<FittedFrf> result;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    FittedFrf f;
    f.name = "frf" + std::to_string(i + 1);
    f.id = e.id;
    f.unit = e.unit;
    f.excite = groups_[e.group].excite.id();
    f.respond = groups_[e.group].responses[e.response].id();
    f.frequency_hz = e.frequency_hz;
    f.measured = e.measured;
    for (size_t k = 0; k < e.frequency_hz.size(); ++k)
      f.fitted.push_back(FromReceptance(model[e.group](e.group_rows[k], e.response),
                                        e.frequency_hz[k], e.quantity));
    f.residual.resize(e.rows_per_frequency * e.frequency_hz.size());
    EntryResiduals(e, model[e.group], f.residual);
    result.push_back(std::move(f));
  }
  return result;
}

}  // namespace wt::calib
