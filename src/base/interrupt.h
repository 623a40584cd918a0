// Ctrl-C (SIGINT) and SIGTERM: the handler only sets a flag; long loops poll it and stop
// cleanly by throwing Interrupted, so staged output folders are removed and nothing is
// half-written.
#pragma once

#include <stdexcept>

namespace wt {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted by a signal") {}
};

void InstallInterruptHandler();
bool InterruptRequested();
// Throws Interrupted when a signal arrived.
void ThrowIfInterrupted();
// Forgets a signal that arrived (a long-lived process, e.g. the Python module, starting a new
// run after an interrupted one).
void ClearInterrupt();

// The handler of InstallInterruptHandler for the lifetime of the object, for a library caller
// that has its own SIGINT/SIGTERM handling (the Python interpreter): the first of concurrent
// scopes clears the flag and installs the handler, saving the previous actions (sigaction);
// the last one restores them and clears the flag. Thread-safe (reference-counted under a
// mutex).
class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler();
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;
};

}  // namespace wt
