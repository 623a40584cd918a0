// The progress of a study on disk: a folder beside the study's output ("<out>.progress/")
// holding study.json (what the study is: a fingerprint of its case, overrides and design) and
// points.jsonl, one line per finished point, appended and fsynced as each finishes, so that a
// killed study (SIGKILL, a node that fails) loses no finished point and `--resume` runs only
// the others. A line cut short by the kill is dropped when the journal is reopened.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wt {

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
  // Appends one line (no newline inside) and fsyncs it. Throws InputError if the disk refuses.
  void Append(const std::string& line);
  // Removes the folder (once the study's output is complete).
  void Remove();
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  std::vector<std::string> finished_;
  int fd_ = -1;
};

// A 64-bit FNV-1a hash of `text` as 16 hex digits (the fingerprint of a study's inputs).
std::string Fingerprint(const std::string& text);

}  // namespace wt
