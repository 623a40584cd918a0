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
    if (complete < text.size()) fs::resize_file(points, complete, ec);
    std::istringstream lines(text.substr(0, complete));
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) finished_.push_back(line);
  } else {
    fs::create_directories(folder_, ec);
    if (ec)
      throw InputError(folder_.string(), "--out", "cannot create the folder: " + ec.message());
    WriteText(folder_ / kIdentityFile, identity + "\n");
  }
  fd_ = ::open(points.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(points.string(), "--out", std::string("cannot open: ") + std::strerror(errno));
}

StudyJournal::~StudyJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void StudyJournal::Append(const std::string& line) {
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
  if (::fsync(fd_) != 0 && errno != EINVAL)
    throw InputError((folder_ / kPointsFile).string(), "--out",
                     std::string("cannot sync: ") + std::strerror(errno));
}

void StudyJournal::Remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove_all(folder_, ec);
}

}  // namespace wt
