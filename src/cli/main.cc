// wheeltrack: vertical vehicle-track dynamics with a wheel flat.
// Exit codes: 0 ok; 2 bad input (one line naming file, key and reason); 3 internal error;
// 4 a simulation that could not complete (diverged, no convergence).
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.h"
#include "io/case_io.h"
#include "io/errors.h"

int main(int argc, char** argv) {
  CLI::App app{"wheeltrack: vehicle-track vertical dynamics with a wheel flat"};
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
  sw->add_option("--threads", sweep.threads, "Worker threads (default: all cores)");
  sw->add_flag("--overwrite", sweep.overwrite, "Replace an existing folder");

  CLI::App* reference =
      app.add_subcommand("config-reference", "Print the reference of every case key (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "wheeltrack: error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (*sim) return wt::RunSimulate(simulate);
    if (*sw) return wt::RunSweep(sweep);
    if (*reference) {
      std::cout << wt::ConfigReference();
      return 0;
    }
  } catch (const wt::InputError& e) {
    std::cerr << "wheeltrack: error: " << e.what() << "\n";
    return 2;
  } catch (const wt::SimulationError& e) {
    std::cerr << "wheeltrack: simulation failed: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "wheeltrack: internal error: " << e.what() << "\n";
    return 3;
  }
  return 3;
}
