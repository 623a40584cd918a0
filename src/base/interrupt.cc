#include "base/interrupt.h"

#include <atomic>
#include <csignal>

namespace wt {
namespace {
std::atomic<bool> interrupt_requested{false};
extern "C" void OnSignal(int) { interrupt_requested.store(true); }
}  // namespace

void InstallInterruptHandler() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

bool InterruptRequested() { return interrupt_requested.load(std::memory_order_relaxed); }

void ThrowIfInterrupted() {
  if (InterruptRequested()) throw Interrupted();
}

}  // namespace wt
