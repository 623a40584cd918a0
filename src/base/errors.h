// Two tiers of errors (see docs/user-guide.md, "Exit codes"):
//  * InputError: bad user input (case file, --set, CSV). The CLI prints what() on one line and
//    exits with status 2.
//  * SimulationError: a run that cannot complete (diverged, no convergence). Exit status 4.
//  * WT_CHECK: an internal invariant. Prints the failed condition, removes the staged folders
//    of the run (base/exit_cleanup.h) and exits with status 3.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "base/exit_cleanup.h"

namespace wt {

// A user-input error. `source` is the file (or "--set"), `where` the key, column or line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string where, std::string reason)
      : std::runtime_error(Compose(source, where, reason)),
        source_(std::move(source)),
        where_(std::move(where)),
        reason_(std::move(reason)) {}
  const std::string& source() const { return source_; }
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string Compose(const std::string& source, const std::string& where,
                             const std::string& reason) {
    std::string text;
    if (!source.empty()) text += source + ": ";
    if (!where.empty()) text += where + ": ";
    return text + reason;
  }
  std::string source_, where_, reason_;
};

// A run that started from valid input but could not finish (divergence, no convergence).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void InternalError(const char* condition, const char* file, int line,
                                       const std::string& message) {
  std::fprintf(stderr, "wheeltrack: internal error: %s (%s:%d): %s\n", condition, file, line,
               message.c_str());
  std::fflush(stderr);
  RunExitCleanup();  // no .partial folder left behind
  std::_Exit(3);
}

}  // namespace wt

#define WT_CHECK(condition, message)                                                  \
  do {                                                                                \
    if (!(condition)) ::wt::InternalError(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
