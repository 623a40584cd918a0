// The designs of a study (study/design.h): the grid's order, the sampled designs' bounds, the
// table of points, and the one-line errors of bad options.
#include "study/design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "base/errors.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const DesignOptions& options) {
  try {
    MakeDesign(options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyDesign, GridIsTheFullFactorialWithTheLastKeyFastest) {
  DesignOptions o;
  o.grid = {"vehicle.speed_kmh=40,60", "track.support.pad_stiffness=1e8:3e8:1e8",
            "integration.solver=direct,modal"};
  const StudyDesign d = MakeDesign(o);
  ASSERT_EQ(d.points(), 2u * 3u * 2u);
  EXPECT_EQ(d.keys[1], "track.support.pad_stiffness");
  EXPECT_EQ(d.Value(0, 0), "40");
  EXPECT_EQ(d.Value(0, 1), "1e+08");
  EXPECT_EQ(d.Value(1, 2), "modal");  // the last key varies fastest
  EXPECT_EQ(d.Value(2, 1), "2e+08");
  EXPECT_EQ(d.Value(6, 0), "60");
  EXPECT_EQ(d.Value(11, 1), "3e+08");
}

TEST(StudyDesign, RangeAndGridCombineAsAxes) {
  DesignOptions o;
  o.range = "vehicle.speed_kmh=0.1:0.3:0.1";
  o.grid = {"wheel.defect.depth=0.001,0.002"};
  const StudyDesign d = MakeDesign(o);
  ASSERT_EQ(d.points(), 6u);
  EXPECT_EQ(d.Value(4, 0), "0.3");  // rounded to 12 digits, not 0.30000000000000004
}

TEST(StudyDesign, SampledValuesStayInTheirBoundsAndLogSpreadsByDecade) {
  DesignOptions o;
  o.sample = "lhs";
  o.samples = 200;
  o.vary = {"track.support.pad_stiffness=1e7:1e9:log", "vehicle.speed_kmh=40:120"};
  const StudyDesign d = MakeDesign(o);
  ASSERT_EQ(d.points(), 200u);
  int below_1e8 = 0;
  for (size_t p = 0; p < d.points(); ++p) {
    const double k = std::stod(d.Value(p, 0)), v = std::stod(d.Value(p, 1));
    EXPECT_GT(k, 1e7);
    EXPECT_LT(k, 1e9);
    EXPECT_GT(v, 40.0);
    EXPECT_LT(v, 120.0);
    below_1e8 += k < 1e8;
  }
  // Uniform in log: exactly half of the Latin hypercube's strata lie below the middle decade.
  EXPECT_EQ(below_1e8, 100);
}

TEST(StudyDesign, SaltelliHasBaseRowsTimesKeysPlusTwoPoints) {
  DesignOptions o;
  o.sample = "saltelli";
  o.samples = 16;
  o.vary = {"vehicle.speed_kmh=40:120", "wheel.defect.depth=0.0005:0.002",
            "track.support.pad_stiffness=1e8:3e8"};
  const StudyDesign d = MakeDesign(o);
  EXPECT_EQ(d.points(), 16u * 5u);
  EXPECT_EQ(d.saltelli_rows, 16);
  // AB^(1) of row 0 takes key 0 from B and the others from A.
  EXPECT_EQ(d.Value(2, 0), d.Value(1, 0));
  EXPECT_EQ(d.Value(2, 1), d.Value(0, 1));
  EXPECT_EQ(d.Value(2, 2), d.Value(0, 2));
}

TEST(StudyDesign, SameSeedSameDesignOtherSeedAnother) {
  DesignOptions o;
  o.sample = "sobol";
  o.samples = 8;
  o.vary = {"vehicle.speed_kmh=40:120"};
  const StudyDesign a = MakeDesign(o), b = MakeDesign(o);
  o.seed = 2;
  const StudyDesign c = MakeDesign(o);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
}

TEST(StudyDesign, TableOfPointsKeepsTheFileOrderAndNamesBadLines) {
  const fs::path file = fs::temp_directory_path() / ("design-table-" + std::to_string(getpid()));
  std::ofstream(file) << "\xEF\xBB\xBFvehicle.speed_kmh, integration.solver\n# comment\n"
                         "80,modal\n\n40.0,direct\n";
  DesignOptions o;
  o.points_file = file.string();
  const StudyDesign d = MakeDesign(o);
  ASSERT_EQ(d.points(), 2u);
  EXPECT_EQ(d.keys[1], "integration.solver");
  EXPECT_EQ(d.Value(0, 0), "80");
  EXPECT_EQ(d.Value(1, 0), "40");
  EXPECT_EQ(d.Value(1, 1), "direct");
  std::ofstream(file) << "vehicle.speed_kmh,integration.solver\n80,modal\n40\n";
  EXPECT_EQ(ErrorOf(o), file.string() + ":3: row: 1 values for 2 columns");
  std::ofstream(file) << "vehicle.sped_kmh\n80\n";
  EXPECT_NE(ErrorOf(o).find(":1: vehicle.sped_kmh: unknown key (did you mean "
                            "'vehicle.speed_kmh'?)"),
            std::string::npos)
      << ErrorOf(o);
  fs::remove(file);
}

TEST(StudyDesign, BadOptionsAreOneLineErrors) {
  DesignOptions none;
  EXPECT_NE(ErrorOf(none).find("give --range, --grid, --sample"), std::string::npos);
  DesignOptions both;
  both.grid = {"vehicle.speed_kmh=40,60"};
  both.sample = "lhs";
  both.samples = 4;
  both.vary = {"wheel.defect.depth=0.001:0.002"};
  EXPECT_NE(ErrorOf(both).find("alternatives"), std::string::npos);
  DesignOptions bounds;
  bounds.sample = "lhs";
  bounds.samples = 4;
  bounds.vary = {"vehicle.speed_kmh=120:40"};
  EXPECT_EQ(ErrorOf(bounds), "--vary: vehicle.speed_kmh=120:40: LO must be below HI");
  bounds.vary = {"vehicle.speed_kmh=0:40:log"};
  EXPECT_EQ(ErrorOf(bounds), "--vary: vehicle.speed_kmh=0:40:log: a log range needs LO > 0");
  bounds.vary = {"vehicle.speed_kmh=40:120"};
  bounds.sample = "random";
  EXPECT_EQ(ErrorOf(bounds), "--sample: random: expected lhs, sobol or saltelli");
  DesignOptions twice;
  twice.grid = {"vehicle.speed_kmh=40,60", "vehicle.speed_kmh=80"};
  EXPECT_NE(ErrorOf(twice).find("varied twice"), std::string::npos);
  DesignOptions empty_value;
  empty_value.grid = {"vehicle.speed_kmh=40,,60"};
  EXPECT_NE(ErrorOf(empty_value).find("an empty value"), std::string::npos);
  DesignOptions huge;
  huge.grid = {"vehicle.speed_kmh=1:10000:1", "wheel.defect.depth=1:10000:1"};
  EXPECT_NE(ErrorOf(huge).find("more than 10000000"), std::string::npos);
}

}  // namespace
}  // namespace wt
