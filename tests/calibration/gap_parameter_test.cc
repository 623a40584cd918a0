// Free support gaps and the sleeper accelerometer of the hanging-sleeper calibration
// (core/override_slot.h, core/hanging_sleeper.h, core/sensors.h).
#include <gtest/gtest.h>

#include "base/errors.h"
#include "core/hanging_sleeper.h"
#include "core/override_slot.h"
#include "core/sensors.h"
#include "model/case_io.h"

namespace wt::calib {
namespace {

const std::string kCase =
    std::string(WHEELTRACK_SOURCE_DIR) + "/data/calibration/hanging-sleeper-case.toml";

TEST(GapParameter, BallastGapSlotSetsTheOverride) {
  Case c = LoadCase(kCase);
  const auto slot = SleeperOverrideSlot("track.sleeper_override[3].ballast_gap[0]", c);
  ASSERT_TRUE(slot.has_value());
  (*slot)(c, 1.2e-3, "spec.toml");
  EXPECT_EQ((*c.track.overrides[3].ballast_gap)[0], 1.2e-3);  // exact: the value is stored
  EXPECT_EQ(c.track.overrides[3].sleepers, std::vector<int>{9});
}

TEST(GapParameter, NegativeGapIsARangeError) {
  Case c = LoadCase(kCase);
  const auto slot = SleeperOverrideSlot("track.sleeper_override[0].ballast_gap[0]", c);
  ASSERT_TRUE(slot.has_value());
  EXPECT_THROW((*slot)(c, -1e-4, "spec.toml"), InputError);
}

TEST(GapParameter, GapKeysAreRecognised) {
  EXPECT_TRUE(IsSupportGapKey("track.sleeper_override[2].ballast_gap[0]"));
  EXPECT_TRUE(IsSupportGapKey("track.sleeper_override[0].pad_gap"));
  EXPECT_FALSE(IsSupportGapKey("track.sleeper_override[0].ballast_stiffness[0]"));
  EXPECT_FALSE(IsSupportGapKey("track.support.pad_gap"));
}

TEST(GapParameter, SleeperAccelerometerIsTheLayoutChannel) {
  ChannelMap m;
  m.output = OutputKind::kSleeperAccel;
  m.sleeper = 8;
  EXPECT_EQ(SensorChannelId(m), "sleeper_accel:sleeper=8");
  EXPECT_EQ(UnitOf(OutputKind::kSleeperAccel), "m/s^2");
  EXPECT_EQ(OutputName(OutputKind::kSleeperAccel), "sleeper_accel");
}

}  // namespace
}  // namespace wt::calib
