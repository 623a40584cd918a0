// Reading a TOML file (a case, a calibration spec) with one-line errors.
#pragma once

#include <toml++/toml.h>

#include <string>

namespace wt {

// Reads a TOML file into a tree; one-line InputError for a folder, a missing, empty, binary or
// malformed file (with the line of a syntax error). A leading UTF-8 byte order mark is skipped.
toml::table ReadTomlFile(const std::string& path);

}  // namespace wt
