// Output-folder ownership through the real binary (issue 13): --overwrite never deletes a file
// wheeltrack did not write, --force-delete does and says so, `report -o` never replaces a user's
// file or a run's data, a killed run's staging folder is reported (not removed), a failed run
// removes the parent folders it created, and an enormous output is refused up front.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

std::vector<std::string> ShortSimulate(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"simulate", kPaperCase.string()};
  args.insert(args.end(), kShortRun.begin(), kShortRun.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("--out");
  args.push_back(out.string());
  return args;
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// The user's folder of the issue: summary.json = {} next to a thesis and a source tree.
void WriteUserFolder(const fs::path& folder) {
  fs::create_directories(folder / "src");
  WriteFile(folder / "summary.json", "{}");
  WriteFile(folder / "src" / "main.c", "int main(void) { return 0; }\n");
  WriteFile(folder / "thesis.tex", "\\documentclass{article}\n");
}

void ExpectUserFolderIntact(const fs::path& folder) {
  EXPECT_EQ(ReadFile(folder / "summary.json"), "{}");
  EXPECT_EQ(ReadFile(folder / "src" / "main.c"), "int main(void) { return 0; }\n");
  EXPECT_EQ(ReadFile(folder / "thesis.tex"), "\\documentclass{article}\n");
}

TEST(CliOwnership, OverwriteLeavesAFolderWithSummaryJsonAndUserFilesUntouched) {
  ScratchDir scratch("own-user-folder");
  const fs::path folder = scratch.path() / "work";
  WriteUserFolder(folder);
  const RunResult result = RunWheeltrack(ShortSimulate(folder, {"--overwrite"}), scratch.path());
  // The old rule took any summary.json for ours and deleted the thesis: now a refusal that names
  // the first foreign file and the flag that would delete it.
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(LineCount(result.err), 1) << result.err;
  EXPECT_EQ(FirstLine(result.err).rfind("wheeltrack: error: ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("'src/main.c', which wheeltrack did not write"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("--force-delete"), std::string::npos) << result.err;
  ExpectUserFolderIntact(folder);
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"work"}));  // no staging folder left
}

TEST(CliOwnership, OverwriteRefusesAFileAddedToARunFolderAndAcceptsItsReport) {
  ScratchDir scratch("own-added-file");
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(RunWheeltrack(ShortSimulate(run, {"--quiet", "--report"}), scratch.path()).exit_code,
            0);
  // The marker lists what the run wrote (report.html came later, and is a report of ours).
  const std::string marker = ReadFile(run / ".wheeltrack-run.json");
  EXPECT_NE(marker.find("\"command\": \"simulate\""), std::string::npos) << marker;
  EXPECT_NE(marker.find("\"rail.csv\""), std::string::npos) << marker;
  const RunResult again =
      RunWheeltrack(ShortSimulate(run, {"--quiet", "--overwrite"}), scratch.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;  // our own files and our report: replaced
  EXPECT_FALSE(fs::exists(run / "report.html"));

  WriteFile(run / "notes.txt", "measured on 3 May\n");
  const std::string summary = ReadFile(run / "summary.json");
  const RunResult refused =
      RunWheeltrack(ShortSimulate(run, {"--quiet", "--overwrite"}), scratch.path());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(LineCount(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("'notes.txt', which wheeltrack did not write"), std::string::npos)
      << refused.err;
  EXPECT_EQ(ReadFile(run / "notes.txt"), "measured on 3 May\n");
  EXPECT_EQ(ReadFile(run / "summary.json"), summary);  // the old run is left as it was
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"run"}));
}

TEST(CliOwnership, ForceDeleteReplacesAnyFolderAndSaysSo) {
  ScratchDir scratch("own-force");
  const fs::path folder = scratch.path() / "work";
  WriteUserFolder(folder);
  const RunResult result =
      RunWheeltrack(ShortSimulate(folder, {"--quiet", "--force-delete"}), scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // One stderr line says what went: the user asked for it, but must see that it happened.
  EXPECT_NE(result.err.find("wheeltrack: warning: --force-delete: deleted the previous " +
                            folder.string()),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(folder / "thesis.tex"));
  EXPECT_TRUE(fs::exists(folder / ".wheeltrack-run.json"));
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"work"}));
}

TEST(CliOwnership, ReportNeverReplacesAUserFileOrRunDataAndNamesTheRealErrno) {
  ScratchDir scratch("own-report");
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(RunWheeltrack(ShortSimulate(run, {"--quiet"}), scratch.path()).exit_code, 0);
  const fs::path notes = scratch.path() / "notes.txt";
  WriteFile(notes, "my notes\n");
  const std::string summary = ReadFile(run / "summary.json");

  const RunResult over_notes =
      RunWheeltrack({"report", run.string(), "-o", notes.string()}, scratch.path());
  EXPECT_EQ(over_notes.exit_code, 2) << over_notes.err;
  EXPECT_EQ(FirstLine(over_notes.err), "wheeltrack: error: " + notes.string() +
                                           ": -o: exists and is not a report wheeltrack wrote; "
                                           "it is left untouched (choose another file or "
                                           "remove it)");
  EXPECT_EQ(ReadFile(notes), "my notes\n");

  const RunResult over_data = RunWheeltrack(
      {"report", run.string(), "-o", (run / "summary.json").string()}, scratch.path());
  EXPECT_EQ(over_data.exit_code, 2) << over_data.err;
  EXPECT_NE(over_data.err.find("names a data file of its run folder"), std::string::npos)
      << over_data.err;
  EXPECT_EQ(ReadFile(run / "summary.json"), summary);

  // The errno of the failure, not "Success".
  const RunResult into_folder =
      RunWheeltrack({"report", run.string(), "-o", scratch.path().string()}, scratch.path());
  EXPECT_EQ(into_folder.exit_code, 2) << into_folder.err;
  EXPECT_EQ(FirstLine(into_folder.err), "wheeltrack: error: " + scratch.path().string() +
                                            ": -o: cannot write the report: Is a directory");

  // A report of ours is replaced, and nothing else was written on the way.
  const fs::path page = scratch.path() / "page.html";
  for (int i = 0; i < 2; ++i) {
    const RunResult ok =
        RunWheeltrack({"report", run.string(), "-o", page.string()}, scratch.path());
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
  }
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"notes.txt", "page.html", "run"}));
}

// Waits until `parent` holds a staging folder (".run.partial-N") with its marker, up to 30 s
// or until `child` exits.
fs::path WaitForStaging(const fs::path& parent, pid_t child) {
  for (int i = 0; i < 3000 && waitpid(child, nullptr, WNOHANG) == 0; ++i) {
    for (const auto& entry : fs::directory_iterator(parent))
      if (entry.path().filename().string().rfind(".run.partial-", 0) == 0 &&
          fs::exists(entry.path() / ".wheeltrack-run.json"))
        return entry.path();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return {};
}

TEST(CliOwnership, AKilledRunsStagingFolderIsReportedWithItsRemovalCommandAndKept) {
  ScratchDir scratch("own-killed");
  const fs::path run = scratch.path() / "run";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A run long enough to be killed while it computes.
    execl(kBinary.c_str(), "wheeltrack", "simulate", kPaperCase.c_str(), "--set",
          "simulation.duration=0.4", "--quiet", "--out", run.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path staging = WaitForStaging(scratch.path(), child);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_FALSE(staging.empty()) << "the run never staged its folder";
  ASSERT_TRUE(fs::exists(staging));  // SIGKILL leaves it: nothing can run on SIGKILL

  const RunResult next =
      RunWheeltrack(ShortSimulate(scratch.path() / "next", {"--quiet"}), scratch.path());
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(LineCount(next.err), 1) << next.err;
  EXPECT_EQ(FirstLine(next.err).rfind("wheeltrack: warning: " + staging.string() +
                                          " is a stale staging folder: process " +
                                          std::to_string(child) + " that wrote it is gone;",
                                      0),
            0u)
      << next.err;
  EXPECT_NE(next.err.find("rm -rf '" + staging.string() + "'"), std::string::npos) << next.err;
  // Reported, never removed: only the user decides.
  EXPECT_TRUE(fs::exists(staging));
  EXPECT_TRUE(fs::exists(scratch.path() / "next" / "summary.json"));
}

TEST(CliOwnership, AFailedRunRemovesTheParentFoldersItCreated) {
  ScratchDir scratch("own-parents");
  fs::create_directory(scratch.path() / "a");
  const RunResult result = RunWheeltrack(
      ShortSimulate(
          scratch.path() / "a" / "b" / "c" / "d" / "run",
          {"--set", "contact.max_iterations=1", "--set", "contact.newton_tolerance=1e-30"}),
      scratch.path());
  EXPECT_EQ(result.exit_code, 4) << result.err;
  // a/ was there before: it stays; b/c/d were the run's: they go with it.
  EXPECT_TRUE(fs::is_directory(scratch.path() / "a"));
  EXPECT_TRUE(fs::is_empty(scratch.path() / "a"));
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"a"}));
}

TEST(CliOwnership, AnOutputAboveMaxOutputGbIsRefusedBeforeAnythingIsWritten) {
  ScratchDir scratch("own-max-output");
  const RunResult result = RunWheeltrack(
      ShortSimulate(scratch.path() / "run", {"--max-output-gb", "0.0001"}), scratch.path());
  // The paper case for 10 ms, every 10th step: 201 rows x 54 columns, about 0.29 MB > 0.1 MB
  // (the run writes 0.31 MB).
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(LineCount(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("--max-output-gb: the run would write about"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find(" rows x "), std::string::npos) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_TRUE(scratch.Entries().empty());
}

TEST(CliOwnership, AnOutputAbove200MbIsAnnouncedBeforeTheRun) {
  ScratchDir scratch("own-warn-output");
  std::error_code ec;
  if (fs::space(scratch.path(), ec).available < 2e9) GTEST_SKIP() << "under 2 GB free";
  // The 2M steps of every output (about 1.6 GB written), made to fail at its first step:
  // the warning comes before the computation, and the failed run leaves nothing.
  const RunResult result =
      RunWheeltrack({"simulate", kPaperCase.string(), "--set", "simulation.time_step=2e-7", "--set",
                     "contact.max_iterations=1", "--set", "contact.newton_tolerance=1e-30", "--out",
                     (scratch.path() / "run").string()},
                    scratch.path());
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_EQ(FirstLine(result.err),
            "wheeltrack: warning: the run will write about 1.74 GB of CSV (2000002 rows x 54 "
            "columns)");
  EXPECT_TRUE(scratch.Entries().empty());
}

TEST(CliOwnership, SweepOverwriteRefusesAUserFolderToo) {
  ScratchDir scratch("own-sweep");
  const fs::path folder = scratch.path() / "work";
  WriteUserFolder(folder);
  std::vector<std::string> args = {"sweep", kPaperCase.string(), "--range",
                                   "vehicle.speed_kmh=40:50:10"};
  args.insert(args.end(), kShortRun.begin(), kShortRun.end());
  for (const char* arg : {"--threads", "1", "--overwrite", "--out"}) args.push_back(arg);
  args.push_back(folder.string());
  const RunResult result = RunWheeltrack(args, scratch.path());
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("'src/main.c', which wheeltrack did not write"), std::string::npos)
      << result.err;
  ExpectUserFolderIntact(folder);
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"work"}));
}

TEST(CliOwnership, CalibrateTakesForceDeleteAndMarksItsFolder) {
  ScratchDir scratch("own-calibrate");
  const fs::path twin = kSourceDir / "data/cases/twin-short.toml";
  const RunResult synth = RunWheeltrack(
      {"synth", twin.string(), "--channel", "s8=rail_accel:node=71", "--rate", "25600", "--noise",
       "10", "--seed", "3", "--out", (scratch.path() / "trace.csv").string()},
      scratch.path());
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  // One free parameter and two iterations: the folder handling is what is tested.
  const std::string spec = TinyDepthSpec(2);
  WriteFile(scratch.path() / "spec.toml", spec);
  const fs::path folder = scratch.path() / "work";
  WriteUserFolder(folder);
  const RunResult refused = RunWheeltrack(
      {"calibrate", "spec.toml", "--overwrite", "--out", folder.string()}, scratch.path());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("'src/main.c', which wheeltrack did not write"), std::string::npos)
      << refused.err;
  ExpectUserFolderIntact(folder);

  const RunResult forced = RunWheeltrack(
      {"calibrate", "spec.toml", "--force-delete", "--out", folder.string()}, scratch.path());
  ASSERT_TRUE(forced.exit_code == 0 || forced.exit_code == 4) << forced.err;
  EXPECT_NE(forced.err.find("wheeltrack: warning: --force-delete: deleted the previous"),
            std::string::npos)
      << forced.err;
  EXPECT_FALSE(fs::exists(folder / "thesis.tex"));
  const std::string marker = ReadFile(folder / ".wheeltrack-run.json");
  EXPECT_NE(marker.find("\"command\": \"calibrate\""), std::string::npos) << marker;
  EXPECT_NE(marker.find("\"calibration.json\""), std::string::npos) << marker;
}

}  // namespace
}  // namespace wt::cli_test
