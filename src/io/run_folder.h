// Writing result folders and files: a folder staged under a temporary name and renamed when
// complete, a file written under a temporary name and renamed, and CSV time histories with
// "name [unit]" headers.
#pragma once

#include <filesystem>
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

// A folder that appears at `target` only when Commit() succeeds; otherwise it is removed, by
// the destructor, or by InternalError (base/exit_cleanup.h) if the process stops on a failed
// WT_CHECK.
class StagedDirectory {
 public:
  // Throws InputError if the parent is not writable or `target` exists (unless overwrite:
  // then only an empty folder or one wheeltrack wrote, with a summary.json, sweep.json or
  // calibration.json, is replaced).
  StagedDirectory(const std::filesystem::path& target, bool overwrite);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  void Commit();

 private:
  std::filesystem::path target_, staging_;
  bool overwrite_ = false, committed_ = false;
  int cleanup_token_ = -1;
};

// Fixed-precision (9 significant digits) formatting for CSV numbers.

// One row per sample: the first column (`first_column`, e.g. "time [s]"), then each channel as
// "name [unit]". Throws InputError when the file cannot be written.
void WriteCsv(const std::filesystem::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column = "time [s]");
void WriteText(const std::filesystem::path& path, const std::string& text);
// WriteCsv to "<path>.partial", renamed to `path` when complete.
void WriteCsvAtomically(const std::filesystem::path& path, std::span<const double> first_values,
                        std::span<const Channel> channels,
                        const std::string& first_column = "time [s]");

}  // namespace wt
