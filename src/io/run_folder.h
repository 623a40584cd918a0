// Writing result folders and files: a folder staged under a temporary name and renamed when
// complete (with an ownership marker listing what wheeltrack wrote in it), a file written under a
// temporary name and renamed, and CSV time histories with "name [unit]" headers.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wt {

// A named series with its unit: one CSV column.
struct Channel {
  std::string name;  // e.g. "node31_accel"
  std::string unit;  // e.g. "m/s^2"
  std::vector<double> values;
};

// The ownership marker every folder wheeltrack writes holds (docs/reliability.md): its format
// and version, the command, and the files it wrote (paths relative to the folder, '/'-separated,
// the marker itself not listed). While staging, it also names the writing process (pid and
// start time, in clock ticks since boot) so that a later run can tell a dead run's leftover.
inline constexpr const char* kRunMarkerFile = ".wheeltrack-run.json";
inline constexpr const char* kRunMarkerFormat = "wheeltrack-run-folder";
inline constexpr int kRunMarkerVersion = 1;
// The tag in the <head> of every HTML report wheeltrack writes (report/template.html).
inline constexpr const char* kReportGeneratorTag =
    "<meta name=\"generator\" content=\"wheeltrack report\">";

struct RunMarker {
  std::string command;             // "simulate", "sweep", "calibrate"
  bool staging = false;            // true while the run writes; false once committed
  long pid = 0;                    // the writing process (while staging)
  long long process_start = 0;     // its start time (/proc/PID/stat field 22)
  std::vector<std::string> files;  // relative paths of the files written
};

// The marker of `folder`, or nullopt when it has none or it is not a valid one.
std::optional<RunMarker> ReadRunMarker(const std::filesystem::path& folder);
// Why --overwrite must not replace `folder` (one clause naming the first file wheeltrack did
// not write), or "" when it may: an empty folder, a folder with a valid marker holding only the
// files the marker lists (and reports wheeltrack wrote), or a legacy run folder without a marker
// holding only file names wheeltrack writes, one of them summary.json, sweep.json or
// calibration.json.
std::string WhyNotReplaceable(const std::filesystem::path& folder);
// True when `file` is an HTML report wheeltrack wrote (kReportGeneratorTag in its head).
bool IsWheeltrackReport(const std::filesystem::path& file);
// True when `file` names a data file of the run folder it is in (listed by the folder's marker,
// the marker itself, or, in a legacy run folder, a file name wheeltrack writes there).
bool IsRunFolderDataFile(const std::filesystem::path& file);
// Staging folders (".NAME.partial-N", ".NAME.partial-N.old") in `parent` that no running
// process owns: a killed run's leftovers. Each comes with the reason, e.g. "process 123 is gone".
std::vector<std::pair<std::filesystem::path, std::string>> StaleStagingFolders(
    const std::filesystem::path& parent);

// How StagedDirectory treats an existing target.
struct StagingOptions {
  bool overwrite = false;     // replace a folder WhyNotReplaceable accepts
  bool force_delete = false;  // replace any folder (implies overwrite), saying so on stderr
  std::string command;        // recorded in the marker; "" = guessed from the files at Commit
};

// The checks StagedDirectory makes of an existing `target` (shown as `shown` in the error):
// throws InputError unless `target` is absent or `options` allow replacing it. For a command
// that stages its folder only at its end (a long study), before it starts.
void CheckStagingTarget(const std::filesystem::path& target, const StagingOptions& options,
                        const std::string& shown);

// A folder that appears at `target` only when Commit() succeeds; otherwise it is removed (and
// the parent folders it created with it), by the destructor, or by InternalError
// (base/exit_cleanup.h) if the process stops on a failed WT_CHECK. Staging warns (stderr, one
// line each) about stale staging folders next to it, and never removes them.
class StagedDirectory {
 public:
  // Throws InputError if the parent is not writable or `target` exists (unless overwrite: then
  // only a folder WhyNotReplaceable accepts is replaced; force_delete: any folder).
  StagedDirectory(const std::filesystem::path& target, const StagingOptions& options);
  StagedDirectory(const std::filesystem::path& target, bool overwrite)
      : StagedDirectory(target, StagingOptions{overwrite, false, ""}) {}
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  // Writes the final marker (listing every file now in the staging folder), then renames.
  void Commit();

 private:
  void CreateParents();
  void RemoveCreatedParents() noexcept;

  std::filesystem::path target_, staging_;
  StagingOptions options_;
  std::vector<std::filesystem::path> created_parents_;  // deepest first
  bool committed_ = false;
  int cleanup_token_ = -1;
};

// Fixed-precision (9 significant digits) formatting for CSV numbers.

// One row per sample: the first column (`first_column`, e.g. "time [s]"), then each channel as
// "name [unit]". Throws InputError naming the file and the system's reason (e.g. "No space left
// on device") when the file cannot be written.
void WriteCsv(const std::filesystem::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column = "time [s]");
void WriteText(const std::filesystem::path& path, const std::string& text);
// WriteCsv to "<path>.partial", renamed to `path` when complete.
void WriteCsvAtomically(const std::filesystem::path& path, std::span<const double> first_values,
                        std::span<const Channel> channels,
                        const std::string& first_column = "time [s]");
// WriteText to "<path>.partial-PID", renamed to `path` when complete; `what` names the file in
// the error ("cannot write the report: Is a directory").
void WriteTextAtomically(const std::filesystem::path& path, const std::string& text,
                         const std::string& what, const std::string& option);

}  // namespace wt
