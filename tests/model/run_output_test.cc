// summary.json: the summary's figures written by nlohmann::json read back to the same doubles,
// keys in sorted order (as the run folders have always had them), undefined events left out.
#include "model/run_output.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace wt {
namespace {

RunSummary HandMadeSummary() {
  RunSummary s;
  s.dofs = 730;
  s.static_state.wheel_load = 99993.33;
  s.static_state.penetration = 9.5401712101152083e-05;
  s.static_state.rail_deflection = 0.1 + 0.2;  // 17 significant digits to keep
  s.peak_force = 401544.38035815617;
  s.peak_time = 0.32696499999982936;
  s.accelerations = {{"wheelset", 13.876981308700842 * 9.81, 0.3267599999998303},
                     {"bogie", 3.3620377442401725 * 9.81, 0.14071500000007034}};
  s.impacts = {{0.14035, 379235.7, 0.140155},
               {0.32696, 401544.4, std::nan("")},   // no landing: the key is left out
               {std::nan(""), std::nan(""), 0.5}};  // no sample in the window: no event
  s.contact_loss = {{0.13882, 0.14015}};
  s.wall_time = 6.9;
  s.steps = 80000;
  s.steps_taken = 12722;
  s.newton_iterations = 158498;
  s.max_newton_iterations = 4;
  s.integrator = "generalized-alpha";
  return s;
}

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

TEST(SummaryJson, ValuesReadBackExactlyWithSortedKeys) {
  Case c;
  c.name = "hand-made";
  const RunSummary s = HandMadeSummary();
  const std::string text = ToJson(SummaryJson(c, s));
  ASSERT_EQ(text.back(), '\n');
  const nlohmann::ordered_json json = nlohmann::ordered_json::parse(text);  // keeps file order
  std::vector<std::string> keys;
  for (const auto& [key, value] : json.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"accel_g", "accel_time_s", "case", "contact_loss",
                                            "dofs", "impacts", "peak", "solver", "static",
                                            "version", "wall_time_s"}));
  EXPECT_EQ(json["case"], "hand-made");
  EXPECT_EQ(json["dofs"].get<int>(), 730);
  EXPECT_TRUE(json["dofs"].is_number_integer());
  EXPECT_EQ(Bits(json["static"]["rail_deflection_m"].get<double>()), Bits(0.1 + 0.2));
  EXPECT_EQ(Bits(json["static"]["penetration_m"].get<double>()), Bits(9.5401712101152083e-05));
  EXPECT_EQ(Bits(json["peak"]["impact_force_ratio"].get<double>()),
            Bits(s.peak_force / s.static_state.wheel_load));
  // accel_g is |a| / 9.81, keyed by mass name (sorted).
  EXPECT_EQ(json["accel_g"].begin().key(), "bogie");
  EXPECT_EQ(Bits(json["accel_g"]["wheelset"].get<double>()),
            Bits(s.accelerations[0].max_abs_accel / 9.81));
  ASSERT_EQ(json["impacts"].size(), 2u);
  EXPECT_TRUE(json["impacts"][0].contains("landing_s"));
  EXPECT_FALSE(json["impacts"][1].contains("landing_s"));
  EXPECT_EQ(json["contact_loss"][0]["end_s"].get<double>(), 0.14015);
  EXPECT_EQ(json["solver"]["newton_iterations"].get<long>(), 158498);
  EXPECT_EQ(json["solver"]["steps_taken"].get<long>(), 12722);
  // wall_time_s on a line of its own (tests/cli/simulate_test.cc drops that line).
  EXPECT_NE(text.find("\n    \"wall_time_s\": 6.9"), std::string::npos) << text;
}

}  // namespace
}  // namespace wt
