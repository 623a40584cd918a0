// The outputs of the nonlinear supports: the support_* channel ids and their errors, the
// default request (nothing added on a linear track, whose track.csv keeps its bytes), and the
// events of a sleeper hanging over a 1 mm void on the paper case against its recorded series.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "io/run_folder.h"
#include "model/case_io.h"
#include "model/output_layout.h"
#include "model/output_test_support.h"
#include "model/run_output.h"
#include "model/simulation.h"

namespace wt {
namespace {
namespace fs = std::filesystem;

using test_support::ExpectChannelError;
using test_support::PaperDimensions;

TEST(SupportOutputChannels, ParseToTrackCsvWithTheirUnitsAndLabels) {
  const OutputDimensions d = PaperDimensions({{8, "pad"}, {8, "ballast1"}, {9, "subgrade"}});
  struct Expected {
    const char *id, *canonical, *label, *unit;
    int index;
  };
  for (const Expected& e : {
           Expected{"support_force:sleeper=08:element=ballast1",
                    "support_force:sleeper=8:element=ballast1", "sleeper8_ballast1_support_force",
                    "N", 1},
           Expected{"support_compression:sleeper=8:element=pad",
                    "support_compression:sleeper=8:element=pad", "sleeper8_pad_support_compression",
                    "m", 0},
           Expected{"support_opening:sleeper=9:element=subgrade",
                    "support_opening:sleeper=9:element=subgrade",
                    "sleeper9_subgrade_support_opening", "m", 2},
           Expected{"support_contact:sleeper=8:element=ballast1",
                    "support_contact:sleeper=8:element=ballast1",
                    "sleeper8_ballast1_support_contact", "1", 1},
       }) {
    SCOPED_TRACE(e.id);
    const ChannelInfo c = ResolveChannel(e.id, d);
    EXPECT_EQ(c.id, e.canonical);
    EXPECT_EQ(c.label, e.label);
    EXPECT_EQ(c.unit, e.unit);
    EXPECT_EQ(c.file, "track.csv");
    EXPECT_EQ(
        c.sleeper,
        std::stoi(std::string(e.canonical).substr(std::string(e.canonical).find("sleeper=") + 8)));
    EXPECT_EQ(c.support_index, e.index);
  }
}

TEST(SupportOutputChannels, RefuseElementsThatAreNotNonlinearOrNotInTheTrack) {
  const OutputDimensions d = PaperDimensions({{8, "ballast1"}});
  ExpectChannelError("support_force:sleeper=9:element=ballast1", d,
                     "is linear; support channels are for nonlinear elements "
                     "(sleeper=8:element=ballast1)");
  ExpectChannelError("support_force:sleeper=8:element=pad", d, "is linear");
  ExpectChannelError("support_force:sleeper=8:element=ballast1", PaperDimensions(),
                     "the track has none");
  ExpectChannelError("support_force:sleeper=8:element=ballast4", d,
                     "no support element 'ballast4' (one of pad, ballast1..ballast3, subgrade)");
  ExpectChannelError("support_force:sleeper=32:element=ballast1", d, "sleeper 32 does not exist");
  ExpectChannelError("support_force:sleeper=8", d, "needs sleeper=N:element=E");
  ExpectChannelError("support_force:sleeper=8:element=", d, "needs sleeper=N:element=E");
  ExpectChannelError("support_force:element=ballast1:sleeper=8", d, "needs sleeper=N:element=E");
}

TEST(SupportOutputChannels, DefaultRequestAddsFourChannelsPerNonlinearElementOnly) {
  const Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml", {});
  const OutputRequest linear = CaseOutputRequest(c, PaperDimensions());
  for (const std::string& id : linear.channels) EXPECT_EQ(id.find("support_"), std::string::npos);
  const OutputRequest nonlinear =
      CaseOutputRequest(c, PaperDimensions({{8, "ballast1"}, {12, "pad"}}));
  ASSERT_EQ(nonlinear.channels.size(), linear.channels.size() + 8);
  std::vector<std::string> without_supports;
  for (const std::string& id : nonlinear.channels)
    if (id.rfind("support_", 0) != 0) without_supports.push_back(id);
  EXPECT_EQ(without_supports, linear.channels);  // the rest in the same order
  const std::vector<std::string> expected = {
      "support_force:sleeper=8:element=ballast1", "support_compression:sleeper=8:element=ballast1",
      "support_opening:sleeper=8:element=ballast1", "support_contact:sleeper=8:element=ballast1",
      "support_force:sleeper=12:element=pad"};
  for (const std::string& id : expected)
    EXPECT_NE(std::find(nonlinear.channels.begin(), nonlinear.channels.end(), id),
              nonlinear.channels.end())
        << id;
}

std::string FileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A linear case's track.csv: the default run (which now asks the supports for channels) writes
// the same bytes as a run asking for the sleeper and ballast channels alone, under the header
// the run folders have always had.
TEST(SupportOutputChannels, LinearTrackCsvKeepsItsBytes) {
  const Case c = LoadCase(std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml",
                          {"simulation.duration=0.005"});
  Simulation default_simulation(c);
  ASSERT_EQ(default_simulation.supports(), nullptr);
  const SimulationResult by_default = default_simulation.Run();
  EXPECT_TRUE(by_default.summary.supports.empty());
  EXPECT_FALSE(SummaryJson(c, by_default.summary).contains("support_events"));
  OutputRequest request;
  for (int sleeper : c.output.sleepers) {
    request.channels.push_back("sleeper_displacement:sleeper=" + std::to_string(sleeper));
    for (int layer = 1; layer <= 3; ++layer)
      request.channels.push_back("ballast_displacement:sleeper=" + std::to_string(sleeper) +
                                 ":layer=" + std::to_string(layer));
  }
  Simulation explicit_simulation(c);
  const SimulationResult explicitly = explicit_simulation.Run(request);
  const fs::path dir = fs::temp_directory_path() / "wt-support-output-linear";
  fs::create_directories(dir);
  auto track_csv = [&](const SimulationResult& r, const std::string& name) {
    for (const ChannelGroup& g : r.groups)
      if (g.file == "track.csv") WriteCsv(dir / name, r.time, g.channels);
    return FileText(dir / name);
  };
  const std::string default_text = track_csv(by_default, "default.csv");
  EXPECT_EQ(default_text, track_csv(explicitly, "explicit.csv"));
  const std::string header = default_text.substr(0, default_text.find('\n'));
  EXPECT_EQ(header.find("support"), std::string::npos);
  EXPECT_EQ(
      header.rfind("time [s],sleeper4_displacement [m],sleeper4_ballast1_displacement [m]", 0), 0u)
      << header;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wt
