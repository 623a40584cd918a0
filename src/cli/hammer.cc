// `wheeltrack hammer`: a simulated hammer test (model/hammer_test.h) written to a staged folder:
// hammer.csv (the time records), frf.csv (the H1 receptance at the FFT bins within --from..--to,
// with the force spectrum's level) and summary.json (inputs, processing, solver, tail of each
// response, timing). Warnings (a response not died out, --to near the force spectrum's zeros)
// go to stderr.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "base/json.h"
#include "cli/frequency_commands.h"
#include "io/run_folder.h"
#include "model/case_io.h"
#include "model/hammer_test.h"
#include "model/run_output.h"
#include "model/track_at_rest.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

HammerTestSettings SettingsOf(const HammerOptions& o) {
  HammerTestSettings s;
  s.hit = ParseTrackPoint(o.at, "--at");
  for (const std::string& text : o.respond) s.respond.push_back(ParseTrackPoint(text, "--respond"));
  if (s.respond.empty()) s.respond.push_back(s.hit);
  s.peak_force_n = o.peak_force_n;
  s.pulse_s = o.pulse_s;
  s.record_s = o.record_s;
  s.exponential_end = o.exponential_end;
  return s;
}

// Tail/peak of a response above which the record cuts it audibly (the cut leaks into every bin).
constexpr double kTailWarning = 1e-3;
// The half-sine's spectrum |F(f)| falls to its first zero at 1.5 / T_p.
constexpr double kFirstForceZeroTimesPulse = 1.5;

// --to, or its default min(1 / T_p, Nyquist): the band where a half-sine's force spectrum is
// within 9 dB of DC.
double UpperFrequency(const Case& c, const HammerOptions& o) {
  const double nyquist = 0.5 / c.simulation.time_step;
  return o.to_hz > 0.0 ? o.to_hz : std::min(1.0 / o.pulse_s, nyquist);
}

void CheckRange(const Case& c, const HammerOptions& o, const HammerTestSettings& s) {
  const double nyquist = 0.5 / c.simulation.time_step;
  const double to_hz = UpperFrequency(c, o);
  if (!(o.from_hz > 0.0) || !(o.from_hz < to_hz))
    throw InputError(o.case_file, "--from",
                     "--from must be positive and below --to (" + FormatShortest(to_hz) + " Hz)");
  if (!(to_hz <= nyquist))
    throw InputError(o.case_file, "--to",
                     "--to (" + FormatShortest(to_hz) + " Hz) is above the Nyquist frequency " +
                         FormatShortest(nyquist) + " Hz of simulation.time_step");
  if (!(o.exponential_end >= kMinExponentialEnd && o.exponential_end <= 1.0))
    throw InputError(o.case_file, "--exp-window", "the end value must be in [1e-6, 1]");
  // The bins are k fs / N_fft: the band must hold at least one.
  const double bin_hz = 1.0 / (c.simulation.time_step * static_cast<double>(FrfFftSize(
                                                            HammerSamples(c, s), s.zero_padding)));
  if (std::floor(to_hz / bin_hz) < std::ceil(o.from_hz / bin_hz))
    throw InputError(o.case_file, "--from",
                     "no FFT bin lies in " + FormatShortest(o.from_hz) + " .. " +
                         FormatShortest(to_hz) + " Hz (bins " + FormatSignificant(bin_hz, 3) +
                         " Hz apart): widen the band or lengthen --record");
}

void WarnAboutRecord(const HammerOptions& o, const HammerTestSettings& s, const HammerTestResult& r,
                     double to_hz) {
  if (to_hz > kFirstForceZeroTimesPulse / s.pulse_s)
    std::cerr << "warning: --to " << FormatShortest(to_hz)
              << " Hz is above the half-sine's first spectral zero 1.5 / --pulse = "
              << FormatShortest(kFirstForceZeroTimesPulse / s.pulse_s)
              << " Hz: bins near the force spectrum's zeros (force.level in frf.csv) are "
                 "meaningless; use a shorter --pulse\n";
  for (size_t j = 0; j < s.respond.size(); ++j)
    if (r.tail_to_peak[j] > kTailWarning)
      std::cerr << "warning: " << s.respond[j].id() << " has not died out by the record end "
                << "(tail/peak " << FormatSignificant(r.tail_to_peak[j], 2)
                << " > 1e-3): the cut leaks into every bin; use a longer --record (now "
                << FormatShortest(o.record_s) << " s) or --exp-window\n";
}

void WriteRecords(const fs::path& folder, const HammerTestSettings& s, const HammerTestResult& r) {
  std::vector<Channel> channels;
  channels.push_back({"force", "N", r.force});
  for (size_t j = 0; j < s.respond.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    const Eigen::VectorXd u = r.displacement.col(col), a = r.acceleration.col(col);
    channels.push_back({s.respond[j].id() + "_displacement", "m", {u.begin(), u.end()}});
    channels.push_back({s.respond[j].id() + "_accel", "m/s^2", {a.begin(), a.end()}});
  }
  WriteCsv(folder / "hammer.csv", r.time, channels);
}

// The H1 receptance at the FFT bins within from..to.
void WriteFrf(const fs::path& folder, const HammerOptions& o, const HammerTestSettings& s,
              const HammerTestResult& r, double to_hz) {
  std::vector<double> frequencies;
  std::vector<Eigen::Index> bins;
  for (Eigen::Index k = 0; k < r.frf.frequency_hz.size(); ++k)
    if (r.frf.frequency_hz(k) >= o.from_hz && r.frf.frequency_hz(k) <= to_hz) {
      frequencies.push_back(r.frf.frequency_hz(k));
      bins.push_back(k);
    }
  std::vector<Channel> channels;
  for (size_t j = 0; j < s.respond.size(); ++j) {
    const std::string id = s.respond[j].id();
    Channel re{id + ".real", "m/N", {}}, im{id + ".imag", "m/N", {}};
    Channel magnitude{id + ".magnitude", "m/N", {}}, phase{id + ".phase", "deg", {}};
    for (Eigen::Index k : bins) {
      const std::complex<double> h = r.frf.h1(k, static_cast<Eigen::Index>(j));
      re.values.push_back(h.real());
      im.values.push_back(h.imag());
      magnitude.values.push_back(std::abs(h));
      phase.values.push_back(std::arg(h) * 180.0 / std::numbers::pi);
    }
    for (Channel* c : {&re, &im, &magnitude, &phase}) channels.push_back(std::move(*c));
  }
  // 10 log10(|F(f)|^2 / |F(0)|^2): where it falls steeply (a zero of the force spectrum) H1 is
  // a ratio of two small numbers.
  Channel level{"force.level", "dB", {}};
  for (Eigen::Index k : bins) level.values.push_back(r.frf.ForceLevelDb(k));
  channels.push_back(std::move(level));
  WriteCsv(folder / "frf.csv", frequencies, channels, "frequency [Hz]");
}

Json SummaryOf(const Case& c, const HammerOptions& o, const HammerTestSettings& s,
               const HammerTestResult& r, double to_hz) {
  Json respond = Json::array();
  for (const TrackPoint& p : s.respond) respond.push_back(p.id());
  const FrfProcessing& p = r.processing;
  Json summary;
  summary["command"] = "hammer";
  summary["kind"] = "hammer";  // tells `wheeltrack report` this is not a simulate folder
  summary["case"] = c.name;
  summary["inputs"] = {
      {"at", s.hit.id()},     {"respond", respond},     {"peak_force_n", s.peak_force_n},
      {"pulse_s", s.pulse_s}, {"record_s", s.record_s}, {"from_hz", o.from_hz},
      {"to_hz", to_hz}};
  summary["processing"] = {
      {"estimator", "H1 (one hit: X / F)"},
      {"quantity", "receptance"},
      {"unit", "m/N"},
      {"sample_rate_hz", p.sample_rate_hz},
      {"samples", r.frf.samples},
      {"fft_size", r.frf.fft_size},
      {"zero_padding", p.zero_padding},
      {"resolution_hz", 1.0 / (s.record_s)},
      {"bin_spacing_hz", r.frf.resolution_hz()},
      {"force_window", "rectangular"},
      {"force_window_s", p.force_window_s},
      {"response_window", p.exponential_end < 1.0 ? "exponential" : "rectangular"},
      {"exponential_end", p.exponential_end},
      {"exponential_decay_per_s", r.frf.exponential_decay_per_s},
      {"added_damping_ratio_at_from", r.frf.AddedDampingRatio(o.from_hz)},
      {"hann", p.hann}};
  Json tail = Json::object();
  for (size_t j = 0; j < s.respond.size(); ++j) tail[s.respond[j].id()] = r.tail_to_peak[j];
  summary["record_tail_to_peak"] = tail;  // max |w x| over the last 10 % / max |w x|
  summary["solver"] = {{"integrator", r.solver},
                       {"time_step_s", c.simulation.time_step},
                       {"steps", static_cast<long>(r.time.size()) - 1},
                       {"dofs", r.dofs},
                       {"modes", r.modes}};
  summary["timing"] = {{"setup_s", r.setup_seconds},
                       {"integration_s", r.integration_seconds},
                       {"processing_s", r.processing_seconds}};
  return summary;
}

}  // namespace

int RunHammer(const HammerOptions& options) {
  const Case c = LoadCaseSections(options.case_file, {"rail", "track", "integration", "simulation"},
                                  options.overrides);
  // Nonlinear supports: the linear track of small motions about the rest state.
  const TrackAtRest rest = SolveTrackAtRest(c.rail, c.track, c.simulation.gravity);
  if (const std::string note = TrackAtRestNote(rest); !note.empty()) std::cerr << note << "\n";
  Case linear = c;
  linear.track = rest.linearized;
  const HammerTestSettings settings = SettingsOf(options);
  CheckHammerTest(c, settings, options.case_file);
  CheckRange(c, options, settings);
  const double to_hz = UpperFrequency(c, options);
  const fs::path out =
      options.out.empty() ? fs::path("runs") / (c.name + "-hammer") : fs::path(options.out);
  StagedDirectory staged(out, {options.overwrite, options.force_delete, "hammer"});
  const HammerTestResult result = RunHammerTest(linear, settings, options.case_file);
  WriteRecords(staged.path(), settings, result);
  WriteFrf(staged.path(), options, settings, result, to_hz);
  Json summary = SummaryOf(c, options, settings, result, to_hz);
  if (rest.nonlinear_elements > 0)
    summary["nonlinear_supports_at_rest"] = {{"elements", rest.nonlinear_elements},
                                             {"open", rest.open_elements}};
  WriteText(staged.path() / "summary.json", ToJson(summary));
  WriteText(staged.path() / "case.resolved.toml", CaseToToml(c));
  ThrowIfInterrupted();  // a signal while the files were written: nothing is kept
  staged.Commit();
  WarnAboutRecord(options, settings, result, to_hz);
  if (!options.quiet)
    std::cout << "hammer test: " << settings.hit.id() << ", " << result.solver << ", "
              << result.time.size() - 1 << " steps in "
              << FormatSignificant(result.integration_seconds, 3)
              << " s\nresults: " << staged.target().string()
              << "/ (summary.json, hammer.csv, frf.csv, "
              << "case.resolved.toml)\n";
  return 0;
}

}  // namespace wt
