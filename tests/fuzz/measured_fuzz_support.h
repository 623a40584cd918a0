// Shared by fuzz_trace_mat and fuzz_trace_hdf5: a scratch file for the well-formed file each
// input describes, and the promises of io/measured_file.h checked on what the reader returns.
//
// Scope: the fuzz bytes choose the file's content (names, shapes, classes or types, attribute
// values, NaN and Inf, lengths, monotonic or not), which the matio and HDF5 write APIs turn into
// a valid file; the fuzzers test the reader's checks on it. Corrupt bytes of a .mat or HDF5 file
// are the libraries' to handle (they are not instrumented here): docs/reliability.md.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <string_view>

#include "base/errors.h"
#include "fuzz_support.h"
#include "io/measured_file.h"
#include "io/measured_vector.h"

namespace wt::fuzz {

// One file per process in /dev/shm (else $TMPDIR, else /tmp), overwritten by each input and
// removed at exit (a static's destructor: libFuzzer ends with exit()).
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& extension) {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm"
                      : std::getenv("TMPDIR")       ? std::getenv("TMPDIR")
                                                    : "/tmp";
    path_ = std::string(dir) + "/wheeltrack-fuzz-" + std::to_string(getpid()) + extension;
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// An error is one line "file: ...", with a non-empty reason.
inline void CheckMeasuredError(const InputError& e, const std::string& file) {
  const std::string_view what = e.what();
  WT_FUZZ_EXPECT(what.starts_with(file + ": "));
  WT_FUZZ_EXPECT(!e.reason().empty());
  WT_FUZZ_EXPECT(std::none_of(what.begin(), what.end(), [](char c) { return c == '\n'; }));
}

inline void CheckMeasuredTrace(const Trace& trace, const MeasuredTraceRequest& request) {
  static constexpr std::string_view kUnits[] = {"s", "m",   "m/s", "m/s^2", "g",
                                                "N", "N/m", "rad", "-"};
  WT_FUZZ_EXPECT(trace.file == request.file);
  WT_FUZZ_EXPECT(trace.time.size() >= 2 && trace.time.size() <= request.max_samples);
  for (size_t i = 0; i < trace.time.size(); ++i) {
    WT_FUZZ_EXPECT(std::isfinite(trace.time[i]));
    if (i > 0) WT_FUZZ_EXPECT(trace.time[i] > trace.time[i - 1]);
  }
  WT_FUZZ_EXPECT(!trace.channels.empty());
  for (const TraceChannel& c : trace.channels) {
    WT_FUZZ_EXPECT(std::find(std::begin(kUnits), std::end(kUnits), c.unit) != std::end(kUnits));
    WT_FUZZ_EXPECT(c.values.size() == trace.time.size());
    for (double v : c.values) WT_FUZZ_EXPECT(std::isfinite(v));
    WT_FUZZ_EXPECT(trace.Find(c.name) != nullptr);
  }
}

inline void CheckMeasuredFrf(const FrfTable& table) {
  WT_FUZZ_EXPECT(table.frequency_hz.size() >= 2);
  for (size_t i = 0; i < table.frequency_hz.size(); ++i) {
    WT_FUZZ_EXPECT(std::isfinite(table.frequency_hz[i]) && table.frequency_hz[i] > 0);
    if (i > 0) WT_FUZZ_EXPECT(table.frequency_hz[i] > table.frequency_hz[i - 1]);
  }
  WT_FUZZ_EXPECT(table.series.size() == 1);
  const FrfSeries& s = table.series[0];
  WT_FUZZ_EXPECT(std::find(std::begin(kFrfUnits), std::end(kFrfUnits), s.unit) !=
                 std::end(kFrfUnits));
  WT_FUZZ_EXPECT(s.values.size() == table.frequency_hz.size());
  for (const auto& v : s.values) WT_FUZZ_EXPECT(std::isfinite(v.real()) && std::isfinite(v.imag()));
}

// Reads `request` as a trace and `frf` as an FRF, checking either outcome.
inline void ReadAndCheck(const MeasuredTraceRequest& request, const MeasuredFrfRequest& frf) {
  try {
    CheckMeasuredTrace(ReadMeasuredTrace(request), request);
  } catch (const InputError& e) {
    CheckMeasuredError(e, request.file);
  }
  try {
    CheckMeasuredFrf(ReadMeasuredFrf(frf));
  } catch (const InputError& e) {
    CheckMeasuredError(e, frf.file);
  }
}

}  // namespace wt::fuzz
