#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/format.h"
#include "cli/calibrate.h"
#include "core/sensors.h"
#include "frequency/decay_rate.h"
#include "frequency/frequency_response.h"
#include "io/run_folder.h"
#include "io/trace_csv.h"
#include "model/case_io.h"
#include "model/output_layout.h"
#include "post/filters.h"
#include "track/nonlinear_supports.h"

namespace wt::calib {
namespace fs = std::filesystem;

namespace {

// What a channel id may name in `c` (Simulation::output_dimensions(), without building the
// model).
OutputDimensions DimensionsOf(const Case& c) {
  OutputDimensions d;
  const TrackParams& track = c.track;
  d.rail_nodes = (track.sleepers - 1) * track.elements_per_bay + 1;
  d.rail_length = (track.sleepers - 1) * track.sleeper_spacing;
  d.sleepers = track.discrete_supports ? track.sleepers : 0;
  d.discrete_supports = track.discrete_supports;
  d.ballast_layers = static_cast<int>(track.support.ballast_mass.size());
  d.masses = c.vehicle.names;
  if (NonlinearSupports::Any(track)) {  // the support_* channels' elements
    const TrackModel model(c.rail, track);
    const NonlinearSupports supports(model);  // named: a temporary's elements() would dangle
    for (const SupportElement& e : supports.elements())
      d.nonlinear_supports.push_back({e.sleeper + 1, e.name});
  }
  return d;
}

// `text` for a one-line message: control characters as \xNN (an argument may hold a newline).
std::string Printable(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte >= 0x20 && byte != 0x7f) {
      out += ch;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      ((out += "\\x") += kHex[byte >> 4]) += kHex[byte & 0xf];
    }
  }
  return out;
}

// NAME must read back as a column name of a trace CSV (io/trace_csv.h): the reader splits the
// header at commas, takes '[' as the start of the unit and refuses quotes and control
// characters; it trims blanks, and "time" is the first column's name.
void CheckChannelName(const std::string& name, const std::string& text) {
  auto fail = [&](const std::string& reason) {
    throw InputError("--channel", Printable(text), "the name '" + Printable(name) + "' " + reason);
  };
  for (const char ch : name) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte < 0x20 || byte == 0x7f) fail("contains a control character");
    if (ch == ',' || ch == '"' || ch == '[' || ch == ']')
      fail(std::string("contains '") + ch + "', which a CSV header name cannot hold");
  }
  if (name.front() == ' ' || name.back() == ' ') fail("starts or ends with a space");
  if (name == "time") fail("is the time column's; give the channel another name");
}

// NAME=CHANNEL, CHANNEL a sensor's id in the output layout (model/output_layout.h):
// rail_accel:node=71, rail_accel:x=3.8, sleeper_displacement:sleeper=8, sleeper_accel:sleeper=8,
// mass_accel:contact_mass,
// contact_force. The location is checked against the model.
ChannelMap ParseChannel(const std::string& text, const OutputDimensions& dimensions) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--channel", Printable(text), "expected NAME=OUTPUT[:LOCATION]");
  CheckChannelName(text.substr(0, eq), text);
  try {
    return SensorMapOf(text.substr(0, eq), ResolveChannel(text.substr(eq + 1), dimensions));
  } catch (const InputError& e) {
    // The option and the whole argument.
    throw InputError("--channel", Printable(text), Printable(e.reason()));
  }
}

std::string Seconds(double s) { return FormatShortest(s) + " s"; }

void CheckOffset(double offset, double duration, double rate) {
  const std::string text = FormatShortest(offset);
  if (!std::isfinite(offset)) throw InputError("--offset", text, "must be a finite number");
  if (offset >= duration)
    throw InputError("--offset", text,
                     "leaves no sample in the simulated window [0, " + Seconds(duration) +
                         "] (model time = measured time + offset); it must be below " +
                         Seconds(duration));
  if (offset < -kSynthMaxLeadSeconds)
    throw InputError("--offset", text,
                     "the trace would start " + Seconds(-offset) +
                         " into the recording, more than the limit " +
                         Seconds(kSynthMaxLeadSeconds));
  const double last_time = duration - offset, max_time = kSynthTimeResolutionLimit / rate;
  if (last_time > max_time)
    throw InputError("--offset", text,
                     "the trace's times would reach " + Seconds(last_time) +
                         ", where the CSV's 9 significant digits no longer resolve 1/100 of the " +
                         Seconds(1 / rate) + " sample period (at most " + Seconds(max_time) +
                         " at " + FormatShortest(rate) + " Hz)");
}

// Samples k >= 0 with model time k / rate + offset in [0, duration] (rounded: the loop in
// MeasuredTimes decides the edges).
double SampleCount(double rate, double offset, double duration) {
  const double first = offset < 0 ? std::ceil(-offset * rate) : 0.0;
  return std::floor((duration - offset) * rate) - first + 1;
}

// Measured times t_k = k / rate, where the model time t_k + offset lies in the run, and those
// model times. Starts at the first such k, so a large negative offset costs no empty loop.
void MeasuredTimes(const SynthOptions& options, double duration, long samples,
                   std::vector<double>& time, std::vector<double>& shifted) {
  time.reserve(samples + 2);
  shifted.reserve(samples + 2);
  const double rate = options.rate_hz, offset = options.offset_s;
  long k = offset < 0 ? std::max(0L, static_cast<long>(std::floor(-offset * rate)) - 1) : 0;
  for (;; ++k) {
    const double t = k / rate;
    if (t + offset > duration) break;
    if (t + offset < 0) continue;
    time.push_back(t);
    shifted.push_back(t + offset);
  }
}

// The FRF of --frf-excite to each --frf-respond (receptance, m/N) at log-spaced frequencies,
// with log-normal magnitude noise (sd of ln|H| = --noise-fraction) and Gaussian phase noise
// (--phase-noise-deg), as an FRF CSV (io/frf_csv.h).
// The track decay rate at --frf-excite in the bands from --from to --to, with Gaussian noise of
// sd --noise (dB/m; the [[decay_rate]] noise_sd).
int RunSynthDecayRate(const SynthOptions& options, const Case& c, const TrackPoint& excite) {
  const TrackFrequencyResponse response(c.rail, c.track);
  DecayRateOptions decay;
  decay.from_hz = options.from_hz;
  decay.to_hz = options.to_hz;
  const std::vector<DecayRateBand> bands = TrackDecayRate(response, excite, decay, "--from");
  std::mt19937 random(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> centre;
  std::vector<Channel> channels = {
      {"band_lower", "Hz", {}}, {"band_upper", "Hz", {}}, {"decay_rate", "dB/m", {}}};
  for (const DecayRateBand& b : bands) {
    centre.push_back(b.centre_hz);
    channels[0].values.push_back(b.lower_hz);
    channels[1].values.push_back(b.upper_hz);
    channels[2].values.push_back(b.decay_db_per_m + options.noise * normal(random));
  }
  const fs::path target = fs::absolute(options.out);
  WriteCsvAtomically(target, centre, channels, "band_centre [Hz]");
  std::cout << "synthetic decay rate: " << target.string() << " (" << centre.size()
            << " bands, force at " << excite.id() << ")\n";
  return 0;
}

int RunSynthFrf(const SynthOptions& options, const Case& c) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  if (options.frf_respond.empty() && !options.decay_rate)
    throw InputError("--frf-respond", "", "give at least one response point");
  if (!std::isfinite(options.from_hz) || !(options.from_hz > 0) || !std::isfinite(options.to_hz) ||
      !(options.to_hz > options.from_hz))
    throw InputError(
        "--from", FormatShortest(options.from_hz),
        "need 0 < --from < --to, both finite (--to " + FormatShortest(options.to_hz) + ")");
  if (options.points < 2 || options.points > 100000)
    throw InputError("--points", std::to_string(options.points), "must be in [2, 100000]");
  for (const auto& [value, name] :
       {std::pair{options.noise_fraction, "--noise-fraction"}, std::pair{options.noise, "--noise"},
        std::pair{options.phase_noise_deg, "--phase-noise-deg"}})
    if (!std::isfinite(value) || value < 0)
      throw InputError(name, FormatShortest(value), "must be a finite number >= 0");
  if (options.out.empty()) throw InputError("--out", "", "give the output CSV file");
  std::error_code ec;
  if (fs::is_directory(options.out, ec))
    throw InputError(options.out, "--out", "is a folder; name the CSV file to write");
  if (fs::exists(options.out) && !options.overwrite)
    throw InputError(options.out, "--out", "the file exists; pass --overwrite");
  const TrackPoint excite = ParseTrackPoint(options.frf_excite, "--frf-excite");
  if (options.decay_rate) return RunSynthDecayRate(options, c, excite);
  std::vector<TrackPoint> responses;
  for (const std::string& text : options.frf_respond)
    responses.push_back(ParseTrackPoint(text, "--frf-respond"));
  std::vector<double> frequency(options.points);
  const double ratio = std::log(options.to_hz / options.from_hz) / (options.points - 1);
  for (int k = 0; k < options.points; ++k) frequency[k] = options.from_hz * std::exp(ratio * k);
  frequency.back() = options.to_hz;
  const TrackFrequencyResponse response(c.rail, c.track);
  const Eigen::MatrixXcd h = response.Receptance(excite, responses, frequency, "--frf-respond");
  std::mt19937 random(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Channel> channels;
  for (size_t r = 0; r < responses.size(); ++r) {
    const std::string id = responses[r].id();
    Channel re{id + ".real", "m/N", {}}, im{id + ".imag", "m/N", {}};
    Channel mag{id + ".magnitude", "m/N", {}}, phase{id + ".phase", "deg", {}};
    for (int k = 0; k < options.points; ++k) {
      const double m = std::abs(h(k, r)) * std::exp(options.noise_fraction * normal(random));
      const double p = std::arg(h(k, r)) + options.phase_noise_deg / kDegPerRad * normal(random);
      const std::complex<double> noisy = std::polar(m, p);
      re.values.push_back(noisy.real());
      im.values.push_back(noisy.imag());
      mag.values.push_back(m);
      phase.values.push_back(std::remainder(p * kDegPerRad, 360.0));
    }
    for (Channel* channel : {&re, &im, &mag, &phase}) channels.push_back(std::move(*channel));
  }
  const fs::path target = fs::absolute(options.out);
  WriteCsvAtomically(target, frequency, channels, "frequency [Hz]");
  std::cout << "synthetic FRF: " << target.string() << " (" << frequency.size() << " frequencies, "
            << responses.size() << " responses to " << excite.id() << ")\n";
  return 0;
}

}  // namespace

long CheckSynthOptions(const SynthOptions& options, const Case& c) {
  if (options.channels.empty()) throw InputError("--channel", "", "give at least one channel");
  const double duration = c.simulation.duration, rate = options.rate_hz;
  const double nyquist = 0.5 / c.simulation.time_step;
  if (!std::isfinite(rate) || !(rate > 0) || rate >= nyquist)
    throw InputError("--rate", FormatShortest(rate),
                     "must be > 0 and below the model's Nyquist frequency " +
                         FormatSignificant(nyquist, 6) + " Hz");
  if (!std::isfinite(options.noise) || options.noise < 0)
    throw InputError("--noise", FormatShortest(options.noise), "must be a finite number >= 0");
  if (!std::isfinite(options.noise_fraction) || options.noise_fraction < 0)
    throw InputError("--noise-fraction", FormatShortest(options.noise_fraction),
                     "must be a finite number >= 0");
  CheckOffset(options.offset_s, duration, rate);
  const double samples = SampleCount(rate, options.offset_s, duration);
  const double covered = duration - std::max(options.offset_s, 0.0);
  if (samples < 2)
    throw InputError("--rate", FormatShortest(rate),
                     "gives fewer than 2 samples in the " + Seconds(covered) +
                         " of the simulated window the trace covers; a trace needs at least 2");
  const size_t max_rows = TraceCsvOptions{}.max_rows;
  if (samples > static_cast<double>(max_rows))
    throw InputError("--rate", FormatShortest(rate),
                     "gives " + FormatShortest(samples) + " samples, more than a trace may have (" +
                         std::to_string(max_rows) + " rows, io/trace_csv.h)");
  const OutputDimensions dimensions = DimensionsOf(c);
  std::set<std::string> names;
  for (const std::string& text : options.channels) {
    const ChannelMap map = ParseChannel(text, dimensions);
    if (!names.insert(map.column).second)
      throw InputError("--channel", Printable(text),
                       "the name '" + map.column + "' is given twice");
  }
  if (options.out.empty()) throw InputError("--out", "", "give the output CSV file");
  return static_cast<long>(samples);
}

namespace {

// The trace of options already checked (CheckSynthOptions gave `samples`).
SynthTrace MakeCheckedTrace(const SynthOptions& options, const Case& c, long samples) {
  const OutputDimensions dimensions = DimensionsOf(c);
  std::vector<SensorRequest> requests;
  for (const std::string& text : options.channels)
    requests.push_back({ParseChannel(text, dimensions), 0.4 * options.rate_hz});
  const SensorSeries series = SimulateSensors(c, requests);
  SynthTrace trace;
  std::vector<double> shifted;
  MeasuredTimes(options, c.simulation.duration, samples, trace.time, shifted);
  std::mt19937 random(options.seed);
  for (size_t k = 0; k < requests.size(); ++k) {
    std::vector<double> values = ResampleLinear(series.time, series.channel[k], shifted);
    double rms = 0;
    for (double v : values) rms += v * v;
    rms = std::sqrt(rms / values.size());
    const double sd = options.noise + options.noise_fraction * rms;
    std::normal_distribution<double> noise(0.0, sd > 0 ? sd : 1.0);
    if (sd > 0)
      for (double& v : values) v += noise(random);
    if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); }))
      throw InputError(options.noise > 0 ? "--noise" : "--noise-fraction", requests[k].map.column,
                       "the noise sd " + FormatShortest(sd) +
                           " makes samples overflow to infinity; give a smaller one");
    trace.channels.push_back({requests[k].map.column, UnitOf(requests[k].map.output), values});
    trace.rms.push_back(rms);
    trace.noise_sd.push_back(sd);
  }
  return trace;
}

}  // namespace

SynthTrace MakeSynthTrace(const SynthOptions& options, const Case& c) {
  SynthOptions checked = options;
  if (checked.out.empty()) checked.out = "-";  // the trace is returned, not written
  return MakeCheckedTrace(options, c, CheckSynthOptions(checked, c));
}

void CheckSynthOut(const SynthOptions& options) {
  std::error_code ec;
  if (fs::is_directory(options.out, ec))
    throw InputError(options.out, "--out",
                     "is a folder; name the CSV file to write (--overwrite replaces a file only)");
  if (fs::exists(options.out) && !options.overwrite)
    throw InputError(options.out, "--out", "the file exists; pass --overwrite");
}

int RunSynthCommand(const SynthOptions& options) {
  const Case c = LoadCase(options.case_file, options.overrides);
  if (!options.frf_excite.empty()) return RunSynthFrf(options, c);
  const long samples = CheckSynthOptions(options, c);
  CheckSynthOut(options);
  const SynthTrace trace = MakeCheckedTrace(options, c, samples);
  for (size_t k = 0; k < trace.channels.size(); ++k)
    std::cerr << "synth: " << trace.channels[k].name << ": rms " << trace.rms[k] << " "
              << trace.channels[k].unit << ", noise sd " << trace.noise_sd[k] << "\n";
  const fs::path target = fs::absolute(options.out);
  WriteCsvAtomically(target, trace.time, trace.channels);
  std::cout << "synthetic trace: " << target.string() << " (" << trace.time.size() << " rows, "
            << trace.channels.size() << " channels)\n";
  return 0;
}

}  // namespace wt::calib
