// Result folders and files: staged creation (nothing appears unless complete), --overwrite,
// CSV layout.
#include "io/run_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"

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

}  // namespace
}  // namespace wt
