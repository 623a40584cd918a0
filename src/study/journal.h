// The progress of a study on disk: a folder beside the study's output ("<out>.progress/")
// holding study.json (what the study is: a fingerprint of its case, overrides and design) and
// points.jsonl, one line per finished point, appended as each finishes, so that a killed study
// loses no finished point and `--resume` runs only the others. A line cut short by the kill is
// dropped when the journal is reopened.
//
// Durability: each line is written (write(2)) at once, so a killed process (SIGKILL, the OOM
// killer, a job's time limit) loses nothing, the kernel holds the data; a background thread
// fsyncs the file at most kJournalSyncInterval after a write (group commit), so a machine that
// crashes loses at most the points of that interval. Syncing every line instead costs the
// coordinator about a millisecond a point (docs/scaling.md), its limit at many cores.
#pragma once

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace wt {

inline constexpr std::chrono::milliseconds kJournalSyncInterval{20};

class StudyJournal {
 public:
  // Creates `folder` with study.json holding `identity` (one JSON object), or with `resume`
  // reopens it: its identity must equal `identity` (else InputError: the progress belongs to
  // another study), and its finished lines are read. Without `resume`, an existing folder is
  // an InputError (pass --resume, or remove it) unless `restart` (then it is emptied).
  StudyJournal(const std::filesystem::path& folder, const std::string& identity, bool resume,
               bool restart);
  ~StudyJournal();
  StudyJournal(const StudyJournal&) = delete;
  StudyJournal& operator=(const StudyJournal&) = delete;

  // The lines finished before this run (resume), in file order.
  const std::vector<std::string>& finished() const { return finished_; }
  // Appends one line (no newline inside); the sync thread fsyncs it within
  // kJournalSyncInterval. Throws InputError if the disk refuses (this write or an earlier sync).
  void Append(const std::string& line);
  // Waits until every appended line is on disk (fsync). Throws InputError if it cannot be.
  void Sync();
  // Removes the folder (once the study's output is complete).
  void Remove();
  const std::filesystem::path& folder() const { return folder_; }

 private:
  void SyncLoop();
  void StopSyncThread();

  std::filesystem::path folder_;
  std::vector<std::string> finished_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool dirty_ = false, stop_ = false;
  std::string sync_error_;  // an fsync's failure, reported by the next Append or Sync
  std::thread sync_thread_;
};

// A 64-bit FNV-1a hash of `text` as 16 hex digits (the fingerprint of a study's inputs).
std::string Fingerprint(const std::string& text);

}  // namespace wt
