// Rail accelerations decimated by output.every are low-passed before decimation: the direct
// solver's undamped Nyquist-rate oscillation must not alias into the band (it did, by 50 % of
// the signal, when the filter ran on the decimated samples).
#include <gtest/gtest.h>

#include <cmath>

#include "model/case_io.h"
#include "model/simulation.h"

namespace wt {
namespace {

TEST(DecimatedOutput, LowPassedRailAccelerationDoesNotAlias) {
  Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml",
                    {"simulation.duration=0.05", "output.rail_nodes=[41]", "output.sleepers=[]"});
  Case decimated = c;
  decimated.output.every = 10;
  const SimulationResult full = Simulation(c).Run();
  const SimulationResult every10 = Simulation(decimated).Run();
  const Channel& a = full.Find("rail_accel:node=41:lowpass_hz=5000");
  const Channel& b = every10.Find("rail_accel:node=41:lowpass_hz=5000");
  ASSERT_EQ(a.name, "node41_accel_lp5000Hz");
  ASSERT_EQ(b.values.size(), a.values.size() / 10 + 1);
  double peak = 0.0, diff = 0.0;
  for (size_t i = 0; i < b.values.size(); ++i) {
    peak = std::max(peak, std::abs(a.values[10 * i]));
    diff = std::max(diff, std::abs(a.values[10 * i] - b.values[i]));
  }
  ASSERT_GT(peak, 0.0);
  // The same filter on the same full-rate samples: equal to round-off.
  EXPECT_LT(diff / peak, 1e-12);
}

}  // namespace
}  // namespace wt
