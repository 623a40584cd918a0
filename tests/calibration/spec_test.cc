#include "core/spec.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "base/errors.h"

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

}  // namespace
}  // namespace wt::calib
