// The sensor model finds its channels by id: a run whose outputs are reordered (and mixed with
// channels no sensor reads) gives the sensors the very same series.
#include "core/sensors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "model/case_io.h"

namespace wt::calib {
namespace {

std::vector<SensorRequest> Requests() {
  std::vector<SensorRequest> requests(5);
  requests[0].map.output = OutputKind::kRailAccel;
  requests[0].map.node = 71;
  requests[1].map.output = OutputKind::kMassAccel;
  requests[1].map.mass = "wheelset";
  requests[2].map.output = OutputKind::kContactForce;
  requests[3].map.output = OutputKind::kSleeperDisplacement;
  requests[3].map.sleeper = 8;
  requests[4].map.output = OutputKind::kRailDisplacement;
  requests[4].map.position = 3.8;
  for (SensorRequest& r : requests) r.cutoff_hz = 5000;
  return requests;
}

TEST(Sensors, ChannelIdsAreTheLayoutsIds) {
  const std::vector<SensorRequest> r = Requests();
  EXPECT_EQ(SensorChannelId(r[0].map), "rail_accel:node=71");
  EXPECT_EQ(SensorChannelId(r[1].map), "mass_accel:wheelset");
  EXPECT_EQ(SensorChannelId(r[2].map), "contact_force");
  EXPECT_EQ(SensorChannelId(r[3].map), "sleeper_displacement:sleeper=8");
  EXPECT_EQ(SensorChannelId(r[4].map), "rail_displacement:x=3.8");
  // And back: synth's --channel NAME=ID.
  const ChannelMap m = SensorMapOf("s8", ParseChannelId("rail_accel:node=71"));
  EXPECT_EQ(m.column, "s8");
  EXPECT_EQ(m.output, OutputKind::kRailAccel);
  EXPECT_EQ(m.node, 71);
  EXPECT_THROW(SensorMapOf("p", ParseChannelId("penetration")), InputError);
}

TEST(Sensors, ReorderedOutputsGiveTheSameSeries) {
  const Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml",
                          {"simulation.duration=0.01"});
  const std::vector<SensorRequest> requests = Requests();
  const SensorSeries reference = SimulateSensors(c, requests);

  // The same channels reversed, with others in between and a different file order.
  OutputRequest permuted = SensorOutputRequest(requests);
  std::reverse(permuted.channels.begin(), permuted.channels.end());
  permuted.channels.insert(permuted.channels.begin() + 2, "penetration");
  permuted.channels.insert(permuted.channels.begin(), "rail_velocity:node=31");
  permuted.channels.push_back("mass_displacement:bogie");
  Simulation simulation(c);
  const SensorSeries series =
      SensorSeriesFrom(simulation.Run(permuted), requests, c.simulation.time_step);

  EXPECT_EQ(series.time, reference.time);
  ASSERT_EQ(series.channel.size(), requests.size());
  for (size_t k = 0; k < requests.size(); ++k)
    EXPECT_EQ(series.channel[k], reference.channel[k]) << SensorChannelId(requests[k].map);
  EXPECT_EQ(series.summary.peak_force, reference.summary.peak_force);
}

}  // namespace
}  // namespace wt::calib
