// The output layout: channel ids, their canonical spelling, units, files and CSV labels, the
// lookup and its errors, and the default request of a case (what the run folder holds).
#include "model/output_layout.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/errors.h"
#include "model/case_io.h"
#include "model/output_test_support.h"

namespace wt {
namespace {

using test_support::PaperDimensions;

// The one-line error naming the id, with `reason_part` in it.
void ExpectChannelError(const std::string& id, const std::string& reason_part) {
  test_support::ExpectChannelError(id, PaperDimensions(), reason_part);
}

TEST(OutputLayout, ChannelsHaveTheirUnitFileAndRunFolderLabel) {
  struct Expected {
    const char* id;
    ChannelQuantity quantity;
    const char *unit, *file, *label;
  };
  const Expected expected[] = {
      {"rail_displacement:node=71", ChannelQuantity::kRailDisplacement, "m", "rail.csv",
       "node71_displacement"},
      {"rail_velocity:x=3.8", ChannelQuantity::kRailVelocity, "m/s", "rail.csv", "x3.8m_velocity"},
      {"rail_accel:node=41:lowpass_hz=5000", ChannelQuantity::kRailAccel, "m/s^2", "rail.csv",
       "node41_accel_lp5000Hz"},
      {"sleeper_displacement:sleeper=8", ChannelQuantity::kSleeperDisplacement, "m", "track.csv",
       "sleeper8_displacement"},
      {"ballast_displacement:sleeper=8:layer=2", ChannelQuantity::kBallastDisplacement, "m",
       "track.csv", "sleeper8_ballast2_displacement"},
      {"wheel_position", ChannelQuantity::kWheelPosition, "m", "vehicle.csv", "wheel_position"},
      {"mass_accel:wheelset", ChannelQuantity::kMassAccel, "m/s^2", "vehicle.csv",
       "wheelset_accel"},
      {"penetration_accel", ChannelQuantity::kPenetrationAccel, "m/s^2", "contact.csv",
       "penetration_accel"},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.id);
    const ChannelInfo c = ResolveChannel(e.id, PaperDimensions());
    EXPECT_EQ(c.id, e.id);  // already canonical
    EXPECT_EQ(c.quantity, e.quantity);
    EXPECT_EQ(c.unit, e.unit);
    EXPECT_EQ(c.file, e.file);
    EXPECT_EQ(c.label, e.label);
  }
  EXPECT_EQ(ResolveChannel("mass_accel:wheelset", PaperDimensions()).mass_index, 1);
}

TEST(OutputLayout, IdsAreCanonicalAndPositionsReadBackExactly) {
  // x=3.80 and x=3.8 are one channel; 0.1 + 0.2 keeps all its digits in the id, so the id
  // names exactly the double it was made from.
  EXPECT_EQ(ParseChannelId("rail_accel:x=3.80").id, "rail_accel:x=3.8");
  const double x = 0.1 + 0.2;
  const std::string id = RailChannelId(ChannelQuantity::kRailAccel, 0, x);
  EXPECT_EQ(id, "rail_accel:x=0.30000000000000004");
  EXPECT_EQ(ParseChannelId(id).position, x);
  EXPECT_EQ(ParseChannelId(id).label, "x0.3m_accel");  // labels keep the run folder's 6 digits
}

TEST(OutputLayout, BadIdsAreOneLineErrorsNamingTheId) {
  ExpectChannelError("rail_jerk:node=3", "unknown channel 'rail_jerk'");
  ExpectChannelError("rail_accel:node=302", "node 302 does not exist (the rail has 301 nodes)");
  ExpectChannelError("rail_accel:node=x", "cannot read 'node=x'");
  ExpectChannelError("rail_accel", "needs one of node=N and x=METRES");
  ExpectChannelError("rail_accel:x=20", "outside the rail");
  ExpectChannelError("rail_displacement:node=3:lowpass_hz=100", "unexpected 'lowpass_hz=100'");
  ExpectChannelError("sleeper_displacement:sleeper=32", "sleeper 32 does not exist");
  ExpectChannelError("ballast_displacement:sleeper=3:layer=4", "layer 4 does not exist");
  ExpectChannelError("mass_accel:wheel_set", "no vehicle mass named 'wheel_set'");
  ExpectChannelError("contact_force:node=3", "takes no location");
}

TEST(OutputLayout, GroupsByFileInOrderOfFirstChannel) {
  const std::vector<std::string> ids = {"contact_force", "rail_accel:node=71", "penetration",
                                        "rail_accel:node=31"};
  const OutputLayout layout(ids, PaperDimensions());
  EXPECT_EQ(layout.files(), (std::vector<std::string>{"contact.csv", "rail.csv"}));
  const ChannelInfo& node31 = layout.Find("rail_accel:node=31");
  EXPECT_EQ(node31.group, 1);
  EXPECT_EQ(node31.column, 1);
  EXPECT_EQ(layout.Find("penetration").column, 1);
  EXPECT_EQ(&layout.Find("rail_accel:node=71"), layout.TryFind("rail_accel:node=71"));
  try {
    layout.Find("rail_velocity:node=71");
    ADD_FAILURE() << "found a channel the layout does not have";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "rail_velocity:node=71");
  }
  // An id given twice (output.rail_nodes = [71, 71]) gets two columns; Find finds the first.
  const std::vector<std::string> twice = {"contact_force", "contact_force"};
  const OutputLayout repeated(twice, PaperDimensions());
  ASSERT_EQ(repeated.channels().size(), 2u);
  EXPECT_EQ(repeated.channels()[1].column, 1);
  EXPECT_EQ(repeated.Find("contact_force").column, 0);
}

// Sleeper 0 is no sleeper: refused like a node beyond the rail (it once read before the
// support DOFs).
TEST(OutputLayout, SleeperZeroAndLayerZeroDoNotExist) {
  for (const char* id : {"sleeper_displacement:sleeper=0", "ballast_displacement:sleeper=0:layer=1",
                         "ballast_displacement:sleeper=3:layer=0"}) {
    try {
      ResolveChannel(id, PaperDimensions());
      ADD_FAILURE() << id << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
  }
}

TEST(OutputLayout, CaseRequestIsWhatTheRunFolderHolds) {
  Case c =
      LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml",
               {"output.rail_nodes=[31,41]", "output.rail_positions=[3.8]", "output.sleepers=[4]"});
  const OutputRequest request = CaseOutputRequest(c, PaperDimensions());
  EXPECT_EQ(request.every, c.output.every);
  EXPECT_EQ(request.load_distribution_every, c.output.load_distribution_every);
  const OutputLayout layout(request.channels, PaperDimensions(), request.files);
  ASSERT_EQ(layout.files(),
            (std::vector<std::string>{"rail.csv", "track.csv", "vehicle.csv", "contact.csv"}));
  // The column labels of each file, as the run folders have always had them.
  std::vector<std::vector<std::string>> labels(layout.files().size());
  for (const ChannelInfo& ch : layout.channels()) labels[ch.group].push_back(ch.label);
  EXPECT_EQ(
      labels[0],
      (std::vector<std::string>{
          "node31_displacement", "node31_velocity", "node31_accel", "node41_displacement",
          "node41_velocity", "node41_accel", "x3.8m_displacement", "x3.8m_velocity", "x3.8m_accel",
          "node31_accel_lp5000Hz", "node41_accel_lp5000Hz", "x3.8m_accel_lp5000Hz"}));
  EXPECT_EQ(labels[1], (std::vector<std::string>{
                           "sleeper4_displacement", "sleeper4_ballast1_displacement",
                           "sleeper4_ballast2_displacement", "sleeper4_ballast3_displacement"}));
  EXPECT_EQ(labels[2], (std::vector<std::string>{
                           "wheel_position", "contact_mass_displacement", "contact_mass_accel",
                           "wheelset_displacement", "wheelset_accel", "bogie_displacement",
                           "bogie_accel", "car_body_displacement", "car_body_accel"}));
  EXPECT_EQ(labels[3],
            (std::vector<std::string>{"contact_force", "penetration", "penetration_rate",
                                      "penetration_accel", "contact_length", "contact_position"}));
  // No sleepers: no track.csv; a run too short for the filter: no low-passed channels.
  c.output.sleepers.clear();
  c.simulation.duration = 15 * c.simulation.time_step;  // 16 output rows
  const OutputRequest short_request = CaseOutputRequest(c, PaperDimensions());
  const OutputLayout short_layout(short_request.channels, PaperDimensions(), short_request.files);
  EXPECT_EQ(short_layout.files(),
            (std::vector<std::string>{"rail.csv", "vehicle.csv", "contact.csv"}));
  for (const ChannelInfo& ch : short_layout.channels()) EXPECT_EQ(ch.lowpass_hz, 0.0) << ch.id;
}

TEST(OutputRequest, IsValidChecksTheStride) {
  OutputRequest request;
  std::string error;
  EXPECT_TRUE(request.IsValid(&error));
  request.every = 0;
  EXPECT_FALSE(request.IsValid(&error));
  EXPECT_NE(error.find("every"), std::string::npos);
}

}  // namespace
}  // namespace wt
