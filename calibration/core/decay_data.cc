#include "core/decay_data.h"

#include <cmath>
#include <iostream>

#include "base/errors.h"
#include "base/format.h"
#include "frequency/decay_rate.h"
#include "io/frf_csv.h"
#include "model/track_at_rest.h"

namespace wt::calib {
namespace {

// A measured band centre matches a nominal one-third-octave centre within this relative
// difference (files round the nominal centres, e.g. 31.5 or 31.6).
constexpr double kCentreMatch = 0.01;
// EN 15461's bands; above them the Euler-Bernoulli rail is not a model of the track.
constexpr double kLowestBandHz = 100.0, kHighestBandHz = 5000.0;

DecayRateOptions OptionsOf(const DecayRateSpec& spec, const std::vector<double>& centres) {
  DecayRateOptions options;
  options.positions_m = spec.positions_m;
  options.from_hz = centres.front() * (1 - kCentreMatch);
  options.to_hz = centres.back() * (1 + kCentreMatch);
  return options;
}

// The model's decay rate at each centre of `centres` from TrackDecayRate's bands.
std::vector<double> AtCentres(const std::vector<DecayRateBand>& bands,
                              const std::vector<double>& centres) {
  std::vector<double> values;
  size_t b = 0;
  for (double centre : centres) {
    while (b < bands.size() && std::abs(bands[b].centre_hz / centre - 1) > kCentreMatch) ++b;
    values.push_back(b < bands.size() ? bands[b].decay_db_per_m : NAN);
  }
  return values;
}

// A measured EN 15461 decay rate sums positions out to 66 spans; a base case whose rail ends
// before that gives the model's sum over fewer positions, which overstates the decay (by 3 % at
// 800 Hz, 8 % at 1.25 kHz and up to 79 % near the pinned-pinned band on the paper's 16 m track
// against a 141-sleeper one). Said on stderr at load; positions_m or a longer track avoid it.
void WarnIfTruncated(const TrackFrequencyResponse& response, const TrackPoint& excite,
                     const DecayRateSpec& spec, const std::string& where) {
  if (!spec.positions_m.empty()) return;
  const TrackModel& track = response.track();
  const double span = track.track_params().sleeper_spacing;
  const double room = track.rail_length() - PositionOf(track, excite);
  const size_t fit = StandardDecayPositions(span, room).size();
  const size_t all = StandardDecayPositions(span, INFINITY).size();
  if (fit < all)
    std::cerr << "calibrate: warning: " << where << ": only " << fit << " of the " << all
              << " standard decay positions fit on the base case's rail (to "
              << FormatSignificant(room, 3)
              << " m): the model's decay rate sums fewer positions than a measurement to 66 "
                 "spans and overstates the decay; give positions_m (the measurement's) or a "
                 "longer base track\n";
}

}  // namespace

DecayRateMeasurements::DecayRateMeasurements(const std::vector<DecayRateSpec>& entries,
                                             const std::string& source, const Case& base)
    : source_(source) {
  if (entries.empty()) return;
  const TrackFrequencyResponse response(base.rail, base.track);
  for (size_t i = 0; i < entries.size(); ++i) {
    const DecayRateSpec& spec = entries[i];
    const std::string where = "decay_rate[" + std::to_string(i) + "]";
    for (size_t j = 0; j < i; ++j)
      if (entries[j].file == spec.file && entries[j].excite == spec.excite)
        throw InputError(source, where,
                         "repeats decay_rate[" + std::to_string(j) + "] (" + spec.file + " at " +
                             spec.excite + "): the same data would count twice");
    const DecayRateTable table = ReadDecayRateCsv(spec.file);
    Entry e;
    e.spec = spec;
    try {
      e.excite = ParseTrackPoint(spec.excite, source);
    } catch (const InputError& error) {
      throw InputError(source, where + ".excite", "'" + spec.excite + "': " + error.reason());
    }
    const double lo = spec.band_hz.empty() ? 0.0 : spec.band_hz[0];
    const double hi = spec.band_hz.empty() ? INFINITY : spec.band_hz[1];
    for (size_t k = 0; k < table.centre_hz.size(); ++k) {
      if (table.centre_hz[k] < lo || table.centre_hz[k] > hi) continue;
      if (table.centre_hz[k] < kLowestBandHz * (1 - kCentreMatch) ||
          table.centre_hz[k] > kHighestBandHz * (1 + kCentreMatch))
        throw InputError(source, where,
                         spec.file + ": the band at " + FormatShortest(table.centre_hz[k]) +
                             " Hz is outside EN 15461's 100 Hz .. 5 kHz (narrow band_hz to leave "
                             "it out)");
      e.centre_hz.push_back(table.centre_hz[k]);
      e.measured.push_back(table.decay_db_per_m[k]);
    }
    if (e.centre_hz.empty())
      throw InputError(source, where + ".band_hz",
                       "no band of " + spec.file + " has its centre in [" + FormatShortest(lo) +
                           ", " + FormatShortest(hi) + "] Hz");
    std::vector<double> model;
    try {
      model = AtCentres(TrackDecayRate(response, e.excite, OptionsOf(spec, e.centre_hz), source),
                        e.centre_hz);
    } catch (const InputError& error) {
      throw InputError(source, where, error.where() + ": " + error.reason());
    }
    for (size_t k = 0; k < model.size(); ++k)
      if (!std::isfinite(model[k]))
        throw InputError(source, where,
                         spec.file + ": " + FormatShortest(e.centre_hz[k]) +
                             " Hz is not a one-third-octave band centre (IEC 61260)");
    WarnIfTruncated(response, e.excite, spec, where);
    e.scale = spec.noise_sd > 0 ? 1.0 / spec.noise_sd : spec.weight;
    num_residuals_ += static_cast<int>(e.centre_hz.size());
    entries_.push_back(std::move(e));
  }
}

std::vector<char> DecayRateMeasurements::StatedRows() const {
  std::vector<char> rows;
  for (const Entry& e : entries_)
    rows.insert(rows.end(), e.centre_hz.size(), e.spec.noise_sd > 0 ? 1 : 0);
  return rows;
}

std::vector<std::string> DecayRateMeasurements::WeightedEntries() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < entries_.size(); ++i)
    if (!(entries_[i].spec.noise_sd > 0)) names.push_back("decay_rate[" + std::to_string(i) + "]");
  return names;
}

std::vector<std::vector<double>> DecayRateMeasurements::Compute(const Case& c) const {
  std::vector<std::vector<double>> model;
  if (entries_.empty()) return model;
  // Nonlinear supports: the track of small motions about its rest state (model/track_at_rest.h).
  const TrackFrequencyResponse response(
      c.rail, SolveTrackAtRest(c.rail, c.track, c.simulation.gravity).linearized);
  for (const Entry& e : entries_)
    model.push_back(AtCentres(
        TrackDecayRate(response, e.excite, OptionsOf(e.spec, e.centre_hz), source_), e.centre_hz));
  return model;
}

void DecayRateMeasurements::Residuals(const std::vector<std::vector<double>>& model,
                                      std::span<double> rows) const {
  size_t row = 0;
  for (size_t i = 0; i < entries_.size(); ++i)
    for (size_t k = 0; k < entries_[i].centre_hz.size(); ++k)
      rows[row++] = (model[i][k] - entries_[i].measured[k]) * entries_[i].scale;
}

std::vector<FittedDecayRate> DecayRateMeasurements::Fitted(
    const std::vector<std::vector<double>>& model) const {
  std::vector<FittedDecayRate> result;
  for (size_t i = 0; i < entries_.size(); ++i)
    result.push_back({"decay" + std::to_string(i + 1), entries_[i].excite.id(),
                      entries_[i].centre_hz, entries_[i].measured, model[i]});
  return result;
}

}  // namespace wt::calib
