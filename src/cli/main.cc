// wheeltrack: vertical vehicle-track dynamics with a wheel flat.
// Exit codes: 0 ok; 2 bad input (one line naming file, key and reason); 3 internal error;
// 4 a simulation that could not complete (diverged, no convergence); 130 interrupted (Ctrl-C).
#include <CLI/CLI.hpp>
#include <iostream>
#include <new>
#include <string>

#include "calibrate.h"
#include "cli/commands.h"
#include "io/case_io.h"
#include "io/errors.h"
#include "io/interrupt.h"

namespace {

// Error messages go out on one line, whatever the library put in them.
std::string OneLine(std::string text) {
  for (char& ch : text)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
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

  wt::SweepOptions sweep;
  CLI::App* sw = app.add_subcommand("sweep", "Run a parameter sweep in parallel threads");
  sw->add_option("case", sweep.case_file, "Case file (TOML)")->required();
  sw->add_option("--range", sweep.range, "KEY=FROM:TO:STEP")->required();
  sw->add_option("--set", sweep.overrides, "Override a setting: key=value (repeatable)");
  sw->add_option("--out", sweep.out, "Sweep folder (default runs/<case name>-sweep)");
  sw->add_option("--threads", sweep.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 4096));
  sw->add_flag("--overwrite", sweep.overwrite, "Replace an existing folder");

  wt::calib::CalibrateOptions calibrate;
  CLI::App* cal = app.add_subcommand("calibrate", "Fit parameters to traces and targets");
  cal->add_option("spec", calibrate.spec_file, "Calibration spec (TOML)")->required();
  cal->add_option("--set", calibrate.overrides, "Override a spec key: key=value (repeatable)");
  cal->add_option("--out", calibrate.out, "Result folder (default runs/<spec name>)");
  cal->add_flag("--overwrite", calibrate.overwrite, "Replace an existing result folder");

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
    if (*sim) return wt::RunSimulate(simulate);
    if (*sw) return wt::RunSweep(sweep);
    if (*cal) return wt::calib::RunCalibrateCommand(calibrate);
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
