#include "fuzz_support.h"

#include <cstdio>
#include <cstdlib>

namespace {
bool in_target = false;
}  // namespace

namespace wt::fuzz {

InTarget::InTarget() { in_target = true; }
InTarget::~InTarget() { in_target = false; }

void Fail(const char* what) {
  std::fprintf(stderr, "fuzz: property violated: %s\n", what);
  std::abort();
}

}  // namespace wt::fuzz

// With -Wl,--wrap=_Exit (see fuzz_support.h).
extern "C" [[noreturn]] void __real__Exit(int status);
extern "C" [[noreturn]] void __wrap__Exit(int status) {
  if (in_target && status == 3) {
    std::fprintf(stderr, "fuzz: the code under test called _Exit(3) (WT_CHECK failed)\n");
    std::abort();
  }
  __real__Exit(status);
}
