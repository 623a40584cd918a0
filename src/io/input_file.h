// The checks every reader of a user's file makes before opening it.
#pragma once

#include <string>

namespace wt {

// Throws InputError(path, "", ...) unless `path` names an existing regular file (a symbolic
// link is followed): a folder is "a folder, not a <noun>"; a FIFO, a device or a socket is
// refused without opening it (opening a FIFO blocks until a writer comes, /dev/zero never
// ends), "not a regular <format> file". e.g. noun "case file", format "TOML".
void RequireRegularFile(const std::string& path, const std::string& noun,
                        const std::string& format);

}  // namespace wt
