// Paths to remove when the process stops on an internal error (WT_CHECK, base/errors.h): a
// staged run folder must not outlive a run that failed. Thread-safe; not async-signal-safe
// (InternalError runs in an ordinary thread, not in a signal handler).
#pragma once

#include <filesystem>

namespace wt {

// Registers `path` (a file or a folder, removed recursively); returns the token to unregister
// it with once it is committed or removed by its owner.
int RegisterExitCleanup(const std::filesystem::path& path);
void UnregisterExitCleanup(int token);
// Removes every registered path, ignoring errors, and clears the registry. InternalError calls
// it before exiting with status 3.
void RunExitCleanup() noexcept;

}  // namespace wt
