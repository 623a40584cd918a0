// The exit-cleanup registry: what InternalError (WT_CHECK) removes before exiting with status 3,
// so that a failed invariant leaves no staged .partial folder behind.
#include "base/exit_cleanup.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/errors.h"
#include "io/run_folder.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path path = fs::temp_directory_path() /
                        ("wheeltrack-exit-cleanup-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(path);
  fs::create_directories(path / "inner");
  std::ofstream(path / "inner" / "data.csv") << "time [s]\n";
  return path;
}

TEST(ExitCleanup, RemovesRegisteredPathsAndNotUnregisteredOnes) {
  const fs::path kept = Scratch("kept"), removed = Scratch("removed");
  const int kept_token = RegisterExitCleanup(kept);
  RegisterExitCleanup(removed);
  UnregisterExitCleanup(kept_token);
  RunExitCleanup();
  EXPECT_FALSE(fs::exists(removed));  // recursively, with its contents
  EXPECT_TRUE(fs::exists(kept / "inner" / "data.csv"));
  // The registry is empty afterwards: a second run removes nothing.
  const fs::path later = Scratch("later");
  RunExitCleanup();
  EXPECT_TRUE(fs::exists(later));
  fs::remove_all(kept);
  fs::remove_all(later);
}

TEST(ExitCleanup, StagedDirectoryIsRegisteredUntilCommitted) {
  const fs::path parent = Scratch("staged");
  {
    StagedDirectory staged(parent / "run", false);
    ASSERT_TRUE(fs::exists(staged.path()));
    RunExitCleanup();  // as InternalError would
    EXPECT_FALSE(fs::exists(staged.path()));
  }
  {
    StagedDirectory staged(parent / "run", false);
    staged.Commit();
  }
  RunExitCleanup();  // the committed folder is no longer registered
  EXPECT_TRUE(fs::exists(parent / "run"));
  fs::remove_all(parent);
}

TEST(ExitCleanupDeathTest, InternalErrorRemovesTheStagedFolderAndExitsWith3) {
  const fs::path parent = Scratch("death");
  auto fail_during_a_run = [&] {
    StagedDirectory staged(parent / "run", false);
    std::ofstream(staged.path() / "rail.csv") << "time [s]\n";
    WT_CHECK(false, "provoked by the test");
  };
  EXPECT_EXIT(fail_during_a_run(), ::testing::ExitedWithCode(3), "internal error.*provoked");
  // Only the scratch folder's own content is left: no .run.partial-* folder.
  for (const auto& entry : fs::directory_iterator(parent))
    EXPECT_EQ(entry.path().filename(), "inner") << "left behind: " << entry.path();
  fs::remove_all(parent);
}

}  // namespace
}  // namespace wt
