// Reading a TOML file (a case, a calibration spec) with one-line errors.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <string>

namespace wt {

// Largest TOML file read (bytes): case files and specs are a few kB; a larger file is refused
// before it is read (and a file that grows past it while read, e.g. under /proc, at the limit).
inline constexpr std::uintmax_t kTomlMaxFileBytes = std::uintmax_t{64} << 20;  // 64 MiB

// Reads a TOML file into a tree; one-line InputError for a folder, a missing, empty, binary or
// malformed file (with the line of a syntax error), and, checked with stat() before the file is
// opened, anything but a regular file (a FIFO, a device such as /dev/zero, a socket: none is
// opened, so none can block) and a file above kTomlMaxFileBytes. A leading UTF-8 byte order mark
// is skipped.
toml::table ReadTomlFile(const std::string& path);

}  // namespace wt
