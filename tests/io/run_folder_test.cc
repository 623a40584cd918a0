// Result folders and files: staged creation (nothing appears unless complete), the ownership
// marker and --overwrite / --force-delete, stale staging folders, CSV layout, write errors.
#include "io/run_folder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/json.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

class IoRunOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    parent_ = fs::temp_directory_path() /
              ("wheeltrack-io-run-output-" + std::to_string(getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(parent_);
    fs::create_directories(parent_);
  }
  void TearDown() override { fs::remove_all(parent_); }

  std::set<std::string> Entries() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(parent_))
      names.insert(entry.path().filename().string());
    return names;
  }

  fs::path parent_;
};

TEST_F(IoRunOutputTest, FolderAppearsOnlyOnCommit) {
  const fs::path target = parent_ / "run";
  {
    StagedDirectory staged(target, false);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_EQ(staged.path().parent_path(), parent_);
    EXPECT_EQ(staged.path().filename().string().rfind(".run.partial-", 0), 0u);
    WriteText(staged.path() / "summary.json", "{}\n");
    staged.Commit();
  }
  EXPECT_EQ(Entries(), (std::set<std::string>{"run"}));
  EXPECT_EQ(ReadFile(target / "summary.json"), "{}\n");
}

TEST_F(IoRunOutputTest, AbandonedStagingLeavesNothing) {
  {
    StagedDirectory staged(parent_ / "run", false);
    WriteText(staged.path() / "half.csv", "time [s]\n");
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(IoRunOutputTest, TrailingSlashNamesTheSameFolder) {
  StagedDirectory staged(parent_.string() + "/run/", false);
  EXPECT_EQ(staged.target(), parent_ / "run");
  EXPECT_EQ(staged.path().parent_path(), parent_);
}

TEST_F(IoRunOutputTest, ExistingFolderNeedsOverwriteAndOnlyARunFolderIsReplaced) {
  const fs::path target = parent_ / "run";
  fs::create_directory(target);
  WriteText(target / "summary.json", "old\n");
  EXPECT_THROW(StagedDirectory(target, false), InputError);
  EXPECT_EQ(ReadFile(target / "summary.json"), "old\n");
  {
    StagedDirectory staged(target, true);
    WriteText(staged.path() / "summary.json", "new\n");
    staged.Commit();
  }
  EXPECT_EQ(ReadFile(target / "summary.json"), "new\n");
  EXPECT_EQ(Entries(), (std::set<std::string>{"run"}));

  const fs::path foreign = parent_ / "papers";
  fs::create_directory(foreign);
  WriteText(foreign / "thesis.tex", "precious\n");
  try {
    StagedDirectory staged(foreign, true);
    FAIL() << "--overwrite would have deleted a folder that is not a run folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--out");
    EXPECT_NE(std::string(e.what()).find("only replaces a wheeltrack run folder"),
              std::string::npos);
  }
  EXPECT_EQ(ReadFile(foreign / "thesis.tex"), "precious\n");
  EXPECT_THROW(StagedDirectory(parent_ / "papers" / "thesis.tex", true), InputError);
  EXPECT_EQ(ReadFile(foreign / "thesis.tex"), "precious\n");
}

TEST_F(IoRunOutputTest, UnwritableParentIsAOneLineInputError) {
  WriteText(parent_ / "file", "x\n");
  try {
    StagedDirectory staged(parent_ / "file" / "run", false);
    FAIL() << "a folder below a regular file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--out");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_EQ(Entries(), (std::set<std::string>{"file"}));
}

TEST_F(IoRunOutputTest, CsvHeaderNamesUnitsAndRowsHoldNineDigits) {
  const std::vector<double> time = {0.0, 1e-5};
  const std::vector<Channel> channels = {{"contact_force", "N", {1.0 / 3.0, 2e5}},
                                         {"penetration", "m", {-1e-5, 0.0}}};
  WriteCsv(parent_ / "contact.csv", time, channels);
  EXPECT_EQ(ReadFile(parent_ / "contact.csv"),
            "time [s],contact_force [N],penetration [m]\n"
            "0,0.333333333,-1e-05\n"
            "1e-05,200000,0\n");
  WriteCsv(parent_ / "profile.csv", time, channels, "theta [rad]");
  EXPECT_EQ(ReadFile(parent_ / "profile.csv").rfind("theta [rad],contact_force [N]", 0), 0u);
}

TEST_F(IoRunOutputTest, AtomicCsvAppearsWhole) {
  const std::vector<double> time = {0.0};
  const std::vector<Channel> channels = {{"s8", "m/s^2", {0.5}}};
  WriteCsvAtomically(parent_ / "trace.csv", time, channels);
  EXPECT_EQ(ReadFile(parent_ / "trace.csv"), "time [s],s8 [m/s^2]\n0,0.5\n");
  EXPECT_EQ(Entries(), (std::set<std::string>{"trace.csv"}));  // no trace.csv.partial
  EXPECT_THROW(WriteCsvAtomically(parent_ / "missing" / "trace.csv", time, channels), InputError);
  EXPECT_EQ(Entries(), (std::set<std::string>{"trace.csv"}));
}

TEST_F(IoRunOutputTest, CommittedFolderHasAMarkerListingEveryFileWritten) {
  const fs::path target = parent_ / "run";
  {
    StagedDirectory staged(target, StagingOptions{false, false, "simulate"});
    // While staging, the marker names this process, so that a later run can tell it alive.
    const std::optional<RunMarker> staging = ReadRunMarker(staged.path());
    ASSERT_TRUE(staging.has_value());
    EXPECT_TRUE(staging->staging);
    EXPECT_EQ(staging->pid, static_cast<long>(getpid()));
    EXPECT_GT(staging->process_start, 0);
    WriteText(staged.path() / "summary.json", "{}\n");
    fs::create_directory(staged.path() / "sub");
    WriteText(staged.path() / "sub" / "a.csv", "x\n");
    staged.Commit();
  }
  const std::optional<RunMarker> marker = ReadRunMarker(target);
  ASSERT_TRUE(marker.has_value());
  EXPECT_FALSE(marker->staging);
  EXPECT_EQ(marker->command, "simulate");
  EXPECT_EQ(marker->files, (std::vector<std::string>{"sub/a.csv", "summary.json"}));
  EXPECT_EQ(WhyNotReplaceable(target), "");
}

TEST_F(IoRunOutputTest, OverwriteRefusesAFileTheMarkerDoesNotListAndForceDeleteDoesNot) {
  const fs::path target = parent_ / "run";
  {
    StagedDirectory staged(target, StagingOptions{false, false, "sweep"});
    WriteText(staged.path() / "sweep.json", "{}\n");
    staged.Commit();
  }
  WriteText(target / "notes.txt", "mine\n");
  EXPECT_EQ(WhyNotReplaceable(target), "it holds 'notes.txt', which wheeltrack did not write");
  try {
    StagedDirectory staged(target, true);
    FAIL() << "--overwrite would have deleted a user's notes.txt";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--out");
    EXPECT_NE(std::string(e.what()).find("--force-delete"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(target / "notes.txt"), "mine\n");
  // A report of ours in the folder is ours too.
  fs::remove(target / "notes.txt");
  WriteText(target / "report.html", std::string("<head>\n") + kReportGeneratorTag + "\n");
  EXPECT_EQ(WhyNotReplaceable(target), "");
  WriteText(target / "notes.txt", "mine\n");
  {
    StagedDirectory staged(target, StagingOptions{true, true, "sweep"});
    WriteText(staged.path() / "sweep.json", "{\"new\": 1}\n");
    staged.Commit();
  }
  EXPECT_FALSE(fs::exists(target / "notes.txt"));
  EXPECT_EQ(ReadFile(target / "sweep.json"), "{\"new\": 1}\n");
}

TEST_F(IoRunOutputTest, LegacyFolderWithoutMarkerIsOursOnlyWithOnlyOurFileNames) {
  const fs::path legacy = parent_ / "legacy";
  fs::create_directory(legacy);
  WriteText(legacy / "summary.json", "{}\n");
  WriteText(legacy / "rail.csv", "time [s]\n");
  EXPECT_EQ(WhyNotReplaceable(legacy), "");
  // The folder of the issue: a summary.json among a user's sources and thesis.
  fs::create_directory(legacy / "src");
  WriteText(legacy / "src" / "main.c", "int main;\n");
  WriteText(legacy / "thesis.tex", "precious\n");
  EXPECT_EQ(WhyNotReplaceable(legacy), "it holds 'src/main.c', which wheeltrack did not write");
  // An invalid marker is no marker: the legacy rule applies, and the marker file is foreign.
  const fs::path fake = parent_ / "fake";
  fs::create_directory(fake);
  WriteText(fake / kRunMarkerFile, "{\"format\": \"other\", \"version\": 1, \"files\": []}");
  WriteText(fake / "summary.json", "{}\n");
  EXPECT_FALSE(ReadRunMarker(fake).has_value());
  EXPECT_EQ(WhyNotReplaceable(fake),
            "it holds '.wheeltrack-run.json', which wheeltrack did not write");
  EXPECT_TRUE(IsRunFolderDataFile(legacy / "summary.json"));
  EXPECT_FALSE(IsRunFolderDataFile(legacy / "report.html"));
}

TEST_F(IoRunOutputTest, ForceDeleteNeverReplacesTheCurrentFolder) {
  const fs::path here = parent_ / "here";
  fs::create_directories(here / "deeper");
  const fs::path before = fs::current_path();
  fs::current_path(here / "deeper");
  EXPECT_THROW(StagedDirectory(here, StagingOptions{true, true, ""}), InputError);
  fs::current_path(before);
  EXPECT_TRUE(fs::is_directory(here / "deeper"));
}

TEST_F(IoRunOutputTest, StaleStagingFolderOfADeadProcessIsReportedAndKept) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // `child` is now a pid no process has (until reused)
  const fs::path dead = parent_ / ".run.partial-123";
  fs::create_directory(dead);
  Json marker = {{"format", kRunMarkerFormat},
                 {"version", kRunMarkerVersion},
                 {"command", "simulate"},
                 {"state", "staging"},
                 {"pid", child},
                 {"process_start", 1},
                 {"files", Json::array()}};
  WriteText(dead / kRunMarkerFile, marker.dump());
  // A live run's staging folder (this process, its true start time) is not stale.
  const fs::path alive = parent_ / ".other.partial-7";
  {
    StagedDirectory staged(parent_ / "other", false);
    fs::rename(staged.path(), alive);
    const auto stale = StaleStagingFolders(parent_);
    ASSERT_EQ(stale.size(), 1u);
    EXPECT_EQ(stale[0].first, dead);
    EXPECT_EQ(stale[0].second, "process " + std::to_string(child) + " that wrote it is gone");
    fs::rename(alive, staged.path());
  }
  // The same pid with another start time: the number was reused by a new process.
  marker["pid"] = static_cast<long>(getpid());
  WriteText(dead / kRunMarkerFile, marker.dump());
  ASSERT_EQ(StaleStagingFolders(parent_).size(), 1u);
  EXPECT_NE(StaleStagingFolders(parent_)[0].second.find("reused"), std::string::npos);
  {
    StagedDirectory staged(parent_ / "run", false);  // warns, never removes
  }
  EXPECT_TRUE(fs::exists(dead / kRunMarkerFile));
}

TEST_F(IoRunOutputTest, AbandonedStagingRemovesOnlyTheParentsItCreated) {
  fs::create_directory(parent_ / "a");
  {
    StagedDirectory staged(parent_ / "a" / "b" / "c" / "run", false);
    EXPECT_TRUE(fs::is_directory(parent_ / "a" / "b" / "c"));
  }
  EXPECT_TRUE(fs::is_directory(parent_ / "a"));
  EXPECT_TRUE(fs::is_empty(parent_ / "a"));
  {
    StagedDirectory staged(parent_ / "a" / "b" / "run", false);
    staged.Commit();
  }
  EXPECT_TRUE(fs::is_directory(parent_ / "a" / "b" / "run"));
}

TEST_F(IoRunOutputTest, AFullDeviceIsReportedAsNoSpaceLeftWithTheFileName) {
  // /dev/full fails every write with ENOSPC, as a full disk does.
  try {
    WriteText("/dev/full", "x");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write the file: No space left on device");
  }
  const std::vector<double> time = {0.0};
  const std::vector<Channel> channels = {{"s8", "m/s^2", {0.5}}};
  EXPECT_THROW(WriteCsv("/dev/full", time, channels), InputError);
  try {
    WriteTextAtomically(parent_, "x", "report", "-o");
    FAIL() << "a report over a folder was written";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(), "cannot write the report: Is a directory");
  }
}

}  // namespace
}  // namespace wt
