// Studies through the binary: a design's table in input order whatever the threads, a study
// killed halfway (SIGKILL) and resumed gives the uninterrupted table with no point run twice,
// shards merged give the one-run table, and a saltelli design reports Sobol indices.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

// Short runs of the paper case (the direct solver, 2 ms): a few tens of ms a point.
const std::vector<std::string> kStudyRun = {"--set", "simulation.duration=0.002", "--set",
                                            "output.every=10"};
const std::vector<std::string> kLhs200 = {"--sample",  "lhs",
                                          "--samples", "200",
                                          "--vary",    "track.support.pad_stiffness=1e8:3e8:log",
                                          "--vary",    "vehicle.speed_kmh=40:120",
                                          "--seed",    "7"};

RunResult Study(const fs::path& dir, const std::string& out, std::vector<std::string> design,
                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"sweep", kPaperCase.string()};
  args.insert(args.end(), kStudyRun.begin(), kStudyRun.end());
  args.insert(args.end(), design.begin(), design.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("--out");
  args.push_back(out);
  return RunWheeltrack(args, dir);
}

nlohmann::json ReadJson(const fs::path& file) { return nlohmann::json::parse(ReadFile(file)); }

TEST(CliStudy, GridTableIsInInputOrderWhateverTheThreads) {
  ScratchDir dir("study-grid");
  // The first three points simulate 5x longer than the last three: on 2 threads the later
  // points finish first.
  const std::vector<std::string> grid = {"--grid", "simulation.duration=0.01,0.002", "--grid",
                                         "vehicle.speed_kmh=40,80,120"};
  const RunResult one = Study(dir.path(), "one", grid, {"--threads", "1"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const RunResult two = Study(dir.path(), "two", grid, {"--threads", "2"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::string csv = ReadFile(dir.path() / "one/sweep.csv");
  EXPECT_EQ(ReadFile(dir.path() / "two/sweep.csv"), csv);
  const std::vector<std::string> lines = Lines(csv);
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[1].rfind("0,0.01,40,ok,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[6].rfind("5,0.002,120,ok,", 0), 0u) << lines[6];
  // No progress folder is left once the study is complete.
  EXPECT_EQ(dir.Entries(), (std::set<std::string>{"one", "two"}));
  // sweep.h5, read by Debian's h5py: the CSV's columns in order, numbers bit for bit (Python's
  // float() of the shortest text is the same double), words as UTF-8 strings.
  const std::string check =
      "import csv, math, sys, h5py\n"
      "g = h5py.File(sys.argv[1] + '/sweep.h5', 'r')['sweep']\n"
      "rows = list(csv.reader(open(sys.argv[1] + '/sweep.csv')))\n"
      "assert rows[0] == list(g.keys()), (rows[0], list(g.keys()))\n"
      "for j, name in enumerate(rows[0]):\n"
      "    for i, v in enumerate(g[name][()]):\n"
      "        t = rows[i + 1][j]\n"
      "        ok = v.decode() == t if isinstance(v, bytes) else (math.isnan(v) if t == '' "
      "else float(t) == v)\n"
      "        assert ok, (name, i, v, t)\n"
      "print('ok', len(rows) - 1, len(rows[0]))\n";
  WriteFile(dir.path() / "check_h5.py", check);
  const std::string command = "/usr/bin/python3 " +
                              ShellQuote((dir.path() / "check_h5.py").string()) + " " +
                              ShellQuote((dir.path() / "one").string()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  EXPECT_EQ(pclose(pipe), 0) << output;
  EXPECT_EQ(output.rfind("ok 6 ", 0), 0u) << output;
}

// Runs the 200-point study in the background and SIGKILLs it once `lines` points are in its
// journal; returns the journal lines at the kill.
std::vector<std::string> KillWhenJournalHas(const fs::path& dir, size_t lines) {
  std::string command = "cd " + ShellQuote(dir.string()) + " && exec " +
                        ShellQuote(kBinary.string()) + " sweep " + ShellQuote(kPaperCase.string());
  for (const auto* list : {&kStudyRun, &kLhs200})
    for (const std::string& a : *list) command += " " + ShellQuote(a);
  command += " --threads 2 --out killed >/dev/null 2>&1 & echo $!";
  FILE* pipe = popen(command.c_str(), "r");
  long pid = 0;
  if (fscanf(pipe, "%ld", &pid) != 1) ADD_FAILURE() << "no pid";
  pclose(pipe);
  const fs::path journal = dir / "killed.progress/points.jsonl";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (LineCount(ReadFile(journal)) < static_cast<int>(lines) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(static_cast<pid_t>(pid), SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return Lines(ReadFile(journal));
}

TEST(CliStudy, KilledHalfwayAndResumedGivesTheUninterruptedTableWithNoPointRunTwice) {
  ScratchDir dir("study-kill");
  const RunResult whole = Study(dir.path(), "whole", kLhs200, {"--threads", "2"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::vector<std::string> before = KillWhenJournalHas(dir.path(), 100);
  ASSERT_GE(before.size(), 100u);
  ASSERT_LT(before.size(), 200u) << "the study finished before the kill";
  EXPECT_FALSE(fs::exists(dir.path() / "killed"));
  std::map<size_t, double> wall_before;  // the finished points' wall times, as journaled
  for (const std::string& line : before) {
    if (line.empty() || line.back() != '}') continue;  // cut short by the kill
    const nlohmann::json j = nlohmann::json::parse(line);
    wall_before[j["point"].get<size_t>()] = j["wall_s"].get<double>();
  }
  const RunResult resumed = Study(dir.path(), "killed", kLhs200, {"--threads", "2", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadFile(dir.path() / "killed/sweep.csv"), ReadFile(dir.path() / "whole/sweep.csv"));
  const nlohmann::json json = ReadJson(dir.path() / "killed/sweep.json");
  // Counted: the resumed run computed exactly the points the journal lacked ...
  EXPECT_EQ(json["resumed"].get<size_t>(), wall_before.size());
  EXPECT_EQ(json["computed"].get<size_t>(), 200 - wall_before.size());
  // ... and every point the journal had kept its journaled run (the same wall time).
  for (const nlohmann::json& row : json["rows"]) {
    const auto it = wall_before.find(row["point"].get<size_t>());
    if (it != wall_before.end()) EXPECT_EQ(row["wall_s"].get<double>(), it->second);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "killed.progress"));
}

TEST(CliStudy, ShardsMergedGiveTheOneRunTable) {
  ScratchDir dir("study-shards");
  const std::vector<std::string> design = {"--sample", "sobol",  "--samples",
                                           "8",        "--vary", "wheel.defect.depth=0.0005:0.002"};
  ASSERT_EQ(Study(dir.path(), "all", design).exit_code, 0);
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const RunResult r = Study(dir.path(), std::string("s") + shard[0], design, {"--shard", shard});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Lines(ReadFile(dir.path() / "s2/sweep.csv")).size(), 1u + 3u);  // points 1, 4, 7
  const RunResult missing =
      RunWheeltrack({"sweep", "--merge", "s1", "s3", "--out", "m"}, dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("point 1 is in no shard given"), std::string::npos) << missing.err;
  const RunResult merged =
      RunWheeltrack({"sweep", "--merge", "s1", "s2", "s3", "--out", "m"}, dir.path());
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(ReadFile(dir.path() / "m/sweep.csv"), ReadFile(dir.path() / "all/sweep.csv"));
  const RunResult twice =
      RunWheeltrack({"sweep", "--merge", "s1", "s1", "--out", "m2"}, dir.path());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(LineCount(twice.err), 1) << twice.err;
  EXPECT_NE(twice.err.find("is in two shards"), std::string::npos) << twice.err;
  // The sweep.json of a one-key sweep of an earlier version, or of nothing: one line, exit 2.
  fs::create_directories(dir.path() / "old");
  WriteFile(dir.path() / "old/sweep.json", "{\"key\": \"vehicle.speed_kmh\", \"rows\": []}");
  const RunResult old = RunWheeltrack({"sweep", "--merge", "old", "--out", "m3"}, dir.path());
  EXPECT_EQ(old.exit_code, 2) << old.err;
  EXPECT_EQ(LineCount(old.err), 1) << old.err;
  EXPECT_NE(old.err.find("not the sweep.json of a study"), std::string::npos) << old.err;
  EXPECT_FALSE(fs::exists(dir.path() / "m3"));
}

TEST(CliStudy, ShardOptionsAndAFolderWithASlash) {
  ScratchDir dir("study-shard-options");
  const std::vector<std::string> grid = {"--grid", "vehicle.speed_kmh=40,60"};
  for (const char* bad : {"3/-1", "0/2", "3/2", "1", "a/b", " 1/2"}) {
    const RunResult r = Study(dir.path(), "x", grid, {"--shard", bad});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
  }
  // A shard with no point of a small study is done, not failed (a merge can depend on it).
  const RunResult empty = Study(dir.path(), "empty", grid, {"--shard", "3/3"});
  EXPECT_EQ(empty.exit_code, 0) << empty.err;
  // "s/" is the folder s; its progress s.progress, beside it, is gone once it is complete.
  const RunResult slash = Study(dir.path(), "s/", grid);
  ASSERT_EQ(slash.exit_code, 0) << slash.err;
  EXPECT_TRUE(fs::exists(dir.path() / "s/sweep.csv"));
  EXPECT_FALSE(fs::exists(dir.path() / "s/.progress"));
  EXPECT_FALSE(fs::exists(dir.path() / "s.progress"));
}

TEST(CliStudy, ResumeErrorsAreOneLine) {
  ScratchDir dir("study-resume-errors");
  const std::vector<std::string> grid = {"--grid", "vehicle.speed_kmh=40,60"};
  const RunResult nothing = Study(dir.path(), "x", grid, {"--resume"});
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_EQ(LineCount(nothing.err), 1) << nothing.err;
  EXPECT_NE(nothing.err.find("there is no study progress here to resume"), std::string::npos);
  // The progress of another study is refused, and kept.
  fs::create_directories(dir.path() / "y.progress");
  WriteFile(dir.path() / "y.progress/study.json", "{\"design\":\"other\"}\n");
  const RunResult other = Study(dir.path(), "y", grid, {"--resume"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("the progress here is of another study"), std::string::npos);
  const RunResult fresh = Study(dir.path(), "y", grid);
  EXPECT_EQ(fresh.exit_code, 2);
  EXPECT_NE(fresh.err.find("pass --resume to continue it, or --overwrite"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.path() / "y.progress/study.json"));
}

TEST(CliStudy, SaltelliDesignReportsSobolIndicesPerOutputAndKey) {
  ScratchDir dir("study-saltelli");
  const RunResult r =
      Study(dir.path(), "s",
            {"--sample", "saltelli", "--samples", "8", "--vary", "wheel.defect.depth=0.0005:0.002",
             "--vary", "vehicle.speed_kmh=40:120", "--sensitivity",
             "peak.contact_force_N,accel_g.wheelset"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(ReadFile(dir.path() / "s/sensitivity.csv"));
  ASSERT_EQ(lines.size(), 1u + 2u * 2u);
  EXPECT_EQ(lines[1].rfind("peak.contact_force_N,wheel.defect.depth,", 0), 0u) << lines[1];
  EXPECT_EQ(Lines(ReadFile(dir.path() / "s/sweep.csv")).size(), 1u + 8u * 4u);
  const nlohmann::json json = ReadJson(dir.path() / "s/sweep.json");
  EXPECT_TRUE(json["sensitivity"]["accel_g.wheelset"]["parameters"].contains("vehicle.speed_kmh"));
}

}  // namespace
}  // namespace wt::cli_test
