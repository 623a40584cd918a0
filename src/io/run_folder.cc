#include "io/run_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "base/errors.h"
#include "base/exit_cleanup.h"
#include "base/format.h"
#include "base/json.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// A staging folder without a marker (an older wheeltrack's, or one between its creation and its
// marker) counts as stale only when it has not changed for this long.
constexpr double kUnmarkedStaleSeconds = 60.0;

// The file names wheeltrack writes in a run folder (simulate, sweep, calibrate, report): what a
// legacy folder without a marker may hold.
bool IsLegacyDataName(const std::string& relative) {
  static const char* const kNames[] = {"summary.json",
                                       "case.resolved.toml",
                                       "rail.csv",
                                       "track.csv",
                                       "vehicle.csv",
                                       "contact.csv",
                                       "load_distribution.csv",
                                       "wheel_profile.csv",
                                       "sweep.csv",
                                       "sweep.json",
                                       "calibration.json",
                                       "evaluations.csv",
                                       "case.fitted.toml",
                                       "spec.fitted.toml",
                                       "report.html"};
  for (const char* name : kNames)
    if (relative == name) return true;
  return relative.rfind("fitted_", 0) == 0 && relative.size() > 11 &&
         relative.compare(relative.size() - 4, 4, ".csv") == 0 &&
         relative.find('/') == std::string::npos;
}

bool HasLegacyResult(const fs::path& folder) {
  std::error_code ec;
  for (const char* name : {"summary.json", "sweep.json", "calibration.json"})
    if (fs::is_regular_file(folder / name, ec)) return true;
  return false;
}

std::string ErrnoText(int error) { return std::strerror(error); }

// Field 22 of /proc/PID/stat (start time in clock ticks since boot), or -1.
long long ProcessStartTime(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t paren = stat.rfind(')');
  if (paren == std::string::npos) return -1;
  std::istringstream fields(stat.substr(paren + 1));
  std::string field;
  for (int index = 3; index <= 22 && fields >> field; ++index)
    if (index == 22) return std::atoll(field.c_str());
  return -1;
}

std::string MarkerText(const RunMarker& marker) {
  Json json = {{"format", kRunMarkerFormat},
               {"version", kRunMarkerVersion},
               {"command", marker.command},
               {"state", marker.staging ? "staging" : "complete"}};
  if (marker.staging) {
    json["pid"] = marker.pid;
    json["process_start"] = marker.process_start;
  }
  json["files"] = marker.files;
  return json.dump(2) + "\n";
}

// Every regular file (or other non-folder entry) below `folder`, relative, sorted; `error` (when
// given) gets the reason the listing stopped early, e.g. an unreadable subfolder.
std::vector<std::string> FilesBelow(const fs::path& folder, std::string* error = nullptr) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    if (fs::is_directory(status)) continue;
    files.push_back(it->path().lexically_relative(folder).generic_string());
  }
  if (ec && error) *error = ec.message();
  std::sort(files.begin(), files.end());
  return files;
}

// The command whose files `files` are, for a marker written without one.
std::string GuessCommand(const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    if (f == "summary.json") return "simulate";
    if (f == "sweep.json") return "sweep";
    if (f == "calibration.json") return "calibrate";
  }
  return "unknown";
}

// A failed write: the errno of the system call.
struct WriteFailure {
  int error = 0;
};

// POSIX writing, so that a failure reports the system's errno (ENOSPC, EISDIR, EACCES, ...):
// throws WriteFailure.
class FileWriter {
 public:
  explicit FileWriter(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) Fail(errno);
  }
  ~FileWriter() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  void Write(std::string_view data) {
    while (!data.empty()) {
      const ssize_t written = ::write(fd_, data.data(), data.size());
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) Fail(written < 0 ? errno : ENOSPC);
      data.remove_prefix(static_cast<size_t>(written));
    }
  }
  void Close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail(errno);
  }

 private:
  [[noreturn]] static void Fail(int error) { throw WriteFailure{error}; }
  fs::path path_;
  int fd_ = -1;
};

// A shell word for `rm -rf WORD`.
std::string ShellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char ch : text) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

// True when `name` is ".X.partial-DIGITS" or ".X.partial-DIGITS.old".
bool IsStagingName(const std::string& name) {
  const size_t at = name.rfind(".partial-");
  if (name.empty() || name[0] != '.' || at == std::string::npos || at < 2) return false;
  std::string digits = name.substr(at + 9);
  if (digits.size() > 4 && digits.compare(digits.size() - 4, 4, ".old") == 0)
    digits.resize(digits.size() - 4);
  return !digits.empty() &&
         std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

// Why the staging folder `folder` is stale, or "" when its run may still be writing it.
std::string StaleReason(const fs::path& folder) {
  const std::optional<RunMarker> marker = ReadRunMarker(folder);
  if (marker && marker->staging && marker->pid > 0) {
    if (::kill(static_cast<pid_t>(marker->pid), 0) != 0 && errno == ESRCH)
      return "process " + std::to_string(marker->pid) + " that wrote it is gone";
    const long long start = ProcessStartTime(marker->pid);
    if (start >= 0 && start != marker->process_start)
      return "process " + std::to_string(marker->pid) +
             " that wrote it is gone (its pid is reused)";
    return "";
  }
  struct stat info {};
  if (::lstat(folder.c_str(), &info) != 0) return "";
  if (std::difftime(std::time(nullptr), info.st_ctime) < kUnmarkedStaleSeconds) return "";
  return marker ? "left by a run that stopped while replacing a folder"
                : "it may be stale (no marker: an older wheeltrack's, unchanged for a minute)";
}

}  // namespace

std::optional<RunMarker> ReadRunMarker(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_regular_file(folder / kRunMarkerFile, ec)) return std::nullopt;
  std::ifstream in(folder / kRunMarkerFile, std::ios::binary);
  const Json json = Json::parse(in, nullptr, false);
  try {
    if (!json.is_object() || json.value("format", "") != kRunMarkerFormat ||
        json.value("version", 0) != kRunMarkerVersion || !json.contains("files") ||
        !json["files"].is_array())
      return std::nullopt;
    RunMarker marker;
    marker.command = json.value("command", "");
    marker.staging = json.value("state", "") == "staging";
    marker.pid = json.value("pid", 0L);
    marker.process_start = json.value("process_start", 0LL);
    for (const Json& file : json["files"]) marker.files.push_back(file.get<std::string>());
    return marker;
  } catch (const Json::exception&) {  // a field of the wrong type
    return std::nullopt;
  }
}

bool IsWheeltrackReport(const fs::path& file) {
  // Only a regular file is opened: a FIFO or a device would block or never end.
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return false;
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  return head.find(kReportGeneratorTag) != std::string::npos;
}

std::string WhyNotReplaceable(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_empty(folder, ec)) return "";
  const std::optional<RunMarker> marker = ReadRunMarker(folder);
  if (!marker && !HasLegacyResult(folder))
    return "it has no " + std::string(kRunMarkerFile) +
           " marker and no summary.json, sweep.json or calibration.json";
  std::string error;
  const std::vector<std::string> files = FilesBelow(folder, &error);
  if (!error.empty()) return "it cannot be listed whole (" + error + ")";
  for (const std::string& file : files) {
    if (marker && (file == kRunMarkerFile || std::find(marker->files.begin(), marker->files.end(),
                                                       file) != marker->files.end()))
      continue;
    if (!marker && IsLegacyDataName(file)) continue;
    // A report wheeltrack wrote there (report.html, its default name); a user's copy of a
    // report under another name carries the same tag but is the user's.
    if (file == "report.html" && IsWheeltrackReport(folder / file)) continue;
    return "it holds '" + file + "', which wheeltrack did not write";
  }
  return "";
}

bool IsRunFolderDataFile(const fs::path& file) {
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const std::string name = file.filename().string();
  if (name == kRunMarkerFile) return true;
  if (const std::optional<RunMarker> marker = ReadRunMarker(folder))
    return std::find(marker->files.begin(), marker->files.end(), name) != marker->files.end() &&
           name != "report.html";
  return HasLegacyResult(folder) && IsLegacyDataName(name) && name != "report.html";
}

std::vector<std::pair<fs::path, std::string>> StaleStagingFolders(const fs::path& parent) {
  std::vector<std::pair<fs::path, std::string>> stale;
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    if (!IsStagingName(it->path().filename().string()) || it->is_symlink(ec) ||
        !it->is_directory(ec))
      continue;
    const std::string reason = StaleReason(it->path());
    if (!reason.empty()) stale.emplace_back(it->path(), reason);
  }
  std::sort(stale.begin(), stale.end());
  return stale;
}

void CheckStagingTarget(const fs::path& folder, const StagingOptions& options,
                        const std::string& shown) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(folder, ec);
  if (!fs::exists(status)) return;
  if (!options.overwrite && !options.force_delete)
    throw InputError(shown, "--out",
                     "the output folder already exists; choose another or pass --overwrite");
  if (!fs::is_directory(status))
    throw InputError(shown, "--out", "exists and is not a folder; it is left untouched");
  // Compared as canonical paths (symbolic links resolved), component by component.
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path target = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  const fs::path relation = cwd.lexically_relative(target);
  if (!ec && !relation.empty() && (relation == "." || *relation.begin() != ".."))
    throw InputError(shown, "--out",
                     "is the current folder or holds it; it is never replaced, not even with "
                     "--force-delete");
  if (options.force_delete) return;
  const std::string why = WhyNotReplaceable(folder);
  if (!why.empty())
    throw InputError(shown, "--out",
                     "--overwrite only replaces a wheeltrack run folder, and " + why +
                         "; the folder is left untouched (move that away, or pass "
                         "--force-delete to delete the whole folder)");
}

void StagedDirectory::CreateParents() {
  std::error_code ec;
  for (fs::path p = target_.parent_path(); !p.empty() && !fs::exists(fs::symlink_status(p, ec));
       p = p.parent_path()) {
    created_parents_.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(target_.parent_path(), ec);
  if (ec) {
    const std::string reason = ec.message();
    RemoveCreatedParents();
    throw InputError(target_.parent_path().string(), "--out",
                     "cannot create the folder: " + reason);
  }
}

void StagedDirectory::RemoveCreatedParents() noexcept {
  std::error_code ec;
  for (const fs::path& p : created_parents_) fs::remove(p, ec);  // only empty ones go
  created_parents_.clear();
}

StagedDirectory::StagedDirectory(const fs::path& target, const StagingOptions& options)
    : options_(options) {
  std::error_code ec;
  const std::string shown = target.string();
  if (target.empty()) throw InputError("--out", "", "the output folder name is empty");
  target_ = fs::absolute(target, ec).lexically_normal();
  if (ec) throw InputError(shown, "--out", "cannot resolve the path: " + ec.message());
  if (!target_.has_filename()) target_ = target_.parent_path();  // "runs/x/" -> "runs/x"
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(shown, "--out", "name a folder to create, not '" + shown + "'");
  CheckStagingTarget(target_, options_, shown);
  const fs::path parent = target_.parent_path();
  CreateParents();
  for (const auto& [folder, reason] : StaleStagingFolders(parent))
    std::cerr << "wheeltrack: warning: " << folder.string()
              << " is a stale staging folder: " << reason
              << "; wheeltrack never removes it: rm -rf " << ShellQuoted(folder.string()) << "\n";
  // A fresh name: create_directory returns false (no error) for a folder that exists, which
  // may be another run's staging folder; try again with another number.
  std::random_device random;
  bool created = false;
  for (int attempt = 0; attempt < 100 && !created && !ec; ++attempt) {
    staging_ = parent / ("." + name + ".partial-" + std::to_string(random() % 1000000));
    created = fs::create_directory(staging_, ec);
  }
  if (!ec && !created) ec = std::make_error_code(std::errc::file_exists);
  if (ec) {
    RemoveCreatedParents();
    throw InputError(parent.string(), "--out", "the folder is not writable: " + ec.message());
  }
  cleanup_token_ = RegisterExitCleanup(staging_);
  RunMarker marker{
      options_.command, true, static_cast<long>(getpid()), ProcessStartTime(getpid()), {}};
  try {
    // Written whole or not at all (a temporary name renamed): a SIGKILL never leaves an empty one.
    WriteTextAtomically(staging_ / kRunMarkerFile, MarkerText(marker), "ownership marker", "--out");
  } catch (const InputError&) {
    UnregisterExitCleanup(cleanup_token_);
    fs::remove_all(staging_, ec);
    RemoveCreatedParents();
    throw;
  }
}

StagedDirectory::~StagedDirectory() {
  UnregisterExitCleanup(cleanup_token_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  RemoveCreatedParents();
}

void StagedDirectory::Commit() {
  std::vector<std::string> files = FilesBelow(staging_);
  files.erase(std::remove(files.begin(), files.end(), kRunMarkerFile), files.end());
  const std::string command = options_.command.empty() ? GuessCommand(files) : options_.command;
  WriteTextAtomically(staging_ / kRunMarkerFile, MarkerText(RunMarker{command, false, 0, 0, files}),
                      "ownership marker", "--out");
  std::error_code ec;
  fs::path old;
  size_t deleted_files = 0;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    if (!options_.overwrite && !options_.force_delete)
      throw InputError(target_.string(), "--out",
                       "the output folder appeared during the run; the results are discarded");
    // Checked again: a file may have been added to it during the run.
    CheckStagingTarget(target_, options_, target_.string());
    if (options_.force_delete) deleted_files = FilesBelow(target_).size();
    // Next to the staging folder, under a name no user folder has.
    old = staging_.string() + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw InputError(target_.string(), "--out", "cannot replace: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);  // put the previous run back
    throw InputError(target_.string(), "--out", "cannot create: " + ec.message());
  }
  committed_ = true;
  UnregisterExitCleanup(cleanup_token_);
  if (old.empty()) return;
  fs::remove_all(old, ec);
  if (options_.force_delete)
    std::cerr << "wheeltrack: warning: --force-delete: deleted the previous " << target_.string()
              << " with everything in it (" << deleted_files << " files)\n";
}

namespace {

// Writes `text` to `path`: 0, or the errno of the failure.
int TryWriteText(const fs::path& path, std::string_view text) {
  try {
    FileWriter out(path);
    out.Write(text);
    out.Close();
    return 0;
  } catch (const WriteFailure& failure) {
    return failure.error;
  }
}

}  // namespace

void WriteText(const fs::path& path, const std::string& text) {
  if (const int error = TryWriteText(path, text))
    throw InputError(path.string(), "", "cannot write the file: " + ErrnoText(error));
}

void WriteCsv(const fs::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column) try {
  FileWriter out(path);
  std::string line = first_column;
  for (const Channel& c : channels) line += "," + c.name + " [" + c.unit + "]";
  line += "\n";
  out.Write(line);
  std::string block;
  block.reserve(1 << 20);
  for (size_t row = 0; row < first_values.size(); ++row) {
    AppendSignificant(&block, first_values[row], kCsvDigits);
    for (const Channel& c : channels) {
      block += ',';
      AppendSignificant(&block, c.values[row], kCsvDigits);
    }
    block += '\n';
    if (block.size() > (1 << 20) - 4096) {
      out.Write(block);
      block.clear();
    }
  }
  out.Write(block);
  out.Close();
} catch (const WriteFailure& failure) {
  throw InputError(path.string(), "", "cannot write the file: " + ErrnoText(failure.error));
}

void WriteCsvAtomically(const fs::path& path, std::span<const double> first_values,
                        std::span<const Channel> channels, const std::string& first_column) {
  const fs::path partial = path.string() + ".partial";
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(path.string(), "", "cannot write the file: " + ErrnoText(EISDIR));
  try {
    WriteCsv(partial, first_values, channels, first_column);
  } catch (const InputError&) {
    fs::remove(partial, ec);
    throw;
  }
  fs::rename(partial, path, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw InputError(path.string(), "", "cannot write the file: " + ec.message());
  }
}

void WriteTextAtomically(const fs::path& path, const std::string& text, const std::string& what,
                         const std::string& option) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(path.string(), option, "cannot write the " + what + ": " + ErrnoText(EISDIR));
  const fs::path partial = path.string() + ".partial-" + std::to_string(getpid());
  if (const int error = TryWriteText(partial, text)) {
    fs::remove(partial, ec);
    throw InputError(path.string(), option, "cannot write the " + what + ": " + ErrnoText(error));
  }
  fs::rename(partial, path, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw InputError(path.string(), option, "cannot write the " + what + ": " + ec.message());
  }
}

}  // namespace wt
