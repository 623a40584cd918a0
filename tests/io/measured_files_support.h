// The test files of the measured-data readers (io/measured_file.h), written at test time by
// tests/io/write_measured_files.py with Debian's python3 (scipy.io.savemat, h5py): writers
// independent of the matio and HDF5 code under test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace wt::measured_test {

inline const std::filesystem::path kSource = WHEELTRACK_SOURCE_DIR;
inline const std::filesystem::path kWriter = kSource / "tests/io/write_measured_files.py";
inline constexpr int kMissingModules = 3;  // the writer's exit status without numpy/scipy/h5py

// Runs the writer ("trace CSV", "frf CSV" or "bad") into `out`; its exit status.
inline int WriteMeasuredFiles(const std::string& arguments, const std::filesystem::path& out) {
  const std::string command = "/usr/bin/python3 '" + kWriter.string() + "' " + arguments + " '" +
                              out.string() + "' 2>'" + (out / "writer.err").string() + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace wt::measured_test

// In a test or SetUp: writes the files or skips when the Python modules are missing.
#define WT_WRITE_MEASURED_FILES_OR_SKIP(arguments, out)                                      \
  do {                                                                                       \
    const int status = ::wt::measured_test::WriteMeasuredFiles((arguments), (out));          \
    if (status == ::wt::measured_test::kMissingModules)                                      \
      GTEST_SKIP() << "/usr/bin/python3 lacks numpy, scipy or h5py (python3-scipy, "         \
                      "python3-h5py): the .mat and HDF5 test files cannot be written";       \
    ASSERT_EQ(status, 0) << "tests/io/write_measured_files.py " << (arguments) << " failed"; \
  } while (false)
