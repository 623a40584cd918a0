#include "model/run_output.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "base/errors.h"
#include "base/interrupt.h"
#include "io/channels_hdf5.h"
#include "model/case_io.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// Per nonlinear support element: the contact transitions and the peaks (docs/user-guide.md).
nlohmann::json SupportEventsJson(const std::vector<SupportElementSummary>& supports) {
  nlohmann::json out = nlohmann::json::array();
  for (const SupportElementSummary& e : supports)
    out.push_back({{"sleeper", e.sleeper},
                   {"element", e.element},
                   {"gap_m", e.gap},
                   {"one_sided", e.one_sided},
                   {"in_contact_at_start", e.in_contact_at_start},
                   {"closes_s", e.closes_s},
                   {"opens_s", e.opens_s},
                   {"max_force_N", e.max_force},
                   {"max_force_time_s", e.max_force_time},
                   {"min_opening_m", e.min_opening},
                   {"max_opening_m", e.max_opening}});
  return out;
}

// Up to kShown times of a list, "0.05, 0.09 s", then how many more.
std::string TimesText(const std::vector<double>& times) {
  constexpr size_t kShown = 3;
  std::ostringstream out;
  out.precision(4);
  for (size_t i = 0; i < std::min(times.size(), kShown); ++i) out << (i ? ", " : "") << times[i];
  out << " s";
  if (times.size() > kShown) out << " and " << times.size() - kShown << " more";
  return out.str();
}

// "sleeper 8 ballast1 (gap 1 mm): in contact at t = 0; opens 0.05 s; closes 0.09 s; ...".
std::string SupportLine(const SupportElementSummary& e) {
  std::ostringstream out;
  out.precision(4);
  out << "  sleeper " << e.sleeper << " " << e.element;
  if (e.gap > 0) out << " (gap " << e.gap * 1e3 << " mm)";
  out << ": " << (e.in_contact_at_start ? "in contact" : "open") << " at t = 0";
  if (e.one_sided && e.closes_s.empty() && e.opens_s.empty()) out << ", throughout";
  // The first transition first.
  const std::pair<const char*, const std::vector<double>*> closes{"closes", &e.closes_s},
      opens{"opens", &e.opens_s};
  for (const auto& [verb, times] :
       e.in_contact_at_start ? std::array{opens, closes} : std::array{closes, opens})
    if (!times->empty()) out << "; " << verb << " " << TimesText(*times);
  out << "; peak force " << e.max_force / 1e3 << " kN at " << e.max_force_time << " s";
  if (e.one_sided)
    out << "; opening " << e.min_opening * 1e3 << " to " << e.max_opening * 1e3 << " mm";
  return out.str();
}

}  // namespace

nlohmann::json SummaryJson(const Case& c, const RunSummary& s) {
  const double g = 9.81;  // accel_g is defined with standard 9.81 m/s^2
  nlohmann::json json;
  json["case"] = c.name;
  json["version"] = WHEELTRACK_VERSION;
  json["dofs"] = s.dofs;
  json["static"] = {{"wheel_load_N", s.static_state.wheel_load},
                    {"penetration_m", s.static_state.penetration},
                    {"rail_deflection_m", s.static_state.rail_deflection}};
  json["peak"] = {{"contact_force_N", s.peak_force},
                  {"time_s", s.peak_time},
                  {"impact_force_ratio", s.peak_force / s.static_state.wheel_load}};
  nlohmann::json accel = nlohmann::json::object(), accel_time = nlohmann::json::object();
  for (const MassPeak& m : s.accelerations) {
    accel[m.name] = m.max_abs_accel / g;
    accel_time[m.name] = m.time;
  }
  json["accel_g"] = accel;
  json["accel_time_s"] = accel_time;
  nlohmann::json impacts = nlohmann::json::array();
  for (const ImpactEvent& e : s.impacts) {
    nlohmann::json event = {{"time_s", e.time_s}, {"peak_force_N", e.peak_force_N}};
    if (std::isfinite(e.landing_s)) event["landing_s"] = e.landing_s;
    if (std::isfinite(e.time_s)) impacts.push_back(event);
  }
  json["impacts"] = impacts;
  nlohmann::json losses = nlohmann::json::array();
  for (const ContactLossInterval& l : s.contact_loss)
    losses.push_back({{"start_s", l.start_s}, {"end_s", l.end_s}});
  json["contact_loss"] = losses;
  if (!s.supports.empty()) json["support_events"] = SupportEventsJson(s.supports);
  json["wall_time_s"] = s.wall_time;
  json["solver"] = {{"integrator", s.integrator},
                    {"steps", s.steps},
                    {"steps_taken", s.steps_taken},
                    {"newton_iterations", s.newton_iterations},
                    {"max_newton_iterations_per_step", s.max_newton_iterations}};
  return json;
}

std::string ToJson(const nlohmann::json& value) { return value.dump(4) + "\n"; }

namespace {

// load_distribution.csv's columns: the wheel position and q at each offset of the zone.
std::vector<Channel> LoadDistributionChannels(const SimulationResult& result) {
  std::vector<Channel> channels;
  channels.push_back(Channel{"wheel_position", "m", result.load_wheel_positions});
  for (size_t k = 0; k < result.load_offsets.size(); ++k) {
    Channel ch;
    std::ostringstream name;
    name << "q_at_" << result.load_offsets[k] * 1000 << "mm";
    ch.name = name.str();
    ch.unit = "N/m";
    ch.values.resize(result.load_values.size());
    for (size_t i = 0; i < result.load_values.size(); ++i) ch.values[i] = result.load_values[i][k];
    channels.push_back(std::move(ch));
  }
  return channels;
}

// "rail.csv" -> "rail".
std::string Stem(const std::string& file) { return fs::path(file).stem().string(); }

}  // namespace

void WriteRunFolder(const fs::path& folder, const Case& c, const Simulation& sim,
                    const SimulationResult& result) {
  WriteText(folder / "summary.json", ToJson(SummaryJson(c, result.summary)));
  WriteText(folder / "case.resolved.toml", CaseToToml(c));
  const bool csv = c.output.format != OutputFormat::kHdf5;
  const bool hdf5 = c.output.format != OutputFormat::kCsv;
  const std::vector<Channel> load =
      result.load_values.empty() ? std::vector<Channel>{} : LoadDistributionChannels(result);
  // A signal stops the writing between files (the caller removes the staged folder).
  if (csv) {
    for (const ChannelGroup& g : result.groups) {
      ThrowIfInterrupted();
      WriteCsv(folder / g.file, result.time, g.channels);
    }
    if (!load.empty()) WriteCsv(folder / "load_distribution.csv", result.load_times, load);
  }
  if (hdf5) {
    ThrowIfInterrupted();
    std::vector<ChannelsHdf5GroupView> groups;
    for (const ChannelGroup& g : result.groups)
      groups.push_back({Stem(g.file), result.time, g.channels});
    if (!load.empty()) groups.push_back({"load_distribution", result.load_times, load});
    WriteChannelsHdf5(folder / kChannelsHdf5File, {WHEELTRACK_VERSION, c.name}, groups);
  }
  // Wheel radius profile, exact and Fourier (eq. 6), over the defect region and a full turn.
  const WheelProfile& p = sim.profile();
  const int samples = 4096;
  std::vector<double> theta(samples);
  Channel exact{"exact_radius", "m", std::vector<double>(samples)};
  Channel fourier{"fourier_radius", "m", std::vector<double>(samples)};
  for (int i = 0; i < samples; ++i) {
    theta[i] = -std::numbers::pi + 2 * std::numbers::pi * i / samples;
    double slope;
    p.Evaluate(ProfileKind::kExact, theta[i], &exact.values[i], &slope);
    p.Evaluate(ProfileKind::kFourier, theta[i], &fourier.values[i], &slope);
  }
  WriteCsv(folder / "wheel_profile.csv", theta, std::vector<Channel>{exact, fourier},
           "theta [rad]");
}

std::string BriefReport(const Case& c, const RunSummary& s) {
  std::ostringstream out;
  out.precision(4);
  out << "case " << c.name << ": " << s.dofs << " unknowns, " << s.steps << " steps of "
      << c.simulation.time_step << " s (" << s.integrator << ")\n";
  out << "  static: wheel load " << s.static_state.wheel_load / 1e3 << " kN, penetration "
      << s.static_state.penetration * 1e6 << " um, rail deflection "
      << s.static_state.rail_deflection * 1e3 << " mm\n";
  out << "  peak contact force " << s.peak_force / 1e3 << " kN at " << s.peak_time << " s ("
      << s.peak_force / s.static_state.wheel_load << " x static)\n";
  out << "  impacts:";
  if (s.impacts.empty()) out << " none";
  for (const ImpactEvent& e : s.impacts)
    out << " [" << e.time_s << " s, " << e.peak_force_N / 1e3 << " kN]";
  out << "\n  contact loss:";
  if (s.contact_loss.empty()) out << " none";
  for (const ContactLossInterval& l : s.contact_loss)
    out << " [" << l.start_s << " - " << l.end_s << " s]";
  if (!s.supports.empty()) out << "\n  nonlinear supports:";
  for (const SupportElementSummary& e : s.supports) out << "\n" << SupportLine(e);
  out << "\n  max |acceleration|:";
  for (const MassPeak& m : s.accelerations)
    out << " " << m.name << " " << m.max_abs_accel / 9.81 << " g;";
  out << "\n  wall time " << s.wall_time << " s, " << s.newton_iterations << " contact iterations"
      << " (at most " << s.max_newton_iterations << " in a step)\n";
  return out.str();
}

}  // namespace wt
