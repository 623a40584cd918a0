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

}  // namespace wt
