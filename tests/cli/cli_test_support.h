// Helpers of the CLI tests: running the built wheeltrack binary, scratch folders, reading
// files, and summary.json read into plain fields.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace wt::cli_test {

namespace fs = std::filesystem;

inline const fs::path kBinary = WHEELTRACK_BINARY;
inline const fs::path kSourceDir = WHEELTRACK_SOURCE_DIR;
inline const fs::path kPaperCase = kSourceDir / "data/cases/paper-60kmh.toml";
inline const fs::path kBadInputDir = kSourceDir / "data/bad";

// Overrides that shorten the paper case to a run of a fraction of a second.
inline const std::vector<std::string> kShortRun = {"--set", "simulation.duration=0.01", "--set",
                                                   "output.every=10"};

struct RunResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out, err;
};

inline std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char ch : text) {
    if (ch == '\'')
      quoted += "'\\''";
    else
      quoted += ch;
  }
  quoted += '\'';
  return quoted;
}

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh empty folder under the system temporary folder, removed by the destructor.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& label) {
    static std::atomic<int> counter{0};
    std::string name = "wheeltrack-test-" + label + "-" + std::to_string(getpid()) + "-" +
                       std::to_string(counter++);
    for (char& ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '_';
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

  // Names of the entries directly inside, hidden ones included.
  std::set<std::string> Entries() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_))
      names.insert(entry.path().filename().string());
    return names;
  }

 private:
  fs::path path_;
};

// Runs the wheeltrack binary with `args` in `work_dir`, capturing stdout and stderr, under
// `timeout TIMEOUT` (e.g. "-s KILL 10" for a run that must not block).
inline RunResult RunWheeltrack(const std::vector<std::string>& args, const fs::path& work_dir,
                               const std::string& timeout = "300") {
  const fs::path out_file = work_dir / ".stdout.txt", err_file = work_dir / ".stderr.txt";
  std::string command = "cd ";
  command += ShellQuote(work_dir.string());
  command += " && timeout ";
  command += timeout;
  command += ' ';
  command += ShellQuote(kBinary.string());
  for (const std::string& arg : args) {
    command += ' ';
    command += ShellQuote(arg);
  }
  command += " >";
  command += ShellQuote(out_file.string());
  command += " 2>";
  command += ShellQuote(err_file.string());
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out_file);
  result.err = ReadFile(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return result;
}

// Number of lines of `text` (a final line without '\n' counts).
inline int LineCount(const std::string& text) {
  int lines = 0;
  for (char ch : text) lines += ch == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

// A parsed JSON value (summary.json, sweep.json), read by nlohmann::json into plain fields.
struct Json {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::map<std::string, Json> object;

  bool Has(const std::string& key) const { return object.count(key) > 0; }
  const Json& operator[](const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) throw std::runtime_error("no key '" + key + "'");
    return it->second;
  }

  static Json Parse(const std::string& text) { return From(nlohmann::json::parse(text)); }

 private:
  static Json From(const nlohmann::json& j) {
    Json value;
    if (j.is_object()) {
      value.kind = Kind::kObject;
      for (const auto& [key, item] : j.items()) value.object[key] = From(item);
    } else if (j.is_array()) {
      value.kind = Kind::kArray;
      for (const nlohmann::json& item : j) value.array.push_back(From(item));
    } else if (j.is_string()) {
      value.kind = Kind::kString;
      value.string = j.get<std::string>();
    } else if (j.is_number()) {
      value.kind = Kind::kNumber;
      value.number = j.get<double>();
    } else if (j.is_boolean()) {
      value.kind = Kind::kBool;
      value.boolean = j.get<bool>();
    }
    return value;
  }
};

// Splits a CSV line at commas (the project's CSVs have no quoted fields).
inline std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The contract for bad input: exit status 2, one line "wheeltrack: error: ..." naming each of
// `expected`, nothing on stdout, and the --out parent `scratch` left with the entries `before`.
inline void ExpectCleanInputError(const RunResult& result, const std::vector<std::string>& expected,
                                  const ScratchDir& scratch, const std::set<std::string>& before) {
  EXPECT_EQ(result.exit_code, 2) << "stderr: " << result.err;
  EXPECT_EQ(LineCount(result.err), 1) << "stderr must be one line:\n" << result.err;
  EXPECT_EQ(result.err.rfind("wheeltrack: error: ", 0), 0u) << result.err;
  for (const std::string& part : expected)
    EXPECT_NE(result.err.find(part), std::string::npos)
        << "stderr does not name '" << part << "': " << result.err;
  EXPECT_EQ(result.out, "") << "nothing on stdout for bad input";
  EXPECT_EQ(scratch.Entries(), before) << "the --out parent must be left as it was";
}

// A calibration spec of one free parameter (the flat depth of twin-short, from 30 % off) for a
// trace.csv of synth's s8=rail_accel:node=71 with --noise 10: the offset not fitted, noise_sd =
// the synth noise, Ceres with `max_iterations`.
inline std::string TinyDepthSpec(int max_iterations) {
  std::string spec = R"(format_version = 1
name = "tiny"
base_case = "{case}"

[[parameter]]
key = "wheel.defect.depth"
initial = 0.0013
lower = 0.0003
upper = 0.003

[[trace]]
file = "trace.csv"
[[trace.channel]]
column = "s8"
output = "rail_accel"
node = 71
noise_sd = 10.0

[optimizer]
method = "ceres_lm"
max_iterations = {iterations}
threads = 2
)";
  spec.replace(spec.find("{iterations}"), 12, std::to_string(max_iterations));
  spec.replace(spec.find("{case}"), 6, (kSourceDir / "data/cases/twin-short.toml").string());
  return spec;
}

}  // namespace wt::cli_test
