// The CLI's commands, thin wrappers that parse nothing and call the library.
#pragma once

#include <string>
#include <vector>

#include "study/design.h"

namespace wt {

struct SimulateOptions {
  std::string case_file;
  std::vector<std::string> overrides;  // --set key=value
  std::string out;                     // run folder; default runs/<name>
  bool overwrite = false;
  bool force_delete = false;   // replace any existing --out folder
  double max_output_gb = 2.0;  // refuse a run whose CSV output is estimated above this
  bool quiet = false;
};
int RunSimulate(const SimulateOptions& options);

struct SweepOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  DesignOptions design;  // --range, --grid, --sample/--samples/--vary/--seed, --points
  std::string out;
  bool overwrite = false;
  bool force_delete = false;
  int threads = 0;                 // per process; 0 = every core (one per rank under MPI)
  bool resume = false;             // continue the study whose progress is beside --out
  std::string shard;               // "i/N": only the points p with p % N == i - 1
  std::vector<std::string> merge;  // shard folders to join into --out (no points run)
  // Outputs (ScalarOutputs names) whose Sobol indices a saltelli design reports; empty: the
  // peak force, the impact force ratio, the first impact's time, the contact-loss time and
  // every mass's acceleration.
  std::vector<std::string> sensitivity;
};
// docs/user-guide.md, "Studies": a sweep over a design, on threads or MPI ranks, with its
// progress journaled for --resume.
int RunSweep(const SweepOptions& options);

struct BenchOptions {
  std::string case_file;  // may be empty when calibration_spec is given
  std::vector<std::string> overrides;
  int repeat = 5;  // timed runs of the fast solver (median)
  bool quiet = false;
  bool throughput = true;  // time two evaluations in two threads (threads_speedup)
  bool eval = true;        // time a calibration's evaluation (eval_*; cli/bench_eval.h)
  // --eval-set KEY=VALUE: replaces the evaluation setting of that KEY, or adds one
  // (cli/bench_eval.h, DefaultEvalSettings()).
  std::vector<std::string> eval_settings;
  std::string calibration_spec;          // --calibration: also run this spec as calibrate would
  bool IsValid(std::string* why) const;  // repeat >= 1, a case or a spec, KEY=VALUE settings
};
// Prints one JSON object: the modal solver against the direct one (docs/performance.md), a
// calibration's evaluation and, with a spec, a whole calibration.
int RunBench(const BenchOptions& options);

// The values of FROM:TO:STEP (inclusive of TO within round-off). Throws InputError.
std::vector<double> ParseRange(const std::string& text, std::string* key);

}  // namespace wt
