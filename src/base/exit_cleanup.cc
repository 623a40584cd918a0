#include "base/exit_cleanup.h"

#include <map>
#include <mutex>

namespace wt {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<int, std::filesystem::path> paths;
  int next = 0;
};

Registry& TheRegistry() {
  static Registry* registry = new Registry;  // never destroyed: usable until _Exit
  return *registry;
}

}  // namespace

int RegisterExitCleanup(const std::filesystem::path& path) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.paths.emplace(r.next, path);
  return r.next++;
}

void UnregisterExitCleanup(int token) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.paths.erase(token);
}

void RunExitCleanup() noexcept {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& [token, path] : r.paths) {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  r.paths.clear();
}

}  // namespace wt
