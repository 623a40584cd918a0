// The study journal (study/journal.h): lines survive a reopen, a line cut short by a kill is
// dropped, and the progress of another study is refused.
#include "study/journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/errors.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

class StudyJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("journal-" + std::to_string(getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Read(const std::string& name) {
    std::ifstream in(folder_ / name);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  fs::path folder_;
};

TEST_F(StudyJournalTest, LinesAreKeptAcrossAReopen) {
  {
    StudyJournal journal(folder_, "{\"a\":1}", false, false);
    EXPECT_TRUE(journal.finished().empty());
    journal.Append("{\"point\":0}");
    journal.Append("{\"point\":1}");
  }
  EXPECT_EQ(Read("points.jsonl"), "{\"point\":0}\n{\"point\":1}\n");
  StudyJournal again(folder_, "{\"a\":1}", true, false);
  ASSERT_EQ(again.finished().size(), 2u);
  EXPECT_EQ(again.finished()[1], "{\"point\":1}");
  again.Append("{\"point\":2}");
  EXPECT_EQ(Read("points.jsonl"), "{\"point\":0}\n{\"point\":1}\n{\"point\":2}\n");
  again.Remove();
  EXPECT_FALSE(fs::exists(folder_));
}

TEST_F(StudyJournalTest, ALineCutShortByAKillIsDroppedAndCutFromTheFile) {
  { StudyJournal journal(folder_, "{}", false, false); }
  std::ofstream(folder_ / "points.jsonl") << "{\"point\":0}\n{\"poi";
  StudyJournal journal(folder_, "{}", true, false);
  ASSERT_EQ(journal.finished().size(), 1u);
  journal.Append("{\"point\":1}");
  EXPECT_EQ(Read("points.jsonl"), "{\"point\":0}\n{\"point\":1}\n");
}

TEST_F(StudyJournalTest, AnotherStudysProgressIsRefused) {
  { StudyJournal journal(folder_, "{\"design\":\"a\"}", false, false); }
  try {
    StudyJournal journal(folder_, "{\"design\":\"b\"}", true, false);
    FAIL() << "resumed another study";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the progress here is of another study"),
              std::string::npos);
  }
  // Without --resume the progress is not silently lost ...
  EXPECT_THROW(StudyJournal(folder_, "{\"design\":\"a\"}", false, false), InputError);
  // ... unless the study starts over (--overwrite).
  StudyJournal fresh(folder_, "{\"design\":\"b\"}", false, true);
  EXPECT_TRUE(fresh.finished().empty());
}

TEST_F(StudyJournalTest, ResumeWithoutProgressIsAnError) {
  EXPECT_THROW(StudyJournal(folder_, "{}", true, false), InputError);
}

TEST(StudyFingerprint, IsFnv1a64) {
  // FNV-1a 64 reference values (Fowler, Noll, Vo; the empty string is the offset basis).
  EXPECT_EQ(Fingerprint(""), "cbf29ce484222325");
  EXPECT_EQ(Fingerprint("a"), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

// Group commit: a line is in the file (the kernel's) as soon as Append returns, whatever the
// sync thread has done; Sync() returns once it is on disk.
TEST(StudyJournalSync, ALineIsInTheFileAtOnceAndSyncWaits) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("journal-sync-" + std::to_string(getpid()));
  std::filesystem::remove_all(folder);
  StudyJournal journal(folder, "{}", false, false);
  for (int i = 0; i < 100; ++i) journal.Append("{\"point\":" + std::to_string(i) + "}");
  std::ifstream in(folder / "points.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 100);
  journal.Sync();
  journal.Append("{\"point\":100}");  // the sync thread runs again after Sync
  journal.Remove();
  EXPECT_FALSE(std::filesystem::exists(folder));
}

}  // namespace
}  // namespace wt
