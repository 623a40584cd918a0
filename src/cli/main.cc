// wheeltrack: vertical vehicle-track dynamics with a wheel flat.
// Exit codes: 0 ok; 2 bad input (one line naming file, key and reason); 3 internal error;
// 4 a simulation that could not complete (diverged, no convergence); 130 interrupted (Ctrl-C).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "base/allocator.h"
#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "cli/calibrate.h"
#include "cli/commands.h"
#include "cli/frequency_commands.h"
#include "core/spec.h"  // calibration/
#include "integration/dense_eigen.h"
#include "model/case_io.h"
#include "report/report.h"
#include "study/executor.h"
#ifdef WHEELTRACK_HAVE_MPI
#include "mpi/mpi_executor.h"
#endif

using wt::OneLine;

namespace {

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

// A command of the binary: its CLI11 subcommand (holding the parsed options) and what running
// it does.
struct Command {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

Command AddSimulateCommand(CLI::App& app) {
  auto simulate = std::make_shared<wt::SimulateOptions>();
  auto report = std::make_shared<bool>(false);
  CLI::App* sim = app.add_subcommand("simulate", "Simulate a case and write a run folder");
  sim->add_option("case", simulate->case_file, "Case file (TOML)")->required();
  sim->add_option("--set", simulate->overrides, "Override a setting: key=value (repeatable)");
  sim->add_option("--out", simulate->out, "Run folder (default runs/<case name>)");
  sim->add_flag("--overwrite", simulate->overwrite,
                "Replace an existing run folder wheeltrack wrote (nothing a user added)");
  sim->add_flag("--force-delete", simulate->force_delete,
                "Replace the --out folder whatever it holds (deletes it whole)");
  sim->add_option("--max-output-gb", simulate->max_output_gb,
                  "Refuse a run whose CSV output is estimated above this (GB, default 2)")
      ->check(CLI::PositiveNumber);
  sim->add_flag("--quiet", simulate->quiet, "Print nothing on success");
  sim->add_flag("--report", *report, "Also write the HTML report, RUN_DIR/report.html");
  return {sim, [simulate, report] {
            if (*report && simulate->out.empty())
              simulate->out = DefaultFolder(simulate->case_file, simulate->overrides, "case", "");
            const int status = wt::RunSimulate(*simulate);
            if (status == 0 && *report) Report(simulate->out, "", simulate->quiet);
            return status;
          }};
}

Command AddSweepCommand(CLI::App& app) {
  auto sweep = std::make_shared<wt::SweepOptions>();
  auto report = std::make_shared<bool>(false);
  wt::DesignOptions& design = sweep->design;
  CLI::App* sw = app.add_subcommand(
      "sweep", "Run a study: a range, a grid, a sampled design or a table of points");
  sw->add_option("case", sweep->case_file, "Case file (TOML); not needed with --merge");
  sw->add_option("--range", design.range, "KEY=FROM:TO:STEP: one key over a range");
  sw->add_option("--grid", design.grid,
                 "KEY=a,b,c or KEY=FROM:TO:STEP (repeatable: the full grid of the keys)");
  sw->add_option("--sample", design.sample,
                 "lhs | sobol | saltelli: points sampled over the --vary bounds (saltelli: "
                 "the design of Sobol indices, --samples base rows x (keys + 2) points)");
  sw->add_option("--samples", design.samples, "Points of --sample (saltelli: base rows)");
  sw->add_option("--vary", design.vary, "KEY=LO:HI or KEY=LO:HI:log (repeatable; with --sample)");
  sw->add_option("--seed", design.seed, "Seed of --sample (default 1)");
  sw->add_option("--points", design.points_file,
                 "CSV file: a header of case keys, then one row of values per point");
  sw->add_option("--sensitivity", sweep->sensitivity,
                 "Outputs whose Sobol indices a sampled design reports (comma-separated; "
                 "default: peak force, impact ratio, first impact time, contact loss, "
                 "accelerations)")
      ->delimiter(',');
  sw->add_option("--set", sweep->overrides, "Override a setting: key=value (repeatable)");
  sw->add_option("--out", sweep->out, "Sweep folder (default runs/<case name>-sweep)");
  sw->add_option("--threads", sweep->threads,
                 "Worker threads per process (default: all cores; 1 per rank under MPI)")
      ->check(CLI::Range(0, 4096));
  sw->add_flag("--resume", sweep->resume,
               "Continue the study whose progress is in OUT.progress/ (only missing points run)");
  sw->add_option("--shard", sweep->shard, "i/N: run only every N-th point, from the i-th");
  sw->add_option("--merge", sweep->merge, "Shard folders to join into --out (no case needed)")
      ->expected(1, -1);
  sw->add_flag("--overwrite", sweep->overwrite,
               "Replace an existing folder wheeltrack wrote (nothing a user added)");
  sw->add_flag("--force-delete", sweep->force_delete,
               "Replace the --out folder whatever it holds (deletes it whole)");
  sw->add_flag("--report", *report, "Also write the HTML report, DIR/report.html");
  return {sw, [sweep, report] {
            if (sweep->case_file.empty() && sweep->merge.empty())
              throw wt::InputError("sweep", "case", "give the case file (TOML)");
            if (*report && sweep->out.empty())
              sweep->out = DefaultFolder(sweep->case_file, sweep->overrides, "case", "-sweep");
            const int status = wt::RunSweep(*sweep);
            // 4: every value failed; the folder is written all the same.
            if ((status == 0 || status == 4) && *report && wt::IsCoordinatorProcess())
              Report(sweep->out, "", false);
            return status;
          }};
}

Command AddBenchCommand(CLI::App& app) {
  auto bench = std::make_shared<wt::BenchOptions>();
  CLI::App* ben = app.add_subcommand(
      "bench", "Time the modal solver against the direct one and print one JSON object");
  ben->add_option("case", bench->case_file, "Case file (TOML); optional with --calibration");
  ben->add_option("--set", bench->overrides, "Override a setting: key=value (repeatable)");
  ben->add_option("--eval-set", bench->eval_settings,
                  "Replace or add an evaluation setting: key=value (repeatable)");
  ben->add_option("--calibration", bench->calibration_spec,
                  "Also run this calibration spec as calibrate would (no output folder)");
  ben->add_option("--repeat", bench->repeat, "Timed runs of the modal solver (median)")
      ->check(CLI::Range(1, 1000));
  ben->add_flag("--quiet", bench->quiet, "No progress lines on stderr");
  ben->add_flag_callback(
      "--no-throughput", [bench] { bench->throughput = false; },
      "Skip the two-thread throughput runs (threads_speedup is null)");
  ben->add_flag_callback(
      "--no-eval", [bench] { bench->eval = false; },
      "Skip the calibration evaluations (eval_s and the other eval_* keys are null)");
  return {ben, [bench] { return wt::RunBench(*bench); }};
}

Command AddReceptanceCommand(CLI::App& app) {
  auto options = std::make_shared<wt::ReceptanceOptions>();
  auto report = std::make_shared<bool>(false);
  CLI::App* rec = app.add_subcommand(
      "receptance", "Frequency response (and decay rate) of the case's track, no vehicle");
  rec->add_option("case", options->case_file, "Case file (TOML)")->required();
  rec->add_option("--set", options->overrides, "Override a setting: key=value (repeatable)");
  rec->add_option("--excite", options->excite,
                  "Force point: rail:node=N, rail:x=X (m), sleeper:S or ballast:S:layer=L")
      ->required();
  rec->add_option("--respond", options->respond,
                  "Response point, same syntax (repeatable; default the force point)");
  rec->add_option("--from", options->from_hz, "Lowest frequency (Hz)")->check(CLI::PositiveNumber);
  rec->add_option("--to", options->to_hz, "Highest frequency (Hz)")->check(CLI::PositiveNumber);
  rec->add_option("--points", options->points, "Number of frequencies")
      ->check(CLI::Range(2, 1000000));
  rec->add_option("--spacing", options->spacing, "Frequency spacing: log or linear")
      ->check(CLI::IsMember({"log", "linear"}));
  rec->add_option("--quantity", options->quantity, "receptance, mobility or accelerance")
      ->check(CLI::IsMember({"receptance", "mobility", "accelerance"}));
  rec->add_flag("--decay-rate", options->decay_rate,
                "Also write decay_rate.csv: the EN 15461 track decay rate in 1/3-octave bands");
  rec->add_option("--decay-positions", options->decay_positions,
                  "Response distances from the force point for the decay rate (m; default "
                  "EN 15461's that fit on the track)");
  rec->add_option("--threads", options->threads,
                  "Threads over the frequencies (default: all cores)")
      ->check(CLI::Range(0, 4096));
  rec->add_option("--out", options->out, "Folder (default runs/<case name>-receptance)");
  rec->add_flag("--overwrite", options->overwrite,
                "Replace an existing folder wheeltrack wrote (nothing a user added)");
  rec->add_flag("--force-delete", options->force_delete,
                "Replace the --out folder whatever it holds (deletes it whole)");
  rec->add_flag("--quiet", options->quiet, "Print nothing on success");
  rec->add_flag("--report", *report, "Also write the HTML report, DIR/report.html");
  return {rec, [options, report] {
            if (*report && options->out.empty())
              options->out =
                  DefaultFolder(options->case_file, options->overrides, "case", "-receptance");
            const int status = wt::RunReceptance(*options);
            if (status == 0 && *report) Report(options->out, "", options->quiet);
            return status;
          }};
}

Command AddHammerCommand(CLI::App& app) {
  auto options = std::make_shared<wt::HammerOptions>();
  auto report = std::make_shared<bool>(false);
  CLI::App* ham = app.add_subcommand(
      "hammer", "Simulate a hammer test on the case's track and estimate its FRF (H1)");
  ham->add_option("case", options->case_file, "Case file (TOML)")->required();
  ham->add_option("--set", options->overrides, "Override a setting: key=value (repeatable)");
  ham->add_option("--at", options->at, "Hit point: rail:node=N or rail:x=X (m)")->required();
  ham->add_option("--respond", options->respond,
                  "Response point: rail:node=N, rail:x=X, sleeper:S, ballast:S:layer=L "
                  "(repeatable; default the hit point)");
  ham->add_option("--peak", options->peak_force_n, "Half-sine force peak (N)")
      ->check(CLI::PositiveNumber);
  ham->add_option("--pulse", options->pulse_s, "Half-sine duration (s)")
      ->check(CLI::PositiveNumber);
  ham->add_option("--record", options->record_s, "Recorded time after the hit (s)")
      ->check(CLI::PositiveNumber);
  ham->add_option("--exp-window", options->exponential_end,
                  "Exponential window's value at the record end, in [1e-6, 1]; 1 = none (it adds "
                  "the damping ratio sigma/omega)");
  ham->add_option("--from", options->from_hz, "Lowest frequency written (Hz)")
      ->check(CLI::PositiveNumber);
  ham->add_option("--to", options->to_hz,
                  "Highest frequency written (Hz; default min(1/--pulse, Nyquist))")
      ->check(CLI::PositiveNumber);
  ham->add_option("--out", options->out, "Folder (default runs/<case name>-hammer)");
  ham->add_flag("--overwrite", options->overwrite,
                "Replace an existing folder wheeltrack wrote (nothing a user added)");
  ham->add_flag("--force-delete", options->force_delete,
                "Replace the --out folder whatever it holds (deletes it whole)");
  ham->add_flag("--quiet", options->quiet, "Print nothing on success");
  ham->add_flag("--report", *report, "Also write the HTML report, DIR/report.html");
  return {ham, [options, report] {
            if (*report && options->out.empty())
              options->out =
                  DefaultFolder(options->case_file, options->overrides, "case", "-hammer");
            const int status = wt::RunHammer(*options);
            if (status == 0 && *report) Report(options->out, "", options->quiet);
            return status;
          }};
}

Command AddCalibrateCommand(CLI::App& app) {
  auto calibrate = std::make_shared<wt::calib::CalibrateOptions>();
  auto report = std::make_shared<bool>(false);
  CLI::App* cal = app.add_subcommand("calibrate", "Fit parameters to traces and targets");
  cal->add_option("spec", calibrate->spec_file, "Calibration spec (TOML)")->required();
  cal->add_option("--set", calibrate->overrides, "Override a spec key: key=value (repeatable)");
  cal->add_option("--out", calibrate->out, "Result folder (default runs/<spec name>)");
  cal->add_flag("--overwrite", calibrate->overwrite,
                "Replace an existing result folder wheeltrack wrote (nothing a user added)");
  cal->add_flag("--force-delete", calibrate->force_delete,
                "Replace the --out folder whatever it holds (deletes it whole)");
  cal->add_flag("--report", *report, "Also write the HTML report, DIR/report.html");
  return {cal, [calibrate, report] {
            if (*report && calibrate->out.empty())
              calibrate->out =
                  DefaultFolder(calibrate->spec_file, calibrate->overrides, "calibration", "");
            const int status = wt::calib::RunCalibrateCommand(*calibrate);
            // 4: the fit did not converge; the folder is written all the same.
            if ((status == 0 || status == 4) && *report) Report(calibrate->out, "", false);
            return status;
          }};
}

Command AddSynthCommand(CLI::App& app) {
  auto synth = std::make_shared<wt::calib::SynthOptions>();
  CLI::App* syn = app.add_subcommand("synth", "Write synthetic measurements from known truth");
  syn->add_option("case", synth->case_file, "Case file (TOML)")->required();
  syn->add_option("--set", synth->overrides, "Override a setting: key=value (repeatable)");
  syn->add_option("--channel", synth->channels,
                  "NAME=OUTPUT[:LOCATION], e.g. s8=rail_accel:node=71, w=mass_accel:contact_mass "
                  "(required for a trace)");
  syn->add_option("--rate", synth->rate_hz, "Sampling rate (Hz; required for a trace)");
  syn->add_option("--frf-excite", synth->frf_excite,
                  "Write an FRF CSV instead of a trace: the force's track point, e.g. "
                  "rail:node=156");
  syn->add_option("--frf-respond", synth->frf_respond,
                  "Response track point of the FRF (repeatable), e.g. sleeper:16");
  syn->add_option("--from", synth->from_hz, "FRF: lowest frequency (Hz)");
  syn->add_option("--to", synth->to_hz, "FRF: highest frequency (Hz)");
  syn->add_option("--points", synth->points, "FRF: frequencies, log-spaced");
  syn->add_flag("--decay-rate", synth->decay_rate,
                "With --frf-excite: write the track decay rate (one-third-octave bands from "
                "--from to --to, EN 15461 positions) instead of FRFs");
  syn->add_option("--phase-noise-deg", synth->phase_noise_deg,
                  "FRF: phase noise standard deviation (deg); --noise-fraction is the sd of "
                  "ln|H|");
  syn->add_option("--noise", synth->noise, "Noise standard deviation (channel unit)");
  syn->add_option("--noise-fraction", synth->noise_fraction,
                  "Noise standard deviation as a fraction of the channel's RMS");
  syn->add_option("--offset", synth->offset_s, "Time offset (s): model time = measured + offset");
  syn->add_option("--seed", synth->seed, "Noise seed");
  syn->add_option("--out", synth->out, "CSV file to write")->required();
  syn->add_flag("--overwrite", synth->overwrite, "Replace an existing file");
  return {syn, [synth, syn] {
            if (synth->frf_excite.empty() && syn->count("--rate") == 0)
              throw wt::InputError("--rate", "", "give the sampling rate of the trace (Hz)");
            return wt::calib::RunSynthCommand(*synth);
          }};
}

Command AddReportCommand(CLI::App& app) {
  auto folder = std::make_shared<std::string>(), file = std::make_shared<std::string>();
  CLI::App* rep = app.add_subcommand(
      "report", "Write a self-contained HTML report of a simulate, sweep or calibrate folder");
  rep->add_option("run_dir", *folder,
                  "The folder (with summary.json, sweep.json or calibration.json)")
      ->required();
  rep->add_option("-o,--output", *file, "HTML file to write (default RUN_DIR/report.html)");
  return {rep, [folder, file] {
            Report(*folder, *file, false);
            return 0;
          }};
}

Command AddConfigReferenceCommand(CLI::App& app) {
  auto calibration = std::make_shared<bool>(false);
  CLI::App* reference = app.add_subcommand(
      "config-reference", "Print the reference of every case key (docs/config-reference.md)");
  reference->add_flag("--calibration", *calibration,
                      "Print the calibration spec keys instead (docs/calibration-reference.md)");
  return {reference, [calibration] {
            std::cout << (*calibration ? wt::calib::CalibrationReferenceDocument()
                                       : wt::ConfigReference());
            return 0;
          }};
}

// CLI11 would only say "A subcommand is required" for a misspelt one: false (and a message)
// when the first argument names no command.
bool KnownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return true;
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return true;
  std::string names;
  bool known = false;
  for (const CLI::App* command : app.get_subcommands({})) {
    known = known || command->get_name() == first;
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  if (!known)
    std::cerr << "wheeltrack: error: unknown command '" << OneLine(first)
              << "' (commands: " << names << "; see wheeltrack --help)\n";
  return known;
}

// Runs the command given, mapping the errors to the exit codes of the header.
int RunCommand(const std::vector<Command>& commands) {
  try {
    for (const Command& command : commands)
      if (*command.cli) return command.run();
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

}  // namespace

int RunMain(int argc, char** argv) {
  CLI::App app{"wheeltrack: vehicle-track vertical dynamics with a wheel flat", "wheeltrack"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("wheeltrack ") + WHEELTRACK_VERSION);
  // In the order of `wheeltrack --help`.
  const std::vector<Command> commands = {
      AddSimulateCommand(app),   AddSweepCommand(app),  AddBenchCommand(app),
      AddReceptanceCommand(app), AddHammerCommand(app), AddCalibrateCommand(app),
      AddSynthCommand(app),      AddReportCommand(app), AddConfigReferenceCommand(app)};
  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  if (!KnownCommand(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "wheeltrack: error: " << OneLine(e.what()) << " (see wheeltrack --help)\n";
    return 2;
  }
  wt::InstallInterruptHandler();
  return RunCommand(commands);
}

// Started by mpirun: one rank of the job (mpi/mpi_executor.h). Rank 0 prints; the same error on
// every rank is printed once, one only a rank > 0 saw is printed "rank N: ..." (RunRank).
int main(int argc, char** argv) {
  wt::KeepFreedMemoryForReuse();  // before MPI and any thread (base/allocator.h)
  wt::UseSingleThreadedBlas();    // stops OpenBLAS's idle threads (integration/dense_eigen.h)
#ifdef WHEELTRACK_HAVE_MPI
  if (wt::StartedByMpiLauncher()) {
    wt::MpiSession session(&argc, &argv);
    wt::SetExecutorFactory(&wt::MakeMpiExecutor);
    wt::SetCoordinatorProcess(session.rank() == 0);  // study/executor.h
    return session.RunRank([&] { return RunMain(argc, argv); });
  }
#endif
  return RunMain(argc, argv);
}
