// wheeltrack: vertical vehicle-track dynamics with a wheel flat.
// Exit codes: 0 ok; 2 bad input (one line naming file, key and reason); 3 internal error;
// 4 a simulation that could not complete (diverged, no convergence); 130 interrupted (Ctrl-C).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/interrupt.h"
#include "cli/calibrate.h"
#include "cli/commands.h"
#include "core/spec.h"
#include "model/case_io.h"
#include "report/report.h"

namespace {

// Error messages go out on one line, whatever the library put in them.
std::string OneLine(std::string text) {
  for (char& ch : text)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// The folder a command writes when --out is not given, named as the command names it:
// runs/<name><suffix>, with the name from the file after the --set overrides ("name=...").
// Used by --report, which needs the folder after the command. An unreadable file gives ""
// (the command itself then fails on it).
std::string DefaultFolder(const std::string& file, const std::vector<std::string>& overrides,
                          const std::string& fallback_name, const std::string& suffix) {
  try {
    toml::table doc = wt::ReadTomlFile(file);
    for (const std::string& o : overrides) {
      const size_t eq = o.find('=');
      if (eq != std::string::npos && o.substr(0, eq) == "name")
        wt::SetByPath(doc, "name", o.substr(eq + 1));
    }
    const std::string name = doc["name"].value<std::string>().value_or(fallback_name);
    return (std::filesystem::path("runs") / (name + suffix)).string();
  } catch (const wt::InputError&) {
    return "";
  }
}

// Writes RUN_DIR/report.html (or `out`) and says where, unless quiet.
void Report(const std::string& folder, const std::string& out, bool quiet) {
  const std::filesystem::path written = wt::report::WriteReport(folder, out);
  if (!quiet) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(written, ec);
    std::cout << "report: " << written.string() << " (" << (bytes + 512) / 1024 << " KiB)\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wheeltrack: vehicle-track vertical dynamics with a wheel flat", "wheeltrack"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("wheeltrack ") + WHEELTRACK_VERSION);

  wt::SimulateOptions simulate;
  CLI::App* sim = app.add_subcommand("simulate", "Simulate a case and write a run folder");
  sim->add_option("case", simulate.case_file, "Case file (TOML)")->required();
  sim->add_option("--set", simulate.overrides, "Override a setting: key=value (repeatable)");
  sim->add_option("--out", simulate.out, "Run folder (default runs/<case name>)");
  sim->add_flag("--overwrite", simulate.overwrite, "Replace an existing run folder");
  sim->add_flag("--quiet", simulate.quiet, "Print nothing on success");
  bool simulate_report = false;
  sim->add_flag("--report", simulate_report, "Also write the HTML report, RUN_DIR/report.html");

  wt::SweepOptions sweep;
  CLI::App* sw = app.add_subcommand("sweep", "Run a parameter sweep in parallel threads");
  sw->add_option("case", sweep.case_file, "Case file (TOML)")->required();
  sw->add_option("--range", sweep.range, "KEY=FROM:TO:STEP")->required();
  sw->add_option("--set", sweep.overrides, "Override a setting: key=value (repeatable)");
  sw->add_option("--out", sweep.out, "Sweep folder (default runs/<case name>-sweep)");
  sw->add_option("--threads", sweep.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 4096));
  sw->add_flag("--overwrite", sweep.overwrite, "Replace an existing folder");
  bool sweep_report = false;
  sw->add_flag("--report", sweep_report, "Also write the HTML report, DIR/report.html");

  wt::calib::CalibrateOptions calibrate;
  wt::BenchOptions bench;
  CLI::App* ben = app.add_subcommand(
      "bench", "Time the modal solver against the direct one and print one JSON object");
  ben->add_option("case", bench.case_file, "Case file (TOML)")->required();
  ben->add_option("--set", bench.overrides, "Override a setting: key=value (repeatable)");
  ben->add_option("--repeat", bench.repeat, "Timed runs of the modal solver (median)")
      ->check(CLI::Range(1, 1000));
  ben->add_flag("--quiet", bench.quiet, "No progress lines on stderr");
  ben->add_flag_callback(
      "--no-throughput", [&bench] { bench.throughput = false; },
      "Skip the two-thread throughput runs (threads_speedup is null)");
  CLI::App* cal = app.add_subcommand("calibrate", "Fit parameters to traces and targets");
  cal->add_option("spec", calibrate.spec_file, "Calibration spec (TOML)")->required();
  cal->add_option("--set", calibrate.overrides, "Override a spec key: key=value (repeatable)");
  cal->add_option("--out", calibrate.out, "Result folder (default runs/<spec name>)");
  cal->add_flag("--overwrite", calibrate.overwrite, "Replace an existing result folder");
  bool calibrate_report = false;
  cal->add_flag("--report", calibrate_report, "Also write the HTML report, DIR/report.html");

  wt::calib::SynthOptions synth;
  CLI::App* syn = app.add_subcommand("synth", "Write synthetic measurements from known truth");
  syn->add_option("case", synth.case_file, "Case file (TOML)")->required();
  syn->add_option("--set", synth.overrides, "Override a setting: key=value (repeatable)");
  syn->add_option("--channel", synth.channels,
                  "NAME=OUTPUT[:LOCATION], e.g. s8=rail_accel:node=71, w=mass_accel:contact_mass")
      ->required();
  syn->add_option("--rate", synth.rate_hz, "Sampling rate (Hz)")->required();
  syn->add_option("--noise", synth.noise, "Noise standard deviation (channel unit)");
  syn->add_option("--noise-fraction", synth.noise_fraction,
                  "Noise standard deviation as a fraction of the channel's RMS");
  syn->add_option("--offset", synth.offset_s, "Time offset (s): model time = measured + offset");
  syn->add_option("--seed", synth.seed, "Noise seed");
  syn->add_option("--out", synth.out, "CSV file to write")->required();
  syn->add_flag("--overwrite", synth.overwrite, "Replace an existing file");

  std::string report_folder, report_file;
  CLI::App* rep = app.add_subcommand(
      "report", "Write a self-contained HTML report of a simulate, sweep or calibrate folder");
  rep->add_option("run_dir", report_folder,
                  "The folder (with summary.json, sweep.json or calibration.json)")
      ->required();
  rep->add_option("-o,--output", report_file, "HTML file to write (default RUN_DIR/report.html)");

  CLI::App* reference = app.add_subcommand(
      "config-reference", "Print the reference of every case key (docs/config-reference.md)");
  bool spec_reference = false;
  reference->add_flag("--calibration", spec_reference,
                      "Print the calibration spec keys instead (docs/calibration-reference.md)");

  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  // CLI11 would only say "A subcommand is required" for a misspelt one.
  if (const std::string first = argv[1]; !first.empty() && first[0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* command : app.get_subcommands({})) {
      known = known || command->get_name() == first;
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    if (!known) {
      std::cerr << "wheeltrack: error: unknown command '" << OneLine(first)
                << "' (commands: " << names << "; see wheeltrack --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "wheeltrack: error: " << OneLine(e.what()) << " (see wheeltrack --help)\n";
    return 2;
  }
  wt::InstallInterruptHandler();
  try {
    if (*sim) {
      if (simulate_report && simulate.out.empty())
        simulate.out = DefaultFolder(simulate.case_file, simulate.overrides, "case", "");
      const int status = wt::RunSimulate(simulate);
      if (status == 0 && simulate_report) Report(simulate.out, "", simulate.quiet);
      return status;
    }
    if (*sw) {
      if (sweep_report && sweep.out.empty())
        sweep.out = DefaultFolder(sweep.case_file, sweep.overrides, "case", "-sweep");
      const int status = wt::RunSweep(sweep);
      // 4: every value failed; the folder is written all the same.
      if ((status == 0 || status == 4) && sweep_report) Report(sweep.out, "", false);
      return status;
    }
    if (*cal) {
      if (calibrate_report && calibrate.out.empty())
        calibrate.out = DefaultFolder(calibrate.spec_file, calibrate.overrides, "calibration", "");
      const int status = wt::calib::RunCalibrateCommand(calibrate);
      // 4: the fit did not converge; the folder is written all the same.
      if ((status == 0 || status == 4) && calibrate_report) Report(calibrate.out, "", false);
      return status;
    }
    if (*ben) return wt::RunBench(bench);
    if (*rep) {
      Report(report_folder, report_file, false);
      return 0;
    }
    if (*syn) return wt::calib::RunSynthCommand(synth);
    if (*reference) {
      std::cout << (spec_reference ? wt::calib::CalibrationReferenceDocument()
                                   : wt::ConfigReference());
      return 0;
    }
  } catch (const wt::InputError& e) {
    std::cerr << "wheeltrack: error: " << OneLine(e.what()) << "\n";
    return 2;
  } catch (const wt::Interrupted&) {
    std::cerr << "wheeltrack: interrupted; no output folder was written\n";
    return 130;
  } catch (const wt::SimulationError& e) {
    std::cerr << "wheeltrack: simulation failed: " << OneLine(e.what()) << "\n";
    return 4;
  } catch (const std::bad_alloc&) {
    std::cerr << "wheeltrack: internal error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "wheeltrack: internal error: " << OneLine(e.what()) << "\n";
    return 3;
  }
  return 3;
}
