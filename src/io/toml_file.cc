#include "io/toml_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/errors.h"
#include "base/schema.h"

namespace wt {

toml::table ReadTomlFile(const std::string& path) {
  ++schema_stats().parses;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a folder, not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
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
