// Ctrl-C during a calibration: the run stops cleanly, exits 130, and writes its best point
// and its evaluation log (issue 6, "Nothing lost").
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

TEST(CliCalibrateInterrupt, SigintWritesTheBestPointAndTheLog) {
  ScratchDir dir("interrupt");
  const RunResult synth =
      RunWheeltrack({"synth", (kSourceDir / "data/cases/twin-short.toml").string(), "--channel",
                     "s8=rail_accel:node=71", "--rate", "25600", "--noise-fraction", "0.05",
                     "--offset", "0.0008", "--seed", "1", "--out", "trace.csv"},
                    dir.path());
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  WriteFile(dir.path() / "spec.toml",
            "format_version = 1\nname = \"interrupted\"\nbase_case = \"" +
                (kSourceDir / "data/cases/twin-short.toml").string() +
                "\"\n"
                "[[parameter]]\nkey = \"track.support.pad_stiffness\"\ninitial = 182e6\n"
                "lower = 50e6\nupper = 400e6\n"
                "[[parameter]]\nkey = \"wheel.defect.depth\"\ninitial = 0.0013\n"
                "lower = 0.0003\nupper = 0.003\n"
                "[[trace]]\nfile = \"trace.csv\"\n[[trace.channel]]\ncolumn = \"s8\"\n"
                "output = \"rail_accel\"\nnode = 71\nnoise_sd = 11.63\n"
                "offset = { initial = 0.0, lower = -0.002, upper = 0.002, fit = true }\n"
                "[optimizer]\nmethod = \"ceres_lm\"\nthreads = 2\n"
                // Eight starts, all run, from offsets as given: ~40 s of work.
                "strategy = \"direct\"\nstarts = 8\nstop_at_success = false\n");
  // SIGINT after 3 s, well inside the time the fit takes; --preserve-status returns our code.
  const std::string command =
      "cd " + ShellQuote(dir.path().string()) + " && timeout --preserve-status -s INT 3 " +
      ShellQuote(kBinary.string()) + " calibrate spec.toml --out fit >out.txt 2>err.txt";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << ReadFile(dir.path() / "err.txt");
  ASSERT_TRUE(fs::exists(dir.path() / "fit/calibration.json"));
  EXPECT_NE(ReadFile(dir.path() / "fit/calibration.json").find("\"interrupted\""),
            std::string::npos);
  const std::string log = ReadFile(dir.path() / "fit/evaluations.csv");
  EXPECT_GE(LineCount(log), 2) << "the evaluation log has no rows";
  EXPECT_TRUE(fs::exists(dir.path() / "fit/case.fitted.toml"));
  for (const std::string& name : dir.Entries())
    EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
}

}  // namespace
}  // namespace wt::cli_test
