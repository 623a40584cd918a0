#include "io/input_file.h"

#include <filesystem>

#include "base/errors.h"

namespace wt {

void RequireRegularFile(const std::string& path, const std::string& noun,
                        const std::string& format) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // stat(): follows a symbolic link
  if (fs::is_directory(status)) throw InputError(path, "", "is a folder, not a " + noun);
  if (!fs::exists(status)) throw InputError(path, "", "cannot open the file");
  if (fs::is_regular_file(status)) return;
  const char* kind = fs::is_fifo(status) ? "a FIFO (named pipe)"
                     : fs::is_character_file(status) || fs::is_block_file(status) ? "a device"
                     : fs::is_socket(status)                                      ? "a socket"
                                                                                  : "not a file";
  throw InputError(path, "", std::string("is ") + kind + ", not a regular " + format + " file");
}

}  // namespace wt
