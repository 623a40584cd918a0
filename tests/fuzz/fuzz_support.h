// Shared by the libFuzzer targets: turns WT_CHECK failures into crashes libFuzzer records.
//
// WT_CHECK ends the process with std::_Exit(3), which libFuzzer does not see as a crash (no
// atexit handler runs, no crash file is written). The fuzz targets are linked with
// -Wl,--wrap=_Exit, so that every _Exit call of the statically linked code comes to
// __wrap__Exit (fuzz_support.cc): inside the target, status 3 (an internal error) aborts, and
// libFuzzer saves the input as a crash; any other _Exit (libFuzzer's own) passes through.
#pragma once

namespace wt::fuzz {

// Marks the time spent inside LLVMFuzzerTestOneInput.
class InTarget {
 public:
  InTarget();
  ~InTarget();
  InTarget(const InTarget&) = delete;
  InTarget& operator=(const InTarget&) = delete;
};

// Reports a broken property of the code under test and aborts (a crash for libFuzzer).
[[noreturn]] void Fail(const char* what);

}  // namespace wt::fuzz

#define WT_FUZZ_EXPECT(condition)                   \
  do {                                              \
    if (!(condition)) ::wt::fuzz::Fail(#condition); \
  } while (false)
