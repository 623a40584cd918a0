// wheeltrack receptance CASE: the linear track's frequency response at a point force
// (src/frequency/frequency_response.h), its landmarks (frf_summary.h) and, with --decay-rate,
// the EN 15461 track decay rate (decay_rate.h), written to a staged run folder.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <thread>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "base/json.h"
#include "cli/frequency_commands.h"
#include "frequency/decay_rate.h"
#include "frequency/frequency_response.h"
#include "frequency/frf_summary.h"
#include "io/run_folder.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "model/track_at_rest.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// --threads 0: every core.
int ThreadsOf(const ReceptanceOptions& o) {
  return o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
}

// receptance.csv columns: per response <id>.real, .imag, .magnitude [U] and .phase [deg].
std::vector<Channel> FrfChannels(const std::vector<TrackPoint>& responses,
                                 const Eigen::MatrixXcd& h, const std::vector<double>& f,
                                 FrfQuantity quantity) {
  const std::string unit = std::string(FrfQuantityUnit(quantity));
  std::vector<Channel> channels;
  for (size_t r = 0; r < responses.size(); ++r) {
    const std::string id = responses[r].id();
    Channel re{id + ".real", unit, {}}, im{id + ".imag", unit, {}},
        magnitude{id + ".magnitude", unit, {}}, phase{id + ".phase", "deg", {}};
    for (size_t i = 0; i < f.size(); ++i) {
      const auto v = FromReceptance(h(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r)),
                                    f[i], quantity);
      re.values.push_back(v.real());
      im.values.push_back(v.imag());
      magnitude.values.push_back(std::abs(v));
      phase.values.push_back(std::arg(v) * 180.0 / std::numbers::pi);
    }
    for (Channel* c : {&re, &im, &magnitude, &phase}) channels.push_back(std::move(*c));
  }
  return channels;
}

Json LandmarkJson(const FrfLandmark& l) {
  if (!l.found) return Json();
  return {{"frequency_hz", l.frequency_hz},
          {"magnitude_m_per_n", l.magnitude_m_per_n},
          {"kind", l.anti_resonance ? "anti_resonance" : "peak"}};
}

Json PeaksJson(const FrfSummary& s) {
  Json pp = LandmarkJson(s.pinned_pinned);
  if (pp.is_null()) pp = Json::object();
  pp["position"] = s.pinned_pinned_position;
  pp["closed_form_hz"] = s.pinned_pinned_closed_form_hz;
  return {{"full_track", LandmarkJson(s.full_track)},
          {"pad_rail", LandmarkJson(s.pad_rail)},
          {"pinned_pinned", pp}};
}

struct DecayResult {
  std::vector<DecayRateBand> bands;
  std::vector<double> positions;
  size_t dropped = 0;  // EN 15461 positions beyond the rail's end
};

DecayResult DecayRate(const TrackFrequencyResponse& response, const TrackPoint& excite,
                      const ReceptanceOptions& o) {
  if (!excite.on_rail())
    throw InputError("--excite", excite.id(),
                     "--decay-rate needs a force on the rail (rail:node=N or rail:x=X)");
  DecayResult result;
  const TrackModel& track = response.track();
  const double room = track.rail_length() - PositionOf(track, excite);
  const double span = track.track_params().sleeper_spacing;
  if (o.decay_positions.empty()) {
    result.positions = StandardDecayPositions(span, room);
    result.dropped = StandardDecayPositions(span, INFINITY).size() - result.positions.size();
  } else {
    result.positions = o.decay_positions;
  }
  DecayRateOptions options;
  options.positions_m = result.positions;
  // EN 15461's bands, 100 Hz to 5 kHz, within the command's range.
  options.from_hz = std::max(o.from_hz, 100.0);
  options.to_hz = std::min(o.to_hz, 5000.0);
  if (ThirdOctaveCentres(options.from_hz, options.to_hz).empty())
    throw InputError("--decay-rate", FormatShortest(o.from_hz) + ".." + FormatShortest(o.to_hz),
                     "no one-third-octave band of EN 15461 (100 .. 5000 Hz) within --from .. --to");
  result.bands = TrackDecayRate(response, excite, options,
                                o.decay_positions.empty() ? "--excite" : "--decay-positions");
  return result;
}

// A CSV with "name [unit]" headers like io/run_folder.h's WriteCsv, but every number in its
// shortest round-trip text: the calibration reads receptance.csv back as a measured FRF.
void WriteExactCsv(const fs::path& path, const std::vector<double>& first,
                   const std::vector<Channel>& channels, const std::string& first_column) {
  std::string text = first_column;
  for (const Channel& c : channels) text += "," + c.name + " [" + c.unit + "]";
  text += '\n';
  for (size_t row = 0; row < first.size(); ++row) {
    AppendShortest(&text, first[row]);
    for (const Channel& c : channels) {
      text += ',';
      AppendShortest(&text, c.values[row]);
    }
    text += '\n';
  }
  WriteText(path, text);
}

void WriteDecayCsv(const fs::path& path, const std::vector<DecayRateBand>& bands) {
  std::vector<double> centre;
  std::vector<Channel> channels = {
      {"band_lower", "Hz", {}}, {"band_upper", "Hz", {}}, {"decay_rate", "dB/m", {}}};
  for (const DecayRateBand& b : bands) {
    centre.push_back(b.centre_hz);
    channels[0].values.push_back(b.lower_hz);
    channels[1].values.push_back(b.upper_hz);
    channels[2].values.push_back(b.decay_db_per_m);
  }
  WriteExactCsv(path, centre, channels, "band_centre [Hz]");
}

// The terminal's summary of a receptance run.
void PrintBrief(const std::string& name, const TrackPoint& excite, size_t responses,
                size_t frequencies, const ReceptanceOptions& o, double solve_s,
                const FrfSummary& summary, const DecayResult* decay, const fs::path& target) {
  std::cout << "receptance of " << name << ": force at " << excite.id() << ", " << responses
            << " response(s), " << frequencies << " frequencies " << FormatShortest(o.from_hz)
            << ".." << FormatShortest(o.to_hz) << " Hz (" << FormatSignificant(solve_s * 1e3, 3)
            << " ms)\n";
  auto line = [](const char* label, const FrfLandmark& l) {
    if (!l.found) return;
    std::cout << "  " << label << ": " << FormatSignificant(l.frequency_hz, 5) << " Hz, |H| "
              << FormatSignificant(l.magnitude_m_per_n, 4) << " m/N\n";
  };
  line("full-track resonance", summary.full_track);
  line("pad/rail resonance", summary.pad_rail);
  line(summary.pinned_pinned.anti_resonance ? "pinned-pinned (anti-resonance)"
                                            : "pinned-pinned (peak)",
       summary.pinned_pinned);
  std::cout << "  pinned-pinned closed form: "
            << FormatSignificant(summary.pinned_pinned_closed_form_hz, 5) << " Hz\n"
            << "  static flexibility: " << FormatSignificant(summary.static_flexibility_m_per_n, 5)
            << " m/N\n";
  if (decay && decay->dropped > 0)
    std::cout << "decay rate: " << decay->positions.size() << " default positions fit on the "
              << "rail, " << decay->dropped
              << " beyond its end dropped (a shorter sum overstates the decay; "
                 "docs/receptance.md)\n";
  std::cout << "results: " << target.string() << "/ (receptance.csv, summary.json"
            << (decay ? ", decay_rate.csv" : "") << ", case.resolved.toml)\n";
}

}  // namespace

int RunReceptance(const ReceptanceOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Case c = LoadCaseSections(o.case_file, {"rail", "track"}, o.overrides);
  // Nonlinear supports: the linear track of small motions about the rest state.
  const TrackAtRest rest = SolveTrackAtRest(c.rail, c.track, c.simulation.gravity);
  if (const std::string note = TrackAtRestNote(rest); !note.empty()) std::cerr << note << "\n";
  const std::vector<double> frequencies = FrequencyGrid(o.from_hz, o.to_hz, o.points, o.spacing);
  const FrfQuantity quantity = ParseFrfQuantity(o.quantity, "--quantity", o.quantity);
  const TrackPoint excite = ParseTrackPoint(o.excite, "--excite");
  std::vector<TrackPoint> responses;
  for (const std::string& r : o.respond) responses.push_back(ParseTrackPoint(r, "--respond"));
  if (responses.empty()) responses.push_back(excite);
  if (!o.decay_positions.empty() && !o.decay_rate)
    throw InputError("--decay-positions", "", "is used with --decay-rate only; add --decay-rate");
  if (o.decay_rate && !excite.on_rail())
    throw InputError("--excite", excite.id(),
                     "--decay-rate needs a force on the rail (rail:node=N or rail:x=X)");

  const TrackFrequencyResponse response(c.rail, rest.linearized);
  const PointWeights force = WeightsOf(response.track(), excite, "--excite");
  std::vector<PointWeights> read;
  for (const TrackPoint& r : responses) read.push_back(WeightsOf(response.track(), r, "--respond"));
  const fs::path out =
      o.out.empty() ? fs::path("runs") / (c.name + "-receptance") : fs::path(o.out);
  // The decay rate first (cheap): its bad input fails before any folder exists.
  std::optional<DecayResult> decay;
  if (o.decay_rate) decay = DecayRate(response, excite, o);
  StagedDirectory staged(out, {o.overwrite, o.force_delete, "receptance"});

  const auto solve_start = std::chrono::steady_clock::now();
  const Eigen::MatrixXcd h = SolveInChunks(response, force, read, frequencies, ThreadsOf(o));
  const double solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count();
  FrfSummaryOptions summary_options;
  summary_options.from_hz = o.from_hz;
  summary_options.to_hz = o.to_hz;
  const FrfSummary summary =
      SummarisePointReceptance(response, excite, summary_options, "--excite");
  ThrowIfInterrupted();

  WriteExactCsv(staged.path() / "receptance.csv", frequencies,
                FrfChannels(responses, h, frequencies, quantity), "frequency [Hz]");
  Json json = Json::object();
  json["kind"] = "receptance";
  json["case"] = c.name;
  json["case_file"] = o.case_file;
  json["excitation"] = excite.id();
  Json ids = Json::array();
  for (const TrackPoint& r : responses) ids.push_back(r.id());
  json["responses"] = ids;
  json["quantity"] = std::string(FrfQuantityName(quantity));
  json["units"] = std::string(FrfQuantityUnit(quantity));
  json["frequency"] = {
      {"from_hz", o.from_hz}, {"to_hz", o.to_hz}, {"points", o.points}, {"spacing", o.spacing}};
  json["peaks"] = PeaksJson(summary);
  json["static_flexibility_m_per_n"] = summary.static_flexibility_m_per_n;
  json["dofs"] = response.dofs();
  if (rest.nonlinear_elements > 0)
    json["nonlinear_supports_at_rest"] = {{"elements", rest.nonlinear_elements},
                                          {"open", rest.open_elements}};
  if (decay) {
    WriteDecayCsv(staged.path() / "decay_rate.csv", decay->bands);
    json["decay_rate"] = {{"positions_m", decay->positions},
                          {"standard_positions_dropped", decay->dropped},
                          {"user_positions", !o.decay_positions.empty()}};
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json["timing"] = {{"solve_s", solve_s}, {"total_s", total_s}};
  WriteText(staged.path() / "summary.json", json.dump(4) + "\n");
  WriteText(staged.path() / "case.resolved.toml", CaseToToml(c));
  ThrowIfInterrupted();
  staged.Commit();
  if (!o.quiet)
    PrintBrief(c.name, excite, responses.size(), frequencies.size(), o, solve_s, summary,
               decay ? &*decay : nullptr, staged.target());
  return 0;
}

std::vector<double> FrequencyGrid(double from_hz, double to_hz, int points,
                                  const std::string& spacing, const FrequencyGridNames& names) {
  if (!(from_hz > 0.0) || !std::isfinite(from_hz))
    throw InputError(names.from, FormatShortest(from_hz), "must be a positive frequency (Hz)");
  if (!(to_hz > from_hz) || !std::isfinite(to_hz))
    throw InputError(
        names.to, FormatShortest(to_hz),
        std::string("must be above ") + names.from + " (" + FormatShortest(from_hz) + " Hz)");
  if (points < 2) throw InputError(names.points, std::to_string(points), "must be at least 2");
  if (spacing != "log" && spacing != "linear")
    throw InputError(names.spacing, spacing, "expected log or linear");
  std::vector<double> f(points);
  for (int i = 0; i < points; ++i) {
    const double t = static_cast<double>(i) / (points - 1);
    f[i] =
        spacing == "log" ? from_hz * std::pow(to_hz / from_hz, t) : from_hz + (to_hz - from_hz) * t;
  }
  f.back() = to_hz;
  return f;
}

Eigen::MatrixXcd SolveInChunks(const TrackFrequencyResponse& response, const PointWeights& force,
                               const std::vector<PointWeights>& read,
                               const std::vector<double>& frequencies, int threads) {
  // Frequencies solved between two checks for Ctrl-C (about 5 ms of work on the paper track on
  // one thread).
  constexpr size_t kChunk = 64;
  Eigen::MatrixXcd h(static_cast<Eigen::Index>(frequencies.size()),
                     static_cast<Eigen::Index>(read.size()));
  for (size_t start = 0; start < frequencies.size(); start += kChunk) {
    ThrowIfInterrupted();
    const size_t count = std::min(kChunk, frequencies.size() - start);
    h.middleRows(static_cast<Eigen::Index>(start), static_cast<Eigen::Index>(count)) =
        response.Receptance(force, read, std::span(frequencies).subspan(start, count), threads);
  }
  ThrowIfInterrupted();
  return h;
}

}  // namespace wt
