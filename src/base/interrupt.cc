#include "base/interrupt.h"

#include <signal.h>

#include <atomic>
#include <csignal>
#include <mutex>

namespace wt {
namespace {
std::atomic<bool> interrupt_requested{false};
extern "C" void OnSignal(int) { interrupt_requested.store(true); }

// ScopedInterruptHandler's count and the actions it replaced.
std::mutex scope_mutex;
int scope_count = 0;
struct sigaction previous_int, previous_term;
}  // namespace

void InstallInterruptHandler() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

bool InterruptRequested() { return interrupt_requested.load(std::memory_order_relaxed); }

void ThrowIfInterrupted() {
  if (InterruptRequested()) throw Interrupted();
}

void ClearInterrupt() { interrupt_requested.store(false); }

ScopedInterruptHandler::ScopedInterruptHandler() {
  const std::lock_guard<std::mutex> lock(scope_mutex);
  if (scope_count++ > 0) return;
  ClearInterrupt();
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  action.sa_flags = SA_RESTART | SA_ONSTACK;  // as Python's own handler: no EINTR elsewhere
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  const std::lock_guard<std::mutex> lock(scope_mutex);
  if (--scope_count > 0) return;
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  ClearInterrupt();  // the signal has stopped every run that was active: none is kept for later
}

}  // namespace wt
