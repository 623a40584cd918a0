// The simulate command end to end on a short paper case, and the command line itself.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"
#include "model/case_io.h"

namespace wt::cli_test {
namespace {

// Runs the short paper case into `folder`; returns the result.
RunResult SimulateShort(const fs::path& work_dir, const fs::path& folder,
                        std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"simulate", kPaperCase.string()};
  args.insert(args.end(), kShortRun.begin(), kShortRun.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("--out");
  args.push_back(folder.string());
  return RunWheeltrack(args, work_dir);
}

// summary.json without its wall time, the one figure that differs between two runs.
std::string SummaryWithoutWallTime(const fs::path& folder) {
  std::string kept;
  for (const std::string& line : Lines(ReadFile(folder / "summary.json")))
    if (line.find("\"wall_time_s\"") == std::string::npos) kept += line + "\n";
  return kept;
}

TEST(CliSimulate, ShortRunWritesTheSummaryAndUnitNamedCsvs) {
  ScratchDir scratch("simulate");
  const fs::path run = scratch.path() / "run";
  const RunResult result = SimulateShort(scratch.path(), run);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("results: " + run.string()), std::string::npos) << result.out;
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"run"}));  // no .partial left

  const Json summary = Json::Parse(ReadFile(run / "summary.json"));
  for (const char* key :
       {"dofs", "static", "peak", "accel_g", "impacts", "contact_loss", "wall_time_s"})
    EXPECT_TRUE(summary.Has(key)) << key;
  EXPECT_GT(summary["dofs"].number, 0);
  for (const char* key : {"wheel_load_N", "penetration_m", "rail_deflection_m"})
    EXPECT_TRUE(summary["static"].Has(key)) << key;
  for (const char* key : {"contact_force_N", "time_s"})
    EXPECT_TRUE(summary["peak"].Has(key)) << key;
  // The static wheel load carries the whole vehicle: (110 + 640 + 700 + 8743) kg g.
  EXPECT_NEAR(summary["static"]["wheel_load_N"].number, 10193.0 * 9.81, 1e-6 * 10193.0 * 9.81);
  EXPECT_GT(summary["static"]["penetration_m"].number, 0.0);
  EXPECT_EQ(summary["impacts"].kind, Json::Kind::kArray);
  EXPECT_EQ(summary["contact_loss"].kind, Json::Kind::kArray);
  const Case paper = LoadCase(kPaperCase.string());
  ASSERT_EQ(summary["accel_g"].object.size(), paper.vehicle.names.size());
  for (const std::string& name : paper.vehicle.names)
    EXPECT_TRUE(summary["accel_g"].Has(name)) << name;

  const std::regex unit_named(R"([A-Za-z0-9_.\-]+ \[[^\[\]]+\])");
  for (const char* file : {"rail.csv", "track.csv", "vehicle.csv", "contact.csv",
                           "load_distribution.csv", "wheel_profile.csv"}) {
    ASSERT_TRUE(fs::exists(run / file)) << file;
    const std::vector<std::string> lines = Lines(ReadFile(run / file));
    ASSERT_GE(lines.size(), 2u) << file;
    const std::vector<std::string> header = SplitCsvLine(lines[0]);
    EXPECT_EQ(header[0], std::string(file) == "wheel_profile.csv" ? "theta [rad]" : "time [s]");
    for (const std::string& column : header)
      EXPECT_TRUE(std::regex_match(column, unit_named)) << file << ": '" << column << "'";
    EXPECT_EQ(SplitCsvLine(lines[1]).size(), header.size()) << file;
  }
  // 0.01 s in steps of 5e-6 s, every 10th written, plus t = 0.
  EXPECT_EQ(Lines(ReadFile(run / "rail.csv")).size(), 1u + 2000 / 10 + 1);
  EXPECT_TRUE(fs::exists(run / "case.resolved.toml"));
}

TEST(CliSimulate, ResolvedCaseRerunsToTheSameSummary) {
  ScratchDir scratch("rerun");
  const fs::path first = scratch.path() / "first", second = scratch.path() / "second";
  ASSERT_EQ(SimulateShort(scratch.path(), first, {"--quiet"}).exit_code, 0);
  const RunResult rerun = RunWheeltrack(
      {"simulate", (first / "case.resolved.toml").string(), "--out", second.string(), "--quiet"},
      scratch.path());
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(rerun.out, "");  // --quiet
  EXPECT_EQ(SummaryWithoutWallTime(second), SummaryWithoutWallTime(first));
  EXPECT_EQ(ReadFile(second / "case.resolved.toml"), ReadFile(first / "case.resolved.toml"));
  EXPECT_EQ(ReadFile(second / "contact.csv"), ReadFile(first / "contact.csv"));
}

TEST(CliSimulate, ExistingFolderNeedsOverwriteAndIsLeftIntactWithout) {
  ScratchDir scratch("existing");
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(SimulateShort(scratch.path(), run, {"--quiet"}).exit_code, 0);
  const std::string old_summary = ReadFile(run / "summary.json");

  const RunResult refused =
      SimulateShort(scratch.path(), run, {"--set", "vehicle.speed_kmh=50", "--quiet"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(LineCount(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("already exists"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadFile(run / "summary.json"), old_summary);
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"run"}));

  const RunResult replaced = SimulateShort(
      scratch.path(), run, {"--set", "vehicle.speed_kmh=50", "--overwrite", "--quiet"});
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_NE(ReadFile(run / "summary.json"), old_summary);
  EXPECT_NE(ReadFile(run / "case.resolved.toml").find("speed_kmh = 50.0"), std::string::npos);
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"run"}));  // no run.old, no .partial
}

TEST(CliSimulate, FailedSimulationExitsWith4AndLeavesNoFolder) {
  ScratchDir scratch("diverged");
  const RunResult result = SimulateShort(
      scratch.path(), scratch.path() / "run",
      {"--set", "contact.max_iterations=1", "--set", "contact.newton_tolerance=1e-30"});
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_EQ(LineCount(result.err), 1) << result.err;
  EXPECT_EQ(result.err.rfind("wheeltrack: simulation failed: ", 0), 0u) << result.err;
  EXPECT_TRUE(scratch.Entries().empty());
}

TEST(CliCommandLine, NoArgumentsPrintsUsageAndFails) {
  ScratchDir scratch("usage");
  const RunResult result = RunWheeltrack({}, scratch.path());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("Usage: wheeltrack"), std::string::npos) << result.err;
  for (const char* command : {"simulate", "sweep", "config-reference"})
    EXPECT_NE(result.err.find(command), std::string::npos) << command;
}

TEST(CliCommandLine, HelpAndVersionSucceed) {
  ScratchDir scratch("help");
  const RunResult help = RunWheeltrack({"--help"}, scratch.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Usage: wheeltrack"), std::string::npos) << help.out;
  const RunResult simulate_help = RunWheeltrack({"simulate", "--help"}, scratch.path());
  EXPECT_EQ(simulate_help.exit_code, 0);
  EXPECT_NE(simulate_help.out.find("--overwrite"), std::string::npos) << simulate_help.out;
  const RunResult version = RunWheeltrack({"--version"}, scratch.path());
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, std::string("wheeltrack ") + WHEELTRACK_VERSION + "\n");
}

TEST(CliCommandLine, ConfigReferencePrintsTheGeneratedMarkdown) {
  ScratchDir scratch("reference");
  const RunResult result = RunWheeltrack({"config-reference"}, scratch.path());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.out == ConfigReference());
  EXPECT_EQ(result.out.rfind("# Configuration reference\n", 0), 0u);
}

}  // namespace
}  // namespace wt::cli_test
