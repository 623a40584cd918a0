// A named pipe (FIFO) in the temporary folder for the tests of the readers, and a bounded wait
// for a call that must not block on it.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <string>

namespace wt::test {

class ScratchFifo {
 public:
  explicit ScratchFifo(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("wheeltrack-fifo-" + std::to_string(getpid()) + "-" + name)) {
    std::filesystem::remove(path_);
    EXPECT_EQ(mkfifo(path_.c_str(), 0600), 0) << path_;
  }
  ~ScratchFifo() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

  // Opens the write end and closes it again: a reader blocked in open() (or read()) on the
  // FIFO returns, with end of file.
  void Release() const {
    const int fd = open(path_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) close(fd);
  }

 private:
  std::filesystem::path path_;
};

// Runs `call` (which must throw) on another thread and returns the seconds it took. A call that
// is still running after `limit_s` is a failure; the FIFO is then released so that the call,
// and the test, can end.
template <class Call>
double SecondsOfCallOn(const ScratchFifo& fifo, Call call, double limit_s = 1.0) {
  const auto start = std::chrono::steady_clock::now();
  std::future<void> done = std::async(std::launch::async, call);
  if (done.wait_for(std::chrono::duration<double>(limit_s)) != std::future_status::ready) {
    ADD_FAILURE() << "still blocked on the FIFO " << fifo.path() << " after " << limit_s << " s";
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready)
      fifo.Release();
  }
  done.get();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace wt::test
