#include "core/spec.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "base/errors.h"
#include "io/fifo_support.h"

namespace wt::calib {
namespace {

TEST(CalibrationSpecReference, CheckedInDocsMatchTheDeclarations) {
  std::ifstream in(std::string(WHEELTRACK_SOURCE_DIR) + "/docs/calibration-reference.md");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), CalibrationReferenceDocument())
      << "regenerate with: build/wheeltrack config-reference --calibration > "
         "docs/calibration-reference.md";
}

TEST(CalibrationSpec, PaperTargetsSpecLoadsWithAbsolutePaths) {
  const CalibrationSpec spec = LoadCalibrationSpec(std::string(WHEELTRACK_SOURCE_DIR) +
                                                   "/data/calibration/paper-targets.toml");
  EXPECT_EQ(spec.parameters.size(), 2u);
  EXPECT_EQ(spec.targets.size(), 3u);
  EXPECT_TRUE(spec.base_case.find("data/cases/paper-60kmh.toml") != std::string::npos);
  EXPECT_EQ(spec.base_case.front(), '/');
}

TEST(CalibrationSpec, LogScaleByDefaultForStiffnessAndDamping) {
  EXPECT_TRUE(IsLogByDefault("track.support.pad_stiffness"));
  EXPECT_TRUE(IsLogByDefault("track.support.ballast_damping[2]"));
  EXPECT_FALSE(IsLogByDefault("wheel.defect.depth"));
}

// A spec written to a temporary file (the base case and the trace are only named: the loader
// resolves their paths, CalibrationProblem reads them).
class SpecFile {
 public:
  SpecFile(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("wheeltrack-spec-test-" + std::to_string(getpid()) + "-" + name + ".toml")) {
    std::ofstream(path_) << text;
  }
  ~SpecFile() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

std::string TraceOnlySpec(const std::string& channel_extra) {
  return "format_version = 1\nbase_case = \"case.toml\"\n[optimizer]\nmethod = \"ceres_lm\"\n"
         "[[trace]]\nfile = \"trace.csv\"\n[[trace.channel]]\ncolumn = \"s8\"\n"
         "output = \"rail_accel\"\nnode = 71\n" +
         channel_extra;
}

InputError LoadErrorOf(const std::string& path) {
  try {
    LoadCalibrationSpec(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError("", "", "");
}

// No [[parameter]] and no fitted offset or gain: once a Ceres abort (a parameter block of size
// 0) with a half-written result folder, and with bobyqa an exit 0 listing files it did not
// write. Refused at load, before anything is run or written, naming what to add.
TEST(CalibrationSpec, NothingFreeIsRefusedAtLoad) {
  const SpecFile file("nothing-free", TraceOnlySpec(""));
  const InputError error = LoadErrorOf(file.path());
  EXPECT_EQ(error.source(), file.path());
  EXPECT_EQ(error.where(), "parameter");
  EXPECT_EQ(error.reason(),
            "nothing to fit: no [[parameter]] and no channel with offset.fit or gain.fit = true");
  // An offset given but held (fit = false) is not free either.
  const SpecFile held("offset-held",
                      TraceOnlySpec("offset = { initial = 0.001, lower = 0, upper = 0.002 }\n"));
  EXPECT_EQ(LoadErrorOf(held.path()).where(), "parameter");
}

// A spec of offsets only (aligning traces) or of gains only is allowed: it loads with no
// [[parameter]] (CalibrationProblemZeroParameters runs both optimisers on it).
TEST(CalibrationSpec, OffsetsOrGainsOnlyLoad) {
  for (const std::string nuisance :
       {"offset = { initial = 0, lower = -0.002, upper = 0.002, "
        "fit = true }\n",
        "gain = { initial = 1, lower = 0.5, upper = 2, fit = true }\n"}) {
    const SpecFile file("nuisance-only", TraceOnlySpec(nuisance));
    const CalibrationSpec spec = LoadCalibrationSpec(file.path());
    EXPECT_TRUE(spec.parameters.empty());
    ASSERT_EQ(spec.traces.size(), 1u);
    EXPECT_TRUE(spec.traces[0].channels[0].offset.fit || spec.traces[0].channels[0].gain.fit);
  }
}

// A FIFO as the spec once blocked forever: refused at once (io/toml_file.h).
TEST(CalibrationSpec, AFifoIsRefusedAtOnce) {
  const test::ScratchFifo fifo("spec.toml");
  InputError error("", "", "");
  const double seconds = test::SecondsOfCallOn(fifo, [&] { error = LoadErrorOf(fifo.path()); });
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(error.reason(), "is a FIFO (named pipe), not a regular TOML file");
}

}  // namespace
}  // namespace wt::calib
