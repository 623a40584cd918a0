// libFuzzer target: calibration-spec text -> a file -> wt::calib::LoadCalibrationSpec (the
// reader, the schema and the loader's checks), with the loader's promises checked.
//
// Expected outcomes are a CalibrationSpec or a wt::InputError (a TOML syntax error is one too).
// A crash, another exception, a hang, a runaway allocation, a WT_CHECK failure or a broken
// property below is a bug. The input goes through a file because the loader's entry point
// takes a path (it resolves the spec's relative paths from it); the file is in /dev/shm when
// there is one.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "base/errors.h"
#include "core/spec.h"
#include "fuzz_support.h"

namespace {

std::string ScratchPath() {
  const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm")
                                        ? "/dev/shm"
                                        : std::filesystem::temp_directory_path();
  return (dir / ("wheeltrack-fuzz-spec-" + std::to_string(getpid()) + ".toml")).string();
}

// The error names the spec file (with a line for a syntax error) and says why. Keys and values
// quoted from the file may hold a newline or a NUL: main.cc prints the message through
// OneLine(), so that is not checked here.
void CheckError(const wt::InputError& e, const std::string& path) {
  WT_FUZZ_EXPECT(!e.reason().empty());
  WT_FUZZ_EXPECT(e.source().starts_with(path));
}

// What a loaded spec promises CalibrationProblem (calibration/core/spec.h).
void CheckSpec(const wt::calib::CalibrationSpec& spec) {
  WT_FUZZ_EXPECT(std::filesystem::path(spec.base_case).is_absolute());
  WT_FUZZ_EXPECT(!spec.traces.empty() || !spec.targets.empty());
  bool free = !spec.parameters.empty();
  for (const wt::calib::TraceSpec& t : spec.traces) {
    WT_FUZZ_EXPECT(std::filesystem::path(t.file).is_absolute());
    WT_FUZZ_EXPECT(!t.channels.empty());
    for (const wt::calib::ChannelMap& c : t.channels) {
      free = free || c.offset.fit || c.gain.fit;
      for (const wt::calib::Nuisance* n : {&c.offset, &c.gain}) {
        WT_FUZZ_EXPECT(n->lower <= n->initial && n->initial <= n->upper);
        WT_FUZZ_EXPECT(!n->fit || n->lower < n->upper);
      }
    }
  }
  WT_FUZZ_EXPECT(free);  // something to fit: no optimiser sees zero variables
  for (const wt::calib::FreeParameter& p : spec.parameters) {
    WT_FUZZ_EXPECT(!p.key.empty());
    WT_FUZZ_EXPECT(p.lower < p.upper && p.lower <= p.initial && p.initial <= p.upper);
    WT_FUZZ_EXPECT(p.prior_mean.has_value() == p.prior_sd.has_value());
  }
  const std::vector<double>& bands = spec.optimizer.band_stages_hz;
  WT_FUZZ_EXPECT(std::is_sorted(bands.begin(), bands.end()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  static const std::string path = ScratchPath();
  {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    WT_FUZZ_EXPECT(out != nullptr);
    WT_FUZZ_EXPECT(std::fwrite(data, 1, size, out) == size);
    std::fclose(out);
  }
  try {
    CheckSpec(wt::calib::LoadCalibrationSpec(path));
  } catch (const wt::InputError& e) {
    CheckError(e, path);
  }
  return 0;
}
