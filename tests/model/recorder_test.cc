// A run records what its request asks for and nothing else: the same series, bit for bit, as
// the run folder's channels of the same name, whatever the order or the stride.
#include "model/recorder.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/errors.h"
#include "model/case_io.h"
#include "model/simulation.h"

namespace wt {
namespace {

Case ShortPaperCase() {
  return LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml",
                  {"simulation.duration=0.01"});
}

TEST(RunRequest, RecordsOnlyTheRequestedChannelsWithTheDefaultRunsValues) {
  const Case c = ShortPaperCase();
  Simulation full_simulation(c);
  const SimulationResult full = full_simulation.Run();
  OutputRequest request;
  request.channels = {"contact_force",
                      "mass_accel:wheelset",
                      "rail_accel:node=71",
                      "ballast_displacement:sleeper=8:layer=2",
                      "rail_accel:node=41:lowpass_hz=5000",
                      "penetration_accel"};
  Simulation simulation(c);
  const SimulationResult part = simulation.Run(request);
  ASSERT_EQ(part.layout.channels().size(), request.channels.size());
  EXPECT_EQ(part.groups.size(), 4u);  // contact, vehicle, rail, track: in order of first channel
  EXPECT_EQ(part.groups[0].file, "contact.csv");
  EXPECT_TRUE(part.load_values.empty());  // no q(x) snapshots asked for
  EXPECT_EQ(part.time, full.time);
  for (const std::string& id : request.channels) {
    SCOPED_TRACE(id);
    // The same arithmetic on the same states: equal to the last bit.
    EXPECT_EQ(part.Find(id).values, full.Find(id).values);
    EXPECT_EQ(part.Find(id).name, full.Find(id).name);
  }
  EXPECT_THROW(part.Find("rail_accel:node=31"), InputError);
  // The summary does not depend on the channels.
  EXPECT_EQ(part.summary.peak_force, full.summary.peak_force);
  EXPECT_EQ(part.summary.peak_time, full.summary.peak_time);
  ASSERT_EQ(part.summary.accelerations.size(), full.summary.accelerations.size());
  for (size_t i = 0; i < full.summary.accelerations.size(); ++i)
    EXPECT_EQ(part.summary.accelerations[i].max_abs_accel,
              full.summary.accelerations[i].max_abs_accel);
  EXPECT_EQ(part.step_force, full.step_force);
}

TEST(RunRequest, StrideKeepsEveryNthRow) {
  const Case c = ShortPaperCase();
  OutputRequest request;
  request.channels = {"rail_displacement:node=51", "sleeper_displacement:sleeper=6",
                      "contact_length"};
  Simulation simulation(c);
  const SimulationResult every1 = simulation.Run(request);
  request.every = 7;
  const SimulationResult every7 = simulation.Run(request);
  ASSERT_EQ(every7.time.size(), (every1.time.size() - 1) / 7 + 1);
  for (const std::string& id : request.channels)
    for (size_t row = 0; row < every7.time.size(); ++row)
      ASSERT_EQ(every7.Find(id).values[row], every1.Find(id).values[7 * row]) << id << " " << row;
}

TEST(RunRequest, BadRequestsAreInputErrors) {
  Simulation simulation(ShortPaperCase());
  OutputRequest request;
  request.channels = {"rail_accel:node=400"};
  EXPECT_THROW(simulation.Run(request), InputError);
  request.channels = {"contact_force"};
  request.every = 0;
  EXPECT_THROW(simulation.Run(request), InputError);
}

}  // namespace
}  // namespace wt
