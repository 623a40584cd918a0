// The interrupt contract of simulate and sweep through the real binary (docs/reliability.md):
// SIGINT or SIGTERM ends the run with exit status 130 within a bounded time; simulate leaves no
// folder; sweep keeps the values that finished, marks the others "not run" and says so in
// sweep.json ("interrupted": true). calibrate's is in calibrate_interrupt_test.cc.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <string>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

// The time from the signal to the exit: the runs check the flag every 1024 steps (~0.05 s of
// the paper case on this machine); 3 s leaves room for a loaded machine and the process start.
constexpr double kExitWithinS = 3.0;

struct Signalled {
  int status = -1;    // exit status (WEXITSTATUS), -1 if killed by the signal itself
  double wall_s = 0;  // from the start to the exit
  std::string err;
};

// Runs `args` in `dir`, sends `signal` after `after_s` seconds (timeout --preserve-status).
Signalled RunAndSignal(const fs::path& dir, const std::string& args, const char* signal,
                       double after_s) {
  const std::string command = "cd " + ShellQuote(dir.string()) +
                              " && timeout --preserve-status -s " + signal + " " +
                              std::to_string(after_s) + " " + ShellQuote(kBinary.string()) + " " +
                              args + " >out.txt 2>err.txt";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  Signalled s;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) s.status = WEXITSTATUS(status);
  s.err = ReadFile(dir / "err.txt");
  return s;
}

void ExpectNoPartialFolder(const ScratchDir& dir) {
  for (const std::string& name : dir.Entries())
    EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
}

// The paper case takes ~3.5 s; SIGTERM after 1 s stops it mid-run.
TEST(CliInterrupt, SimulateStopsOnSigtermWith130AndLeavesNoFolder) {
  ScratchDir dir("interrupt-simulate");
  const Signalled s = RunAndSignal(
      dir.path(), "simulate " + ShellQuote(kPaperCase.string()) + " --out run", "TERM", 1.0);
  EXPECT_EQ(s.status, 130) << s.err;
  EXPECT_LT(s.wall_s, 1.0 + kExitWithinS);
  EXPECT_NE(s.err.find("wheeltrack: interrupted; no output folder was written"), std::string::npos)
      << s.err;
  EXPECT_FALSE(fs::exists(dir.path() / "run"));
  ExpectNoPartialFolder(dir);
}

// An 8M-step run (the paper case at dt = 5e-8 s): its output buffers (~4 GB) take many seconds
// to allocate and fill before the first step. SIGTERM after 1.5 s used to wait for all of them
// (measured: exit 25 s after the signal, at 3.9 GB); the recorder now checks the flag between
// channels.
TEST(CliInterrupt, ALongRunStopsWhileItsBuffersAreAllocated) {
  ScratchDir dir("interrupt-long");
  // simulate refuses to start a run whose ~7 GB of CSV the disk cannot take.
  std::error_code ec;
  const fs::space_info space = fs::space(dir.path(), ec);
  if (ec || space.available < 10e9) GTEST_SKIP() << "less than 10 GB free for the estimate";
  const Signalled s = RunAndSignal(
      dir.path(),
      "simulate " + ShellQuote(kPaperCase.string()) +
          " --set simulation.time_step=5e-8 --max-output-gb 100 --out run",  // ~7 GB of CSV
      "TERM", 1.5);
  EXPECT_EQ(s.status, 130) << s.err;
  EXPECT_LT(s.wall_s, 1.5 + kExitWithinS);
  EXPECT_FALSE(fs::exists(dir.path() / "run"));
  ExpectNoPartialFolder(dir);
}

// Three points on one thread: 0.01 s of simulated time (~0.05 s of compute), then 0.41 s and
// 0.81 s (seconds each; a study's point records no histories, so 0.2 s ran within the second).
// SIGINT after 1 s: the first has finished, the second is stopped during its run, the third
// never starts.
TEST(CliInterrupt, SweepStopsOnSigintWith130AndKeepsWhatFinished) {
  ScratchDir dir("interrupt-sweep");
  const Signalled s = RunAndSignal(dir.path(),
                                   "sweep " + ShellQuote(kPaperCase.string()) +
                                       " --range simulation.duration=0.01:0.81:0.4 --threads 1 "
                                       "--out sweep",
                                   "INT", 1.0);
  EXPECT_EQ(s.status, 130) << s.err;
  EXPECT_LT(s.wall_s, 1.0 + kExitWithinS);
  EXPECT_NE(s.err.find("wheeltrack: interrupted; 1 of 3 points finished"), std::string::npos)
      << s.err;
  ASSERT_TRUE(fs::exists(dir.path() / "sweep/sweep.json")) << s.err;
  const Json json = Json::Parse(ReadFile(dir.path() / "sweep/sweep.json"));
  EXPECT_TRUE(json["interrupted"].boolean);
  const std::vector<Json>& rows = json["rows"].array;
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["status"].string, "ok");
  EXPECT_EQ(rows[1]["status"].string, "not run");
  EXPECT_EQ(rows[2]["status"].string, "not run");
  const std::string csv = ReadFile(dir.path() / "sweep/sweep.csv");
  EXPECT_NE(csv.find(",not run,"), std::string::npos) << csv;
  // The finished point is also in the study's progress, for --resume (study_cli_test.cc).
  EXPECT_EQ(LineCount(ReadFile(dir.path() / "sweep.progress/points.jsonl")), 1);
  ExpectNoPartialFolder(dir);
}

// bench runs its last phase in two threads: a signal there used to escape a worker thread
// (std::terminate, exit 134). SIGTERM (a background job of a script ignores SIGINT) is sent as
// soon as bench announces that phase on stderr ("bench: throughput in two threads..."), polled
// every 10 ms; the twin-short phase lasts ~0.5 s. A run that finishes before the signal lands (exit
// 0) is retried, up to 3 times.
TEST(CliInterrupt, BenchEndsWith130InItsThreadedPhase) {
  ScratchDir dir("interrupt-bench");
  const std::string script =
      "cd " + ShellQuote(dir.path().string()) + " || exit 9; " + ShellQuote(kBinary.string()) +
      " bench " + ShellQuote((kSourceDir / "data/cases/twin-short.toml").string()) +
      " --repeat 1 >out.txt 2>err.txt & pid=$!; "
      "for i in $(seq 1 3000); do grep -q 'throughput in two threads' err.txt 2>/dev/null && "
      "break; sleep 0.01; done; kill -TERM $pid; wait $pid; exit $?";
  int status = -1;
  for (int attempt = 0; attempt < 3 && status != 130; ++attempt) {
    const int raw = std::system(("bash -c " + ShellQuote(script)).c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    status = WEXITSTATUS(raw);
    ASSERT_TRUE(status == 130 || status == 0)
        << "status " << status << ": " << ReadFile(dir.path() / "err.txt");
  }
  EXPECT_EQ(status, 130) << ReadFile(dir.path() / "err.txt");
  EXPECT_NE(ReadFile(dir.path() / "err.txt").find("bench: throughput in two threads"),
            std::string::npos);
}

// report reads a whole run folder before it writes one file: a signal while it reads (after
// 0.2 s of the ~0.7 s a paper-case report takes) ends it with 130 and no file.
TEST(CliInterrupt, ReportStopsOnSigintWith130AndWritesNoFile) {
  ScratchDir dir("interrupt-report");
  const RunResult run =
      RunWheeltrack({"simulate", kPaperCase.string(), "--out", "run", "--quiet"}, dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Signalled whole = RunAndSignal(dir.path(), "report run -o whole.html", "INT", 600);
  ASSERT_EQ(whole.status, 0) << whole.err;
  ASSERT_TRUE(fs::exists(dir.path() / "whole.html"));
  if (whole.wall_s < 0.4) GTEST_SKIP() << "the report took " << whole.wall_s << " s only";
  const Signalled s = RunAndSignal(dir.path(), "report run -o cut.html", "INT", 0.2);
  EXPECT_EQ(s.status, 130) << s.err;
  EXPECT_LT(s.wall_s, 0.2 + kExitWithinS);
  EXPECT_FALSE(fs::exists(dir.path() / "cut.html"));
  ExpectNoPartialFolder(dir);
}

// synth simulates (~3.5 s for the paper case) before it writes its CSV: SIGTERM after 1 s ends
// it with 130 and no file.
TEST(CliInterrupt, SynthStopsOnSigtermWith130AndWritesNoFile) {
  ScratchDir dir("interrupt-synth");
  const Signalled s = RunAndSignal(dir.path(),
                                   "synth " + ShellQuote(kPaperCase.string()) +
                                       " --channel a=rail_accel:node=71 --rate 20000 --out t.csv",
                                   "TERM", 1.0);
  EXPECT_EQ(s.status, 130) << s.err;
  EXPECT_LT(s.wall_s, 1.0 + kExitWithinS);
  EXPECT_EQ(dir.Entries(), (std::set<std::string>{"out.txt", "err.txt"}));
}

}  // namespace
}  // namespace wt::cli_test
