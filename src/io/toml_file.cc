#include "io/toml_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "base/errors.h"
#include "base/schema.h"
#include "io/input_file.h"

namespace wt {
namespace {

std::string Megabytes(std::uintmax_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

// The text of the file at `path`, after the checks of ReadTomlFile that need no reading.
std::string ReadBoundedText(const std::string& path) {
  namespace fs = std::filesystem;
  RequireRegularFile(path, "case file", "TOML");
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  const std::string too_large =
      "the file is larger than the limit of " + Megabytes(kTomlMaxFileBytes) + " for a TOML file";
  if (!ec && size > kTomlMaxFileBytes) throw InputError(path, "", too_large);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  // Read in chunks up to the limit: a file may grow while read, or stat 0 bytes (/proc).
  std::string text;
  if (!ec) text.reserve(static_cast<size_t>(std::min(size, kTomlMaxFileBytes)));
  std::vector<char> chunk(size_t{1} << 16);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    text.append(chunk.data(), static_cast<size_t>(in.gcount()));
    if (text.size() > kTomlMaxFileBytes) throw InputError(path, "", too_large);
  }
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return text;
}

}  // namespace

toml::table ReadTomlFile(const std::string& path) {
  ++schema_stats().parses;
  std::string text = ReadBoundedText(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(path, "", "the file is empty");
  if (text.find('\0') != std::string::npos)
    throw InputError(path, "", "the file is binary, not a TOML text file");
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::string reason(e.description());
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw InputError(path + ":" + std::to_string(e.source().begin.line), "",
                     "TOML syntax error: " + reason);
  }
}

}  // namespace wt
