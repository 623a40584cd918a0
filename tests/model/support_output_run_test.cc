// A sleeper hanging over a 1 mm void (sleeper 8 of the paper case, ballast_gap on the spring
// under it, modal solver, 0.2 s): the void closes as the wheel approaches and opens after it
// has passed; the force is 0 while open; the events of the summary (found at every step) are
// the transitions of the recorded series (written at every step, output.every = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/case_io.h"
#include "model/run_output.h"
#include "model/simulation.h"

namespace wt {
namespace {
namespace fs = std::filesystem;

constexpr double kGap = 1e-3;  // m, the void under sleeper 8

// The paper case with the void, as a case file in the temporary folder.
Case HangingSleeperCase(const std::string& every = "1") {
  const std::string source = std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml";
  std::ifstream in(source);
  std::ostringstream text;
  text << in.rdbuf();
  text << "\n[[track.sleeper_override]]\nsleepers = [8]\nballast_gap = [1e-3, 0.0, 0.0, 0.0]\n";
  const fs::path path = fs::temp_directory_path() / "wt-support-output-hanging.toml";
  std::ofstream(path) << text.str();
  Case c = LoadCase(path.string(), {"integration.solver=modal", "simulation.duration=0.2",
                                    "output.every=" + every});
  fs::remove(path);
  return c;
}

class SupportOutputRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    case_ = new Case(HangingSleeperCase());
    simulation_ = new Simulation(*case_);
    result_ = new SimulationResult(simulation_->Run());
  }
  static void TearDownTestSuite() {
    delete result_;
    delete simulation_;
    delete case_;
  }
  static const std::vector<double>& Series(const std::string& quantity) {
    return result_->Find(quantity + ":sleeper=8:element=ballast1").values;
  }
  static Case* case_;
  static Simulation* simulation_;
  static SimulationResult* result_;
};
Case* SupportOutputRun::case_ = nullptr;
Simulation* SupportOutputRun::simulation_ = nullptr;
SimulationResult* SupportOutputRun::result_ = nullptr;

TEST_F(SupportOutputRun, TheVoidClosesAsTheWheelApproachesAndOpensAfter) {
  ASSERT_EQ(result_->summary.supports.size(), 1u);
  const SupportElementSummary& e = result_->summary.supports[0];
  EXPECT_EQ(e.sleeper, 8);
  EXPECT_EQ(e.element, "ballast1");
  EXPECT_EQ(e.gap, kGap);
  EXPECT_TRUE(e.one_sided);
  EXPECT_FALSE(e.in_contact_at_start);  // the sleeper hangs from the rail at rest
  ASSERT_FALSE(e.closes_s.empty());
  ASSERT_FALSE(e.opens_s.empty());
  // Where the wheel is at the first closing and at the last opening, against sleeper 8.
  const std::vector<double>& wheel = result_->Find("wheel_position").values;
  const std::vector<double>& time = result_->time;
  auto wheel_at = [&](double t) {
    return wheel[std::lower_bound(time.begin(), time.end(), t) - time.begin()];
  };
  const double sleeper8 = 7 * case_->track.sleeper_spacing;
  EXPECT_LT(wheel_at(e.closes_s.front()), sleeper8);
  EXPECT_GT(wheel_at(e.opens_s.back()), sleeper8);
  EXPECT_GT(e.opens_s.back(), e.closes_s.front());
  // Open at the end: as many openings as closings, the last one an opening.
  EXPECT_EQ(e.closes_s.size(), e.opens_s.size());
  EXPECT_GT(e.max_force, 0.0);
  EXPECT_EQ(e.min_opening, 0.0);
  EXPECT_GT(e.max_opening, 0.0);
  EXPECT_LE(e.max_opening, kGap + 2e-3);  // the sleeper lifts less than 2 mm off its rest
  ::testing::Test::RecordProperty("first_close_s", std::to_string(e.closes_s.front()));
  ::testing::Test::RecordProperty("last_open_s", std::to_string(e.opens_s.back()));
}

TEST_F(SupportOutputRun, ForceIsZeroWhileOpenAndOpeningIsTheGapLessCompression) {
  const std::vector<double>& force = Series("support_force");
  const std::vector<double>& compression = Series("support_compression");
  const std::vector<double>& opening = Series("support_opening");
  const std::vector<double>& contact = Series("support_contact");
  long open_rows = 0, closed_rows = 0;
  for (size_t i = 0; i < force.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(contact[i] == 0.0 || contact[i] == 1.0);
    EXPECT_EQ(opening[i], std::max(0.0, kGap - compression[i]));  // the same arithmetic
    if (contact[i] == 0.0) {
      ++open_rows;
      EXPECT_EQ(force[i], 0.0);
    } else {
      ++closed_rows;
      EXPECT_GT(force[i], 0.0);
      EXPECT_GT(compression[i], kGap);  // in contact only beyond the gap (one-sided law)
    }
  }
  EXPECT_GT(open_rows, 0);
  EXPECT_GT(closed_rows, 0);
}

TEST_F(SupportOutputRun, EventsAreTheTransitionsOfTheRecordedSeries) {
  ASSERT_EQ(case_->output.every, 1);  // a row per step: the series sees every transition
  const SupportElementSummary& e = result_->summary.supports[0];
  const std::vector<double>& contact = Series("support_contact");
  const std::vector<double>& force = Series("support_force");
  const std::vector<double>& opening = Series("support_opening");
  std::vector<double> closes, opens;
  for (size_t i = 1; i < contact.size(); ++i) {
    if (contact[i] == 1.0 && contact[i - 1] == 0.0) closes.push_back(result_->time[i]);
    if (contact[i] == 0.0 && contact[i - 1] == 1.0) opens.push_back(result_->time[i]);
  }
  EXPECT_EQ(e.closes_s, closes);
  EXPECT_EQ(e.opens_s, opens);
  EXPECT_EQ(e.in_contact_at_start, contact[0] == 1.0);
  const auto peak = std::max_element(force.begin(), force.end());
  EXPECT_EQ(e.max_force, *peak);
  EXPECT_EQ(e.max_force_time, result_->time[peak - force.begin()]);
  EXPECT_EQ(e.min_opening, *std::min_element(opening.begin(), opening.end()));
  EXPECT_EQ(e.max_opening, *std::max_element(opening.begin(), opening.end()));
  // summary.json and the console summary carry them.
  const nlohmann::json json = SummaryJson(*case_, result_->summary);
  ASSERT_TRUE(json.contains("support_events"));
  const nlohmann::json& events = json["support_events"][0];
  EXPECT_EQ(events["sleeper"], 8);
  EXPECT_EQ(events["element"], "ballast1");
  EXPECT_EQ(events["closes_s"].get<std::vector<double>>(), closes);
  EXPECT_EQ(events["opens_s"].get<std::vector<double>>(), opens);
  EXPECT_EQ(events["max_force_N"].get<double>(), e.max_force);
  const std::string brief = BriefReport(*case_, result_->summary);
  EXPECT_NE(brief.find("  sleeper 8 ballast1 (gap 1 mm): open at t = 0; closes "),
            std::string::npos)
      << brief;
}

// The events come from every step: a run written every 7th step finds the same ones, at times
// its own rows miss.
TEST_F(SupportOutputRun, EventsDoNotDependOnTheOutputStride) {
  Simulation strided(HangingSleeperCase("7"));
  const SimulationResult r = strided.Run();
  ASSERT_EQ(r.summary.supports.size(), 1u);
  const SupportElementSummary &every_step = result_->summary.supports[0],
                              &every_7th = r.summary.supports[0];
  EXPECT_EQ(every_7th.closes_s, every_step.closes_s);
  EXPECT_EQ(every_7th.opens_s, every_step.opens_s);
  EXPECT_EQ(every_7th.max_force, every_step.max_force);
  EXPECT_EQ(every_7th.max_opening, every_step.max_opening);
  size_t missed = 0;
  for (double t : every_step.closes_s)
    missed += !std::binary_search(r.time.begin(), r.time.end(), t);
  EXPECT_GT(missed, 0u);  // the strided series alone could not place them
}

}  // namespace
}  // namespace wt
