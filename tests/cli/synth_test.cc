// `wheeltrack synth` through the real binary: every option is checked before any simulation
// (exit 2, one line naming the option, nothing written, at once), a large negative offset costs
// no empty loop, and the readers of case and spec files refuse FIFOs and devices up front.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

const fs::path kSynthTwinCase = kSourceDir / "data/cases/twin-short.toml";  // 0.035 s, dt 1e-5 s

struct BadSynth {
  std::string name;
  std::vector<std::string> args;  // after the case and before --out
  std::string first_line_start;   // "wheeltrack: error: " + this starts stderr
  std::string reason;             // a part of the line
};

void PrintTo(const BadSynth& bad, std::ostream* out) { *out << bad.name; }

const std::string kChannel = "s8=rail_accel:node=71";

std::vector<BadSynth> BadSynths() {
  auto with_channel = [](std::vector<std::string> args) {
    args.insert(args.begin(), {"--channel", kChannel});
    return args;
  };
  return {
      // --offset: once NaN grew the trace to gigabytes and -1e6 busy-looped for a minute.
      {"offset_nan", with_channel({"--rate", "25600", "--offset", "nan"}),
       "--offset: nan: ", "must be a finite number"},
      {"offset_inf", with_channel({"--rate", "25600", "--offset", "inf"}),
       "--offset: inf: ", "must be a finite number"},
      {"offset_minus_1e6", with_channel({"--rate", "25600", "--offset", "-1e6"}),
       "--offset: -1e+06: ", "more than the limit 3600 s"},
      // The CSV keeps 9 significant digits: at 25.6 kHz the times must stay below 78.125 s.
      {"offset_beyond_time_resolution", with_channel({"--rate", "25600", "--offset", "-100"}),
       "--offset: -100: ",
       "the trace's times would reach 100.035 s, where the CSV's 9 significant digits no longer "
       "resolve 1/100 of the 3.90625e-05 s sample period (at most 78.125 s at 25600 Hz)"},
      {"offset_past_the_window", with_channel({"--rate", "25600", "--offset", "0.035"}),
       "--offset: 0.035: ", "leaves no sample in the simulated window [0, 0.035 s]"},
      // --rate
      {"rate_zero", with_channel({"--rate", "0"}), "--rate: 0: ", "must be > 0"},
      {"rate_negative", with_channel({"--rate", "-100"}), "--rate: -100: ", "must be > 0"},
      {"rate_nan", with_channel({"--rate", "nan"}), "--rate: nan: ", "must be > 0"},
      {"rate_inf", with_channel({"--rate", "inf"}), "--rate: inf: ", "must be > 0"},
      {"rate_above_nyquist", with_channel({"--rate", "60000"}),
       "--rate: 60000: ", "below the model's Nyquist frequency 50000 Hz"},
      {"rate_tiny", with_channel({"--rate", "1e-300"}), "--rate: 1e-300: ", "fewer than 2 samples"},
      // --noise, --noise-fraction
      {"noise_nan", with_channel({"--rate", "25600", "--noise", "nan"}),
       "--noise: nan: ", "must be a finite number >= 0"},
      {"noise_negative", with_channel({"--rate", "25600", "--noise", "-1"}),
       "--noise: -1: ", "must be a finite number >= 0"},
      {"noise_fraction_inf", with_channel({"--rate", "25600", "--noise-fraction", "inf"}),
       "--noise-fraction: inf: ", "must be a finite number >= 0"},
      // --channel NAME: the CSV header `calibrate` reads back.
      {"name_with_comma",
       {"--channel", "a,b=rail_accel:node=71", "--rate", "25600"},
       "--channel: a,b=rail_accel:node=71: ",
       "contains ','"},
      {"name_with_unit",
       {"--channel", "s8 [g]=rail_accel:node=71", "--rate", "25600"},
       "--channel: s8 [g]=rail_accel:node=71: ",
       "contains '['"},
      {"name_with_quote",
       {"--channel", "\"s8\"=rail_accel:node=71", "--rate", "25600"},
       "--channel: \"s8\"=rail_accel:node=71: ",
       "contains '\"'"},
      {"name_with_tab",
       {"--channel", "s\t8=rail_accel:node=71", "--rate", "25600"},
       "--channel: s\\x098=rail_accel:node=71: ",
       "the name 's\\x098' contains a control character"},
      {"name_with_newline",  // the message stays one line
       {"--channel", "s\n8=rail_accel:node=71", "--rate", "25600"},
       "--channel: s\\x0a8=rail_accel:node=71: ",
       "contains a control character"},
      {"name_time",
       {"--channel", "time=rail_accel:node=71", "--rate", "25600"},
       "--channel: time=rail_accel:node=71: ",
       "is the time column's"},
      {"name_twice",
       {"--channel", kChannel, "--channel", "s8=rail_accel:node=61", "--rate", "25600"},
       "--channel: s8=rail_accel:node=61: ",
       "the name 's8' is given twice"},
      {"name_empty",
       {"--channel", "=rail_accel:node=71", "--rate", "25600"},
       "--channel: =rail_accel:node=71: ",
       "expected NAME=OUTPUT[:LOCATION]"},
      // --channel locations, against the track (once node=1e12 blamed output.rail_positions).
      {"node_beyond_rail",
       {"--channel", "s8=rail_accel:node=100000", "--rate", "25600"},
       "--channel: s8=rail_accel:node=100000: ",
       "node 100000 does not exist (the rail has 301"},
      {"node_1e12",
       {"--channel", "s8=rail_accel:node=1e12", "--rate", "25600"},
       "--channel: s8=rail_accel:node=1e12: ",
       "cannot read 'node=1e12'"},
      {"position_beyond_rail",
       {"--channel", "s8=rail_accel:x=1000", "--rate", "25600"},
       "--channel: s8=rail_accel:x=1000: ",
       "outside the rail (0 to 16.305 m)"},
      {"sleeper_missing",
       {"--channel", "d=sleeper_displacement:sleeper=99", "--rate", "25600"},
       "--channel: d=sleeper_displacement:sleeper=99: ",
       "sleeper 99 does not exist"},
      {"unknown_mass",
       {"--channel", "m=mass_accel:tender", "--rate", "25600"},
       "--channel: m=mass_accel:tender: ",
       "no vehicle mass named 'tender'"},
      {"unknown_output",
       {"--channel", "s8=rail_jerk:node=71", "--rate", "25600"},
       "--channel: s8=rail_jerk:node=71: ",
       "unknown channel 'rail_jerk'"},
  };
}

class CliSynthBadOptionTest : public ::testing::TestWithParam<BadSynth> {};

// Each bad option: exit 2 within seconds (no simulation: twin-short takes longer), one line
// that names the option and its value first, nothing on stdout, no CSV and nothing else
// written next to it.
TEST_P(CliSynthBadOptionTest, ExitsWith2NamingTheOptionBeforeAnySimulation) {
  const BadSynth& bad = GetParam();
  ScratchDir scratch("synth-bad-" + bad.name);
  WriteFile(scratch.path() / "notes.txt", "someone's notes\n");
  const std::set<std::string> before = scratch.Entries();
  std::vector<std::string> args = {"synth", kSynthTwinCase.string()};
  args.insert(args.end(), bad.args.begin(), bad.args.end());
  args.insert(args.end(), {"--out", (scratch.path() / "trace.csv").string()});

  const auto start = std::chrono::steady_clock::now();
  const RunResult result = RunWheeltrack(args, scratch.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  ExpectCleanInputError(result, {bad.reason}, scratch, before);
  EXPECT_EQ(result.err.rfind("wheeltrack: error: " + bad.first_line_start, 0), 0u) << result.err;
  EXPECT_LT(seconds, 5.0) << "checked before the simulation";
  EXPECT_EQ(ReadFile(scratch.path() / "notes.txt"), "someone's notes\n");
}

INSTANTIATE_TEST_SUITE_P(CliSynthBadOptions, CliSynthBadOptionTest,
                         ::testing::ValuesIn(BadSynths()),
                         [](const ::testing::TestParamInfo<BadSynth>& info) {
                           return info.param.name;
                         });

// A clock that started 60 s before the simulated window (--offset -60): the trace is the
// offset-0 trace with every time 60 s later, row for row (the values equal to 1e-6 relative:
// the model times t + offset round differently), and synth no longer loops over the 1.5
// million samples before the window.
TEST(CliSynth, ALargeNegativeOffsetShiftsTheTimesWithoutAnEmptyLoop) {
  ScratchDir scratch("synth-lead");
  auto synth = [&](const std::string& offset, const std::string& file) {
    return RunWheeltrack({"synth", kSynthTwinCase.string(), "--channel", kChannel, "--rate",
                          "25600", "--offset", offset, "--out", (scratch.path() / file).string()},
                         scratch.path());
  };
  const RunResult zero = synth("0", "zero.csv");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  const RunResult lead = synth("-60", "lead.csv");
  ASSERT_EQ(lead.exit_code, 0) << lead.err;
  const std::vector<std::string> a = Lines(ReadFile(scratch.path() / "zero.csv"));
  const std::vector<std::string> b = Lines(ReadFile(scratch.path() / "lead.csv"));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 3u);
  EXPECT_EQ(a[0], b[0]);
  double scale = 0;
  for (size_t i = 1; i < a.size(); ++i)
    scale = std::max(scale, std::abs(std::stod(SplitCsvLine(a[i])[1])));
  for (size_t i = 1; i < a.size(); ++i) {
    const std::vector<std::string> row0 = SplitCsvLine(a[i]), row1 = SplitCsvLine(b[i]);
    ASSERT_NEAR(std::stod(row1[0]) - std::stod(row0[0]), 60.0, 1e-7) << "row " << i;
    ASSERT_NEAR(std::stod(row1[1]), std::stod(row0[1]), 1e-6 * scale) << "row " << i;
  }
}

// --out naming a folder, even with --overwrite: refused before the simulation (it used to run,
// then say "cannot write the file: Success"), the folder and its contents untouched.
TEST(CliSynth, AFolderAsOutIsRefusedBeforeTheSimulationAndKept) {
  ScratchDir scratch("synth-out-folder");
  fs::create_directories(scratch.path() / "data");
  WriteFile(scratch.path() / "data" / "keep.txt", "mine\n");
  const RunResult r =
      RunWheeltrack({"synth", kSynthTwinCase.string(), "--channel", kChannel, "--rate", "25600",
                     "--out", (scratch.path() / "data").string(), "--overwrite"},
                    scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--out: is a folder; name the CSV file to write"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("synth: "), std::string::npos) << "it simulated first: " << r.err;
  EXPECT_EQ(ReadFile(scratch.path() / "data" / "keep.txt"), "mine\n");
}

// The binary, killed after 10 s if it blocks (RunWheeltrack waits up to 300 s by default).
RunResult RunBounded(const std::vector<std::string>& args, const fs::path& dir, double* seconds) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result = RunWheeltrack(args, dir, "-s KILL 10");
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// A FIFO as a case or spec file once blocked forever (and ignored SIGINT/SIGTERM), and
// `simulate /dev/zero` read 2 GB before refusing it: refused from stat() at once, exit 2.
TEST(CliInputFiles, AFifoOrADeviceAsCaseOrSpecIsRefusedAtOnce) {
  ScratchDir scratch("input-fifo");
  const fs::path fifo = scratch.path() / "case.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::set<std::string> before = scratch.Entries();
  const std::vector<std::vector<std::string>> runs = {
      {"simulate", fifo.string(), "--out", (scratch.path() / "run").string()},
      {"synth", fifo.string(), "--channel", kChannel, "--rate", "25600", "--out",
       (scratch.path() / "trace.csv").string()},
      {"calibrate", fifo.string(), "--out", (scratch.path() / "fit").string()},
      {"simulate", "/dev/zero", "--out", (scratch.path() / "run").string()}};
  for (const std::vector<std::string>& args : runs) {
    double seconds = 0;
    const RunResult result = RunBounded(args, scratch.path(), &seconds);
    const std::string file = args[1];
    ExpectCleanInputError(result, {file}, scratch, before);
    EXPECT_NE(result.err.find(file == "/dev/zero" ? "is a device, not a regular TOML file"
                                                  : "is a FIFO (named pipe), not a regular"),
              std::string::npos)
        << result.err;
    EXPECT_LT(seconds, 1.0) << args[0] << " " << file;
  }
}

}  // namespace
}  // namespace wt::cli_test
