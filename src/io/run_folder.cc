#include "io/run_folder.h"

#include <fstream>
#include <random>

#include "base/errors.h"
#include "base/exit_cleanup.h"
#include "base/format.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

// A run folder written by wheeltrack (or an empty folder): the only kind --overwrite replaces.
bool IsReplaceable(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_empty(folder, ec)) return true;
  for (const char* marker : {"summary.json", "sweep.json", "calibration.json"})
    if (fs::exists(folder / marker, ec)) return true;
  return false;
}

}  // namespace

StagedDirectory::StagedDirectory(const fs::path& target, bool overwrite) : overwrite_(overwrite) {
  std::error_code ec;
  const std::string shown = target.string();
  if (target.empty()) throw InputError("--out", "", "the output folder name is empty");
  target_ = fs::absolute(target, ec).lexically_normal();
  if (ec) throw InputError(shown, "--out", "cannot resolve the path: " + ec.message());
  if (!target_.has_filename()) target_ = target_.parent_path();  // "runs/x/" -> "runs/x"
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(shown, "--out", "name a folder to create, not '" + shown + "'");
  const fs::file_status status = fs::status(target_, ec);
  if (fs::exists(status)) {
    if (!overwrite_)
      throw InputError(shown, "--out",
                       "the output folder already exists; choose another or pass --overwrite");
    if (!fs::is_directory(status))
      throw InputError(shown, "--out", "exists and is not a folder; it is left untouched");
    if (!IsReplaceable(target_))
      throw InputError(
          shown, "--out",
          "--overwrite only replaces a wheeltrack run folder (with summary.json or "
          "sweep.json or calibration.json) or an empty folder; this one is left untouched");
  }
  const fs::path parent = target_.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw InputError(parent.string(), "--out", "cannot create the folder: " + ec.message());
  std::random_device random;
  std::string staging_name = ".";
  staging_name += name;
  staging_name += ".partial-";
  staging_name += std::to_string(random() % 1000000);
  staging_ = parent / staging_name;
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(parent.string(), "--out", "the folder is not writable: " + ec.message());
  cleanup_token_ = RegisterExitCleanup(staging_);
}

StagedDirectory::~StagedDirectory() {
  UnregisterExitCleanup(cleanup_token_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::Commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_, ec)) {
    if (!overwrite_)
      throw InputError(target_.string(), "--out",
                       "the output folder appeared during the run; the results are discarded");
    // Next to the staging folder, under a name no user folder has.
    old = staging_.string() + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw InputError(target_.string(), "--out", "cannot replace: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);  // put the previous run back
    throw InputError(target_.string(), "--out", "cannot create: " + ec.message());
  }
  committed_ = true;
  UnregisterExitCleanup(cleanup_token_);
  if (!old.empty()) fs::remove_all(old, ec);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string(), "", "cannot write the file");
}

void WriteCsv(const fs::path& path, std::span<const double> first_values,
              std::span<const Channel> channels, const std::string& first_column) {
  std::ofstream out(path, std::ios::binary);
  std::string line = first_column;
  for (const Channel& c : channels) line += "," + c.name + " [" + c.unit + "]";
  line += "\n";
  out << line;
  std::string block;
  block.reserve(1 << 20);
  for (size_t row = 0; row < first_values.size(); ++row) {
    AppendSignificant(&block, first_values[row], kCsvDigits);
    for (const Channel& c : channels) {
      block += ',';
      AppendSignificant(&block, c.values[row], kCsvDigits);
    }
    block += '\n';
    if (block.size() > (1 << 20) - 4096) {
      out << block;
      block.clear();
    }
  }
  out << block;
  if (!out) throw InputError(path.string(), "", "cannot write the file");
}

void WriteCsvAtomically(const fs::path& path, std::span<const double> first_values,
                        std::span<const Channel> channels, const std::string& first_column) {
  const fs::path partial = path.string() + ".partial";
  std::error_code ec;
  try {
    WriteCsv(partial, first_values, channels, first_column);
  } catch (const InputError&) {
    fs::remove(partial, ec);
    throw;
  }
  fs::rename(partial, path, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw InputError(path.string(), "", "cannot write the file");
  }
}

}  // namespace wt
