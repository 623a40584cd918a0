// The sweep command with one key: one row per value, and a value that cannot run is a failed
// row (the designs, resume, shards: study_cli_test.cc).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

struct SweepTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  size_t Column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

SweepTable ReadSweep(const fs::path& folder) {
  SweepTable table;
  const std::vector<std::string> lines = Lines(ReadFile(folder / "sweep.csv"));
  if (lines.empty()) return table;
  table.header = SplitCsvLine(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) table.rows.push_back(SplitCsvLine(lines[i]));
  return table;
}

RunResult Sweep(const fs::path& work_dir, const fs::path& folder, const std::string& range,
                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"sweep", kPaperCase.string()};
  args.insert(args.end(), kShortRun.begin(), kShortRun.end());
  args.insert(args.end(), extra.begin(), extra.end());
  for (const std::string& arg : {std::string("--range"), range, std::string("--out"),
                                 folder.string(), std::string("--threads"), std::string("2")})
    args.push_back(arg);
  return RunWheeltrack(args, work_dir);
}

TEST(CliSweep, OneRowPerSpeed) {
  ScratchDir scratch("sweep");
  const fs::path folder = scratch.path() / "speeds";
  const RunResult result = Sweep(scratch.path(), folder, "vehicle.speed_kmh=40:80:20");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"speeds"}));
  const SweepTable table = ReadSweep(folder);
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.header[0], "point");
  EXPECT_EQ(table.header[1], "vehicle.speed_kmh");
  const size_t status = table.Column("status"), peak = table.Column("peak.contact_force_N"),
               load = table.Column("static.wheel_load_N"), car = table.Column("accel_g.car_body");
  const char* speeds[] = {"40", "60", "80"};
  for (size_t i = 0; i < 3; ++i) {
    const std::vector<std::string>& row = table.rows[i];
    ASSERT_EQ(row.size(), table.header.size()) << "row " << i;
    EXPECT_EQ(row[0], std::to_string(i));
    EXPECT_EQ(row[1], speeds[i]);
    EXPECT_EQ(row[status], "ok");
    EXPECT_GT(std::stod(row[peak]), 0.0);
    EXPECT_NEAR(std::stod(row[load]), 10193.0 * 9.81, 1.0);
    EXPECT_FALSE(row[car].empty());
  }
  const Json json = Json::Parse(ReadFile(folder / "sweep.json"));
  EXPECT_EQ(json["key"].string, "vehicle.speed_kmh");
  ASSERT_EQ(json["rows"].array.size(), 3u);
  EXPECT_EQ(json["rows"].array[1]["value"].number, 60.0);
  EXPECT_TRUE(json["rows"].array[1]["summary"].Has("accel_g"));
}

TEST(CliSweep, AnInvalidValueIsAFailedRowAndTheOthersRun) {
  // Starting at 15 m on the 16.3 m rail, 660 km/h for 0.01 s would run off its end; the first
  // value is the bad one, so the sweep must not stop at it.
  ScratchDir scratch("sweep-invalid");
  const fs::path folder = scratch.path() / "speeds";
  const RunResult result = Sweep(scratch.path(), folder, "vehicle.speed_kmh=660:60:-300",
                                 {"--set", "vehicle.start_position=15"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const SweepTable table = ReadSweep(folder);
  ASSERT_EQ(table.rows.size(), 3u);
  const size_t status = table.Column("status"), error = table.Column("error"),
               peak = table.Column("peak.contact_force_N");
  EXPECT_EQ(table.rows[0][1], "660");
  EXPECT_EQ(table.rows[0][status], "failed");
  EXPECT_NE(table.rows[0][error].find("leave the modelled rail"), std::string::npos)
      << table.rows[0][error];
  EXPECT_TRUE(table.rows[0][peak].empty());
  EXPECT_EQ(table.rows[0].size(), table.header.size());
  for (size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(table.rows[i][status], "ok") << table.rows[i][0];
    EXPECT_GT(std::stod(table.rows[i][peak]), 0.0);
    EXPECT_TRUE(table.rows[i][error].empty());
  }
  EXPECT_EQ(table.rows[1][1], "360");
  EXPECT_EQ(table.rows[2][1], "60");
  const Json json = Json::Parse(ReadFile(folder / "sweep.json"));
  EXPECT_EQ(json["rows"].array[0]["status"].string, "failed");
  EXPECT_NE(json["rows"].array[0]["error"].string.find("leave the modelled rail"),
            std::string::npos);
}

}  // namespace
}  // namespace wt::cli_test
