#include "model/run_output.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "base/errors.h"
#include "model/case_io.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// A run folder written by wheeltrack (or an empty folder): the only kind --overwrite replaces.
bool IsReplaceable(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_empty(folder, ec)) return true;
  for (const char* marker : {"summary.json", "sweep.json", "calibration.json"})
    if (fs::exists(folder / marker, ec)) return true;
  return false;
}

}  // namespace

StagedDirectory::StagedDirectory(const fs::path& target, bool overwrite) : overwrite_(overwrite) {
  std::error_code ec;
  const std::string shown = target.string();
  if (target.empty()) throw InputError("--out", "", "the output folder name is empty");
  target_ = fs::absolute(target, ec).lexically_normal();
  if (ec) throw InputError(shown, "--out", "cannot resolve the path: " + ec.message());
  if (!target_.has_filename()) target_ = target_.parent_path();  // "runs/x/" -> "runs/x"
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(shown, "--out", "name a folder to create, not '" + shown + "'");
  const fs::file_status status = fs::status(target_, ec);
  if (fs::exists(status)) {
    if (!overwrite_)
      throw InputError(shown, "--out",
                       "the output folder already exists; choose another or pass --overwrite");
    if (!fs::is_directory(status))
      throw InputError(shown, "--out", "exists and is not a folder; it is left untouched");
    if (!IsReplaceable(target_))
      throw InputError(
          shown, "--out",
          "--overwrite only replaces a wheeltrack run folder (with summary.json or "
          "sweep.json or calibration.json) or an empty folder; this one is left untouched");
  }
  const fs::path parent = target_.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw InputError(parent.string(), "--out", "cannot create the folder: " + ec.message());
  std::random_device random;
  std::string staging_name = ".";
  staging_name += name;
  staging_name += ".partial-";
  staging_name += std::to_string(random() % 1000000);
  staging_ = parent / staging_name;
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(parent.string(), "--out", "the folder is not writable: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::Commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_, ec)) {
    if (!overwrite_)
      throw InputError(target_.string(), "--out",
                       "the output folder appeared during the run; the results are discarded");
    // Next to the staging folder, under a name no user folder has.
    old = staging_.string() + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw InputError(target_.string(), "--out", "cannot replace: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);  // put the previous run back
    throw InputError(target_.string(), "--out", "cannot create: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void AppendNumber(std::string* out, double value) {
  char buffer[32];
  auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 9);
  out->append(buffer, end);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string(), "", "cannot write the file");
}

void WriteCsv(const fs::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column) {
  std::ofstream out(path, std::ios::binary);
  std::string line = first_column;
  for (const Channel& c : channels) line += "," + c.name + " [" + c.unit + "]";
  line += "\n";
  out << line;
  std::string block;
  block.reserve(1 << 20);
  for (size_t row = 0; row < first_values.size(); ++row) {
    AppendNumber(&block, first_values[row]);
    for (const Channel& c : channels) {
      block += ',';
      AppendNumber(&block, c.values[row]);
    }
    block += '\n';
    if (block.size() > (1 << 20) - 4096) {
      out << block;
      block.clear();
    }
  }
  out << block;
  if (!out) throw InputError(path.string(), "", "cannot write the file");
}

toml::table SummaryTable(const Case& c, const RunSummary& s) {
  const double g = 9.81;  // accel_g is defined with standard 9.81 m/s^2
  toml::table table;
  table.insert("case", c.name);
  table.insert("version", WHEELTRACK_VERSION);
  table.insert("dofs", s.dofs);
  table.insert("static", toml::table{{"wheel_load_N", s.static_state.wheel_load},
                                     {"penetration_m", s.static_state.penetration},
                                     {"rail_deflection_m", s.static_state.rail_deflection}});
  table.insert("peak",
               toml::table{{"contact_force_N", s.peak_force},
                           {"time_s", s.peak_time},
                           {"impact_force_ratio", s.peak_force / s.static_state.wheel_load}});
  toml::table accel, accel_time;
  for (const MassPeak& m : s.accelerations) {
    accel.insert(m.name, m.max_abs_accel / g);
    accel_time.insert(m.name, m.time);
  }
  table.insert("accel_g", accel);
  table.insert("accel_time_s", accel_time);
  toml::array impacts;
  for (const ImpactEvent& e : s.impacts) {
    toml::table event{{"time_s", e.time_s}, {"peak_force_N", e.peak_force_N}};
    if (std::isfinite(e.landing_s)) event.insert("landing_s", e.landing_s);
    if (std::isfinite(e.time_s)) impacts.push_back(event);
  }
  table.insert("impacts", impacts);
  toml::array losses;
  for (const ContactLossInterval& l : s.contact_loss)
    losses.push_back(toml::table{{"start_s", l.start_s}, {"end_s", l.end_s}});
  table.insert("contact_loss", losses);
  table.insert("wall_time_s", s.wall_time);
  table.insert("solver", toml::table{{"integrator", s.integrator},
                                     {"steps", s.steps},
                                     {"newton_iterations", s.newton_iterations},
                                     {"max_newton_iterations_per_step", s.max_newton_iterations}});
  return table;
}

std::string ToJson(const toml::table& table) {
  std::ostringstream out;
  out << toml::json_formatter(table) << "\n";
  return out.str();
}

void WriteRunFolder(const fs::path& folder, const Case& c, const Simulation& sim,
                    const SimulationResult& result) {
  WriteText(folder / "summary.json", ToJson(SummaryTable(c, result.summary)));
  WriteText(folder / "case.resolved.toml", CaseToToml(c));
  for (const ChannelGroup& g : result.groups) WriteCsv(folder / g.file, result.time, g.channels);
  if (!result.load_values.empty()) {
    std::vector<Channel> channels;
    channels.push_back(Channel{"wheel_position", "m", result.load_wheel_positions});
    for (size_t k = 0; k < result.load_offsets.size(); ++k) {
      Channel ch;
      std::ostringstream name;
      name << "q_at_" << result.load_offsets[k] * 1000 << "mm";
      ch.name = name.str();
      ch.unit = "N/m";
      ch.values.resize(result.load_values.size());
      for (size_t i = 0; i < result.load_values.size(); ++i)
        ch.values[i] = result.load_values[i][k];
      channels.push_back(std::move(ch));
    }
    WriteCsv(folder / "load_distribution.csv", result.load_times, channels);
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
  out << "\n  max |acceleration|:";
  for (const MassPeak& m : s.accelerations)
    out << " " << m.name << " " << m.max_abs_accel / 9.81 << " g;";
  out << "\n  wall time " << s.wall_time << " s, " << s.newton_iterations << " contact iterations"
      << " (at most " << s.max_newton_iterations << " in a step)\n";
  return out.str();
}

}  // namespace wt
