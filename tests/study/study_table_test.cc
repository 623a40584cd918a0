// The study's result table (study/study_table.h) and the summary's scalar outputs
// (study/study_point.h).
#include "study/study_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "study/study_point.h"

namespace wt {
namespace {

nlohmann::json Summary(double peak, int impacts) {
  nlohmann::json s = {
      {"peak", {{"contact_force_N", peak}}},
      {"case", "x"},
      {"wall_time_s", 1.5},
      {"contact_loss",
       {{{"start_s", 0.1}, {"end_s", 0.125}}, {{"start_s", 0.3}, {"end_s", 0.3125}}}}};
  s["impacts"] = nlohmann::json::array();
  for (int i = 0; i < impacts; ++i) s["impacts"].push_back({{"time_s", 0.1 * (i + 1)}});
  return s;
}

double OutputOf(const std::vector<std::pair<std::string, double>>& outputs,
                const std::string& name) {
  for (const auto& [n, v] : outputs)
    if (n == name) return v;
  return NAN;
}

TEST(StudyScalarOutputs, FlattensNestedObjectsAndListsWithoutTextOrWallTime) {
  const auto outputs = ScalarOutputs(Summary(4e5, 2));
  EXPECT_EQ(OutputOf(outputs, "peak.contact_force_N"), 4e5);
  EXPECT_EQ(OutputOf(outputs, "impacts.count"), 2.0);
  EXPECT_DOUBLE_EQ(OutputOf(outputs, "impacts.2.time_s"), 0.2);
  EXPECT_EQ(OutputOf(outputs, "contact_loss.count"), 2.0);
  // (0.125 - 0.1) + (0.3125 - 0.3), to the round-off of the differences.
  EXPECT_DOUBLE_EQ(OutputOf(outputs, "contact_loss.total_s"), 0.0375);
  EXPECT_TRUE(std::isnan(OutputOf(outputs, "wall_time_s")));
  EXPECT_TRUE(std::isnan(OutputOf(outputs, "case")));
}

TEST(StudyTableTest, RowsInInputOrderWhateverTheOrderOfCompletion) {
  StudyDesign design;
  design.kind = "grid";
  design.keys = {"vehicle.speed_kmh"};
  design.values = {"40", "60", "80"};
  std::vector<std::optional<nlohmann::json>> lines(3);
  // Point 2 finished first, with a third impact that the others lack; point 1 failed.
  lines[2] = nlohmann::json{{"point", 2}, {"status", "ok"}, {"summary", Summary(3e5, 3)}};
  lines[0] = nlohmann::json{{"point", 0}, {"status", "ok"}, {"summary", Summary(2e5, 1)}};
  lines[1] = nlohmann::json{{"point", 1}, {"status", "failed"}, {"error", "diverged, at 1,2"}};
  const StudyTable table = BuildStudyTable(design, {0, 1, 2}, lines);
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.rows[1].status, "failed");
  const std::vector<double> peak = table.Column("peak.contact_force_N");
  EXPECT_EQ(peak[0], 2e5);
  EXPECT_TRUE(std::isnan(peak[1]));
  EXPECT_EQ(peak[2], 3e5);
  EXPECT_TRUE(std::isnan(table.Column("impacts.3.time_s")[0]));
  const std::string csv = StudyTableCsv(table);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("point,vehicle.speed_kmh,status,", 0), 0u) << header;
  EXPECT_NE(csv.find("\n1,60,failed,"), std::string::npos);
  EXPECT_NE(csv.find(",diverged; at 1;2\n"), std::string::npos);  // the error kept on one field
  // The columns follow the first row that has them: point 2's third impact comes after point
  // 0's outputs, whatever the order in which the points finished.
  EXPECT_LT(header.find("impacts.1.time_s"), header.find("impacts.3.time_s")) << header;
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

// An output name from a (hand-edited) journal with a comma or a quote stays one CSV field, as
// keys and values do (base/format.h CsvSafeField: our CSVs are split on ',' without quoting).
TEST(StudyTableTest, OutputNamesStayOneFieldOfTheCsvHeader) {
  StudyDesign design;
  design.kind = "table";
  design.keys = {"vehicle.speed_kmh"};
  design.values = {"40"};
  std::vector<std::optional<nlohmann::json>> lines(1);
  lines[0] = nlohmann::json::parse(R"({"point":0,"status":"ok","summary":{"a,\"b":1}})");
  const std::string csv = StudyTableCsv(BuildStudyTable(design, {0}, lines));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "point,vehicle.speed_kmh,status,a;;b,error");
}

}  // namespace
}  // namespace wt
