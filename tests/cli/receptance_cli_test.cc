// wheeltrack receptance end to end on the paper track: the files and their columns, the values
// against the library, the decay rate, bad input (one line, exit 2, no folder) and Ctrl-C.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <charconv>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"
#include "frequency/frequency_response.h"
#include "io/run_folder.h"
#include "model/case_io.h"

namespace wt::cli_test {
namespace {

double Number(const std::string& text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_TRUE(ec == std::errc() && end == text.data() + text.size()) << "'" << text << "'";
  return value;
}

RunResult Receptance(const fs::path& dir, std::vector<std::string> extra) {
  std::vector<std::string> args = {"receptance", kPaperCase.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return RunWheeltrack(args, dir, "-s KILL 60");
}

TEST(CliReceptance, WritesTheFrfTheLibraryComputes) {
  ScratchDir scratch("receptance");
  const fs::path run = scratch.path() / "rec";
  const RunResult result = Receptance(
      scratch.path(), {"--excite", "rail:node=156", "--respond", "rail:node=156", "--respond",
                       "sleeper:16", "--from", "10", "--to", "5000", "--points", "50", "--quantity",
                       "mobility", "--out", run.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(scratch.Entries(), (std::set<std::string>{"rec"}));
  const std::vector<std::string> lines = Lines(ReadFile(run / "receptance.csv"));
  ASSERT_EQ(lines.size(), 51u);
  const std::vector<std::string> header = SplitCsvLine(lines[0]);
  const std::vector<std::string> expected = {"frequency [Hz]",
                                             "rail:node=156.real [m/s/N]",
                                             "rail:node=156.imag [m/s/N]",
                                             "rail:node=156.magnitude [m/s/N]",
                                             "rail:node=156.phase [deg]",
                                             "sleeper:16.real [m/s/N]",
                                             "sleeper:16.imag [m/s/N]",
                                             "sleeper:16.magnitude [m/s/N]",
                                             "sleeper:16.phase [deg]"};
  EXPECT_EQ(header, expected);

  // Every row against the library's solve at the frequency read back (shortest round-trip
  // text: equal to the last bit but for the solver's own round-off between two calls).
  constexpr double kRelativeTolerance = 1e-12;
  const Case c = LoadCase(kPaperCase.string());
  const TrackFrequencyResponse response(c.rail, c.track);
  std::vector<double> f;
  for (size_t i = 1; i < lines.size(); ++i) f.push_back(Number(SplitCsvLine(lines[i])[0]));
  EXPECT_EQ(f.front(), 10.0);
  EXPECT_EQ(f.back(), 5000.0);
  const Eigen::MatrixXcd h =
      response.Receptance(ParseTrackPoint("rail:node=156"),
                          {ParseTrackPoint("rail:node=156"), ParseTrackPoint("sleeper:16")}, f);
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> row = SplitCsvLine(lines[i]);
    ASSERT_EQ(row.size(), header.size());
    for (int r = 0; r < 2; ++r) {
      const std::complex<double> v =
          FromReceptance(h(static_cast<Eigen::Index>(i - 1), r), f[i - 1], FrfQuantity::kMobility);
      const double scale = std::abs(v);
      EXPECT_NEAR(Number(row[1 + 4 * r]), v.real(), kRelativeTolerance * scale);
      EXPECT_NEAR(Number(row[2 + 4 * r]), v.imag(), kRelativeTolerance * scale);
      EXPECT_NEAR(Number(row[3 + 4 * r]), scale, kRelativeTolerance * scale);
      EXPECT_NEAR(Number(row[4 + 4 * r]), std::arg(v) * 180.0 / M_PI, 1e-9);
    }
  }

  const Json summary = Json::Parse(ReadFile(run / "summary.json"));
  EXPECT_EQ(summary["kind"].string, "receptance");
  EXPECT_EQ(summary["excitation"].string, "rail:node=156");
  EXPECT_EQ(summary["quantity"].string, "mobility");
  EXPECT_EQ(summary["units"].string, "m/s/N");
  ASSERT_EQ(summary["responses"].array.size(), 2u);
  EXPECT_EQ(summary["responses"].array[1].string, "sleeper:16");
  const Json& peaks = summary["peaks"];
  for (const char* key : {"full_track", "pad_rail"}) {
    EXPECT_GT(peaks[key]["frequency_hz"].number, 0.0) << key;
    EXPECT_GT(peaks[key]["magnitude_m_per_n"].number, 0.0) << key;
  }
  EXPECT_EQ(peaks["pinned_pinned"]["kind"].string, "peak");
  EXPECT_EQ(peaks["pinned_pinned"]["position"].string, "mid_span");
  EXPECT_NEAR(peaks["pinned_pinned"]["closed_form_hz"].number, 1781.1, 0.1);
  EXPECT_DOUBLE_EQ(summary["static_flexibility_m_per_n"].number,
                   response.StaticFlexibility(ParseTrackPoint("rail:node=156"),
                                              {ParseTrackPoint("rail:node=156")})(0));
  EXPECT_GT(summary["timing"]["solve_s"].number, 0.0);
  EXPECT_FALSE(fs::exists(run / "decay_rate.csv"));
  const std::optional<RunMarker> marker = ReadRunMarker(run);
  ASSERT_TRUE(marker.has_value());
  EXPECT_EQ(marker->command, "receptance");
}

TEST(CliReceptance, DecayRateDropsTheStandardPositionsBeyondTheRail) {
  ScratchDir scratch("receptance-tdr");
  const fs::path run = scratch.path() / "tdr";
  const RunResult result = Receptance(
      scratch.path(),
      {"--excite", "rail:node=156", "--points", "20", "--decay-rate", "--out", run.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Node 156 is at 8.424 m: 7.881 m (14.5 spans) of rail beyond it hold the positions up to
  // 12 spans, 13 of the 22; 9 dropped.
  EXPECT_NE(result.out.find("13 default positions fit on the rail, 9 beyond its end dropped"),
            std::string::npos)
      << result.out;
  const std::vector<std::string> lines = Lines(ReadFile(run / "decay_rate.csv"));
  ASSERT_EQ(lines.size(), 1u + 18);  // 100 .. 5000 Hz
  EXPECT_EQ(lines[0], "band_centre [Hz],band_lower [Hz],band_upper [Hz],decay_rate [dB/m]");
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> row = SplitCsvLine(lines[i]);
    ASSERT_EQ(row.size(), 4u);
    EXPECT_LT(Number(row[1]), Number(row[0]));
    EXPECT_GT(Number(row[2]), Number(row[0]));
    EXPECT_GT(Number(row[3]), 0.0);
  }
  const Json summary = Json::Parse(ReadFile(run / "summary.json"));
  EXPECT_EQ(summary["decay_rate"]["positions_m"].array.size(), 13u);
  EXPECT_EQ(summary["decay_rate"]["standard_positions_dropped"].number, 9);
}

struct BadCase {
  const char* label;
  std::vector<std::string> args;
  std::vector<std::string> named;  // what the one-line error must name
};

// Each bad input: one line naming it, exit 2, the --out parent left as it was.
void ExpectEachRefused(const std::vector<BadCase>& cases) {
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.label);
    ScratchDir scratch(std::string("receptance-bad-") + bad.label);
    const std::set<std::string> before = scratch.Entries();
    std::vector<std::string> args = bad.args;
    args.push_back("--out");
    args.push_back((scratch.path() / "out").string());
    ExpectCleanInputError(Receptance(scratch.path(), args), bad.named, scratch, before);
  }
}

TEST(CliReceptance, BadRangesAndPointsAreOneLineExit2AndNoFolder) {
  ExpectEachRefused({
      {"from-above-to", {"--excite", "rail:node=156", "--from", "500", "--to", "100"}, {"--to"}},
      {"from-equals-to", {"--excite", "rail:node=156", "--from", "100", "--to", "100"}, {"--to"}},
      {"negative-from", {"--excite", "rail:node=156", "--from", "-5"}, {"--from"}},
      {"node-off-track", {"--excite", "rail:node=400"}, {"rail:node=400", "1..301"}},
      {"x-off-rail", {"--excite", "rail:node=156", "--respond", "rail:x=20"}, {"rail:x=20"}},
      {"sleeper-off-track",
       {"--excite", "rail:node=156", "--respond", "sleeper:32"},
       {"sleeper:32"}},
      {"unknown-syntax", {"--excite", "rail:nod=156"}, {"--excite", "rail:nod=156"}},
  });
}

TEST(CliReceptance, BadDecayRateInputIsOneLineExit2AndNoFolder) {
  ExpectEachRefused({
      {"decay-on-sleeper", {"--excite", "sleeper:16", "--decay-rate"}, {"sleeper:16", "rail"}},
      {"positions-without-decay-rate",
       {"--excite", "rail:node=156", "--decay-positions", "0", "--decay-positions", "1"},
       {"--decay-positions", "--decay-rate"}},
      {"decay-bands-outside",
       {"--excite", "rail:node=156", "--decay-rate", "--to", "80"},
       {"--decay-rate", "100 .. 5000 Hz"}},
      {"decay-position-off-rail",
       {"--excite", "rail:node=156", "--decay-rate", "--decay-positions", "0", "--decay-positions",
        "9"},
       {"--decay-positions", "leaves the rail"}},
  });
}

// 200000 frequencies take ~10 s; SIGINT after 1 s (the handler is installed long before,
// also under ASan): exit 130 and no folder.
TEST(CliReceptance, InterruptEndsWith130AndNoFolder) {
  ScratchDir scratch("receptance-interrupt");
  const std::string command =
      "cd " + ShellQuote(scratch.path().string()) + " && timeout --preserve-status -s INT 1 " +
      ShellQuote(kBinary.string()) + " receptance " + ShellQuote(kPaperCase.string()) +
      " --excite rail:node=156 --points 200000 --out run >out.txt 2>err.txt";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << ReadFile(scratch.path() / "err.txt");
  for (const std::string& name : scratch.Entries())
    EXPECT_TRUE(name == "out.txt" || name == "err.txt") << name;
}

}  // namespace
}  // namespace wt::cli_test

namespace wt::cli_test {
namespace {

// A hanging sleeper (a 1 mm void under sleeper 8, open at rest without self-weight): the
// receptance is the linear track's without that spring, and the command says so.
TEST(CliReceptance, AHangingSleeperIsTheTrackWithoutItsSpringAndTheNoteSaysSo) {
  ScratchDir scratch("receptance_hanging");
  const std::string paper = ReadFile(kPaperCase);
  WriteFile(scratch.path() / "hanging.toml", paper +
                                                 "\n[[track.sleeper_override]]\nsleepers = [8]\n"
                                                 "ballast_gap = [1e-3, 0.0, 0.0, 0.0]\n");
  WriteFile(scratch.path() / "removed.toml", paper +
                                                 "\n[[track.sleeper_override]]\nsleepers = [8]\n"
                                                 "ballast_stiffness = [0.0, 170e6, 160e6, 150e6]\n"
                                                 "ballast_damping = [0.0, 70e3, 60e3, 50e3]\n");
  auto run = [&](const std::string& name) {
    return RunWheeltrack(
        {"receptance", (scratch.path() / (name + ".toml")).string(), "--excite", "rail:node=71",
         "--respond", "sleeper:8", "--points", "40", "--out", (scratch.path() / name).string()},
        scratch.path(), "-s KILL 60");
  };
  const RunResult hanging = run("hanging"), removed = run("removed");
  ASSERT_EQ(hanging.exit_code, 0) << hanging.err;
  ASSERT_EQ(removed.exit_code, 0) << removed.err;
  EXPECT_NE(hanging.err.find("note: the track's nonlinear supports (1 element)"), std::string::npos)
      << hanging.err;
  EXPECT_NE(hanging.err.find("1 open (sleeper 8 ballast1)"), std::string::npos) << hanging.err;
  EXPECT_EQ(removed.err.find("note:"), std::string::npos) << removed.err;
  // The same matrices, so the same text to the last digit.
  EXPECT_EQ(ReadFile(scratch.path() / "hanging/receptance.csv"),
            ReadFile(scratch.path() / "removed/receptance.csv"));
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(scratch.path() / "hanging/summary.json"));
  EXPECT_EQ(summary["nonlinear_supports_at_rest"]["open"][0], "sleeper 8 ballast1");
}

}  // namespace
}  // namespace wt::cli_test
