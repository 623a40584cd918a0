#include "study/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/errors.h"
#include "io/run_folder.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

constexpr const char* kIdentityFile = "study.json";
constexpr const char* kPointsFile = "points.jsonl";

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string Fingerprint(const std::string& text) {
  uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

StudyJournal::StudyJournal(const fs::path& folder, const std::string& identity, bool resume,
                           bool restart)
    : folder_(folder) {
  std::error_code ec;
  const bool exists = fs::exists(folder_ / kIdentityFile, ec);
  if (resume && !exists)
    throw InputError(folder_.string(), "--resume",
                     "there is no study progress here to resume (run without --resume)");
  // A folder without study.json is a study killed while it created it (nothing to resume), if
  // it holds nothing else the journal writes; any other folder there is not ours to touch.
  if (fs::exists(folder_, ec) && !exists) {
    for (const auto& entry : fs::directory_iterator(folder_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name != kPointsFile && name.rfind(std::string(kIdentityFile) + ".partial", 0) != 0)
        throw InputError(folder_.string(), "--out",
                         "is a folder wheeltrack did not write as a study's progress ('" + name +
                             "' in it); move it away");
    }
    if (!resume) fs::remove_all(folder_, ec);
  }
  if (!resume && fs::exists(folder_, ec)) {
    if (!restart)
      throw InputError(folder_.string(), "--resume",
                       "holds the progress of an unfinished study; pass --resume to continue "
                       "it, or --overwrite to start over");
    fs::remove_all(folder_, ec);
  }
  const fs::path points = folder_ / kPointsFile;
  if (resume) {
    if (ReadAll(folder_ / kIdentityFile) != identity + "\n")
      throw InputError(folder_.string(), "--resume",
                       "the progress here is of another study (its case file, --set values or "
                       "design differ); rerun that study, or pass --overwrite to start over");
    std::string text = ReadAll(points);
    // A line cut short by a kill has no newline: dropped, and cut from the file.
    const size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (complete < text.size()) {
      fs::resize_file(points, complete, ec);
      if (ec)
        throw InputError(points.string(), "--resume",
                         "cannot cut the line a kill left unfinished: " + ec.message());
    }
    std::istringstream lines(text.substr(0, complete));
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) finished_.push_back(line);
  } else {
    fs::create_directories(folder_, ec);
    if (ec)
      throw InputError(folder_.string(), "--out", "cannot create the folder: " + ec.message());
    // Renamed into place when complete: a kill leaves study.json whole or absent.
    WriteTextAtomically(folder_ / kIdentityFile, identity + "\n", "the study's progress", "--out");
  }
  fd_ = ::open(points.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(points.string(), "--out", std::string("cannot open: ") + std::strerror(errno));
  sync_thread_ = std::thread([this] { SyncLoop(); });
}

StudyJournal::~StudyJournal() {
  StopSyncThread();
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

void StudyJournal::SyncLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return dirty_ || stop_; });
    if (stop_) return;
    // Lines appended within the interval share this fsync.
    wake_.wait_for(lock, kJournalSyncInterval, [this] { return stop_; });
    dirty_ = false;
    lock.unlock();
    const bool ok = ::fsync(fd_) == 0 || errno == EINVAL;
    const int error = errno;
    lock.lock();
    if (!ok && sync_error_.empty())
      sync_error_ = std::string("cannot sync: ") + std::strerror(error);
    wake_.notify_all();
  }
}

void StudyJournal::StopSyncThread() {
  if (!sync_thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  sync_thread_.join();
}

void StudyJournal::Sync() {
  StopSyncThread();
  if (fd_ >= 0 && ::fsync(fd_) != 0 && errno != EINVAL)
    throw InputError((folder_ / kPointsFile).string(), "--out",
                     std::string("cannot sync: ") + std::strerror(errno));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!sync_error_.empty())
    throw InputError((folder_ / kPointsFile).string(), "--out", sync_error_);
  stop_ = false;
  if (fd_ >= 0) sync_thread_ = std::thread([this] { SyncLoop(); });
}

void StudyJournal::Append(const std::string& line) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!sync_error_.empty())
      throw InputError((folder_ / kPointsFile).string(), "--out", sync_error_);
  }
  const std::string text = line + "\n";
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw InputError((folder_ / kPointsFile).string(), "--out",
                       std::string("cannot write: ") + std::strerror(errno));
    written += static_cast<size_t>(n);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  dirty_ = true;
  wake_.notify_all();
}

void StudyJournal::Remove() {
  StopSyncThread();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove_all(folder_, ec);
}

}  // namespace wt
