// ReadTomlFile (case files and calibration specs): what it refuses before reading, one line
// each, and the files it still reads.
#include "io/toml_file.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/errors.h"
#include "io/fifo_support.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

bool TomlMessageContains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

InputError TomlReadErrorOf(const std::string& path) {
  try {
    ReadTomlFile(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError("", "", "");
}

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() /
         ("wheeltrack-toml-test-" + std::to_string(getpid()) + "-" + name);
}

// A FIFO as a case file once blocked forever (open() waits for a writer, and then read() for
// data): it is refused from stat() alone, at once, naming the file and what it is.
TEST(TomlFileTest, RefusesAFifoWithoutOpeningIt) {
  const test::ScratchFifo fifo("case.toml");
  InputError error("", "", "");
  const double seconds = test::SecondsOfCallOn(fifo, [&] { error = TomlReadErrorOf(fifo.path()); });
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(error.source(), fifo.path());
  EXPECT_EQ(error.reason(), "is a FIFO (named pipe), not a regular TOML file");
}

// /dev/zero once read 2 GB before the NUL check; a device is refused before it is opened.
TEST(TomlFileTest, RefusesADeviceBeforeReadingIt) {
  const auto start = std::chrono::steady_clock::now();
  const InputError error = TomlReadErrorOf("/dev/zero");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(error.source(), "/dev/zero");
  EXPECT_EQ(error.reason(), "is a device, not a regular TOML file");
}

TEST(TomlFileTest, RefusesASocket) {
  const fs::path path = TempPath("socket.toml");
  fs::remove(path);
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string name = path.string();
  ASSERT_LT(name.size(), sizeof(address.sun_path));
  std::copy(name.begin(), name.end(), address.sun_path);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  const InputError error = TomlReadErrorOf(path.string());
  close(fd);
  fs::remove(path);
  EXPECT_EQ(error.reason(), "is a socket, not a regular TOML file");
}

// A file above kTomlMaxFileBytes is refused from its size (a sparse file: no disk used).
TEST(TomlFileTest, RefusesAFileAboveTheSizeLimitFromItsSize) {
  const fs::path path = TempPath("huge.toml");
  { std::ofstream(path) << "format_version = 1\n"; }
  fs::resize_file(path, kTomlMaxFileBytes + 1);
  const InputError error = TomlReadErrorOf(path.string());
  fs::remove(path);
  EXPECT_EQ(error.source(), path.string());
  EXPECT_EQ(error.reason(), "the file is larger than the limit of 64 MiB for a TOML file");
}

// The ordinary cases keep their messages; a symbolic link to a regular file is read.
TEST(TomlFileTest, ReadsARegularFileAndALinkToIt) {
  const fs::path path = TempPath("good.toml"), link = TempPath("link.toml");
  {
    std::ofstream(path) << "\xEF\xBB\xBF"
                        << "format_version = 1\nname = \"x\"\n";
  }
  fs::remove(link);
  fs::create_symlink(path, link);
  const toml::table table = ReadTomlFile(link.string());
  fs::remove(link);
  fs::remove(path);
  EXPECT_EQ(table["format_version"].value<int64_t>(), 1);
  EXPECT_EQ(table["name"].value<std::string>(), "x");
  EXPECT_TRUE(TomlMessageContains(TomlReadErrorOf("/nonexistent/case.toml").reason(),
                                  "cannot open the file"));
  EXPECT_EQ(TomlReadErrorOf(fs::temp_directory_path().string()).reason(),
            "is a folder, not a case file");
}

// A regular file whose stat size is 0 but that has content (like files under /proc) is read
// whole: the reader reads until the end, not to the stat size.
TEST(TomlFileTest, ReadsAFileWhoseStatSizeIsZero) {
  if (!fs::exists("/proc/self/status")) GTEST_SKIP() << "no /proc";
  const InputError error = TomlReadErrorOf("/proc/self/status");
  EXPECT_TRUE(TomlMessageContains(error.reason(), "TOML syntax error"))
      << error.what();  // read, parsed
}

}  // namespace
}  // namespace wt
