// Bad input through the real binary: each case must exit with status 2, print exactly one
// line "wheeltrack: error: ..." naming the problem, print nothing on stdout, and leave the
// --out parent as it was (no run folder, no hidden .partial folder). Every case fails in
// validation, before a simulation starts, so the suite runs in a few seconds.
//
// The case files are data/bad/*.toml; a test checks that each of them is used here.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace wt::cli_test {
namespace {

struct BadInput {
  std::string name;
  // Arguments; "{bad}" is data/bad, "{paper}" the paper case, "{scratch}" the --out parent.
  // Unless they name --out, "--out {scratch}/run" is added.
  std::vector<std::string> args;
  // Substrings of the one error line.
  std::vector<std::string> expected;
};

// gtest names a failing case by this instead of a byte dump.
void PrintTo(const BadInput& bad, std::ostream* out) { *out << bad.name; }

// Arguments that simulate data/bad/`file`.
std::vector<std::string> Simulate(const std::string& file) { return {"simulate", "{bad}/" + file}; }

// The short paper case with extra arguments.
std::vector<std::string> Paper(std::vector<std::string> extra) {
  std::vector<std::string> args = {"simulate", "{paper}"};
  args.insert(args.end(), kShortRun.begin(), kShortRun.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::vector<std::string> Sweep(const std::string& range) {
  return {"sweep", "{paper}", "--set", "simulation.duration=0.01", "--range", range};
}

// Entries the fixture puts in the --out parent before each run; they must survive.
constexpr const char* kBlockingFile = "not-a-folder";
constexpr const char* kForeignFolder = "not-a-run";
constexpr const char* kForeignFile = "not-a-run/notes.txt";
constexpr const char* kForeignText = "someone's notes\n";

const std::vector<BadInput>& BadInputs() {
  static const std::vector<BadInput> cases = {
      // The file itself.
      {"empty_file", Simulate("empty.toml"), {"empty.toml", "the file is empty"}},
      {"comment_only_file",
       Simulate("comment_only.toml"),
       {"comment_only.toml", "format_version", "required key is missing"}},
      {"binary_file", Simulate("binary.toml"), {"binary.toml", "binary"}},
      {"truncated_file",
       Simulate("truncated.toml"),
       {"truncated.toml:6:", "TOML syntax error", "end-of-file"}},
      {"duplicate_key",
       Simulate("duplicate_key.toml"),
       {"duplicate_key.toml:6:", "TOML syntax error", "speed_kmh"}},
      {"missing_case_file",
       Simulate("does-not-exist.toml"),
       {"does-not-exist.toml", "cannot open the file"}},
      {"case_file_is_a_folder", {"simulate", "{bad}"}, {"is a folder, not a case file"}},
      // Keys and types.
      {"missing_format_version",
       Simulate("missing_format_version.toml"),
       {"missing_format_version.toml", "format_version", "required key is missing"}},
      {"wrong_format_version",
       Simulate("wrong_format_version.toml"),
       {"wrong_format_version.toml:2:", "format_version", "must be 1, got 2"}},
      {"unknown_key",
       Simulate("unknown_key.toml"),
       {"unknown_key.toml:5:", "rail.youngs_modulu", "unknown key",
        "did you mean 'rail.youngs_modulus'"}},
      {"key_in_wrong_section",
       Simulate("unknown_section.toml"),
       {"unknown_section.toml:5:", "track.speed_kmh", "did you mean 'vehicle.speed_kmh'"}},
      {"unknown_key_in_override",
       Simulate("override_unknown_key.toml"),
       {"override_unknown_key.toml:6:", "track.sleeper_override[0].pad_stifness",
        "did you mean 'pad_stiffness'"}},
      {"wrong_type",
       Simulate("wrong_type.toml"),
       {"wrong_type.toml:5:", "vehicle.speed_kmh", "expected a real number, got a string"}},
      {"number_for_list",
       Simulate("wrong_type_list.toml"),
       {"wrong_type_list.toml:5:", "vehicle.masses", "expected a list of numbers"}},
      {"bad_choice",
       Simulate("bad_choice.toml"),
       {"bad_choice.toml:5:", "contact.model", "'pointy' is not one of point, distributed"}},
      {"bad_case_name",
       Simulate("bad_case_name.toml"),
       {"bad_case_name.toml:3:", "name", "may only contain"}},
      // Values out of range.
      {"negative_mass",
       Simulate("negative_mass.toml"),
       {"negative_mass.toml:5:", "vehicle.masses[0]", "must be > 0, got -110"}},
      {"zero_sleeper_mass",
       Simulate("zero_sleeper_mass.toml"),
       {"zero_sleeper_mass.toml:5:", "track.support.sleeper_mass", "must be > 0, got 0"}},
      {"zero_stiffness",
       Simulate("zero_stiffness.toml"),
       {"zero_stiffness.toml:5:", "vehicle.stiffness[0]", "must be > 0, got 0"}},
      {"negative_pad_stiffness",
       Simulate("negative_pad_stiffness.toml"),
       {"negative_pad_stiffness.toml:5:", "track.support.pad_stiffness",
        "must be [0, 1e+12], got -1.4e+08"}},
      {"zero_time_step",
       Simulate("zero_time_step.toml"),
       {"zero_time_step.toml:5:", "simulation.time_step", "must be > 0, got 0"}},
      {"negative_time_step",
       Simulate("negative_time_step.toml"),
       {"negative_time_step.toml:5:", "simulation.time_step", "must be > 0"}},
      {"zero_speed",
       Simulate("zero_speed.toml"),
       {"zero_speed.toml:5:", "vehicle.speed_kmh", "must be (0, 1000], got 0"}},
      {"nan_in_file",
       Simulate("nan_value.toml"),
       {"nan_value.toml:5:", "rail.youngs_modulus", "must be finite, got nan"}},
      {"inf_in_file",
       Simulate("inf_value.toml"),
       {"inf_value.toml:5:", "wheel.radius", "must be finite, got inf"}},
      {"nan_in_list",
       Simulate("nan_in_list.toml"),
       {"nan_in_list.toml:5:", "track.support.ballast_mass[1]", "must be finite"}},
      // Cross-field checks.
      {"huge_element_count",
       Simulate("huge_element_count.toml"),
       {"huge_element_count.toml:6:", "track.sleepers", "GB of memory", "limit"}},
      {"impossible_chord_flat",
       Simulate("impossible_chord_flat.toml"),
       {"impossible_chord_flat.toml:6:", "wheel.defect.length", "impossible flat"}},
      {"flat_longer_than_diameter",
       Simulate("flat_longer_than_diameter.toml"),
       {"flat_longer_than_diameter.toml:6:", "wheel.defect.length", "exceeds the wheel diameter"}},
      {"impossible_haversine_flat",
       Simulate("impossible_haversine_flat.toml"),
       {"impossible_haversine_flat.toml:6:", "wheel.defect.length", "impossible flat"}},
      {"zone_narrower_than_flat",
       Simulate("zone_narrower_than_flat.toml"),
       {"zone_narrower_than_flat.toml:9:", "contact.zone_half_width", "half the flat length"}},
      {"sensor_position_outside_rail",
       Simulate("sensor_position_outside_rail.toml"),
       {"sensor_position_outside_rail.toml:5:", "output.rail_positions[1]", "beyond the rail end"}},
      {"sensor_node_outside_rail",
       Simulate("sensor_node_outside_rail.toml"),
       {"sensor_node_outside_rail.toml:5:", "output.rail_nodes[1]", "node 400 does not exist"}},
      {"output_sleeper_missing",
       Simulate("output_sleeper_missing.toml"),
       {"output_sleeper_missing.toml:5:", "output.sleepers[1]", "sleeper 32 does not exist"}},
      {"ballast_list_length_mismatch",
       Simulate("ballast_list_length_mismatch.toml"),
       {"ballast_list_length_mismatch.toml:6:", "track.support.ballast_stiffness",
        "expected 4 values", "got 3"}},
      {"vehicle_list_length_mismatch",
       Simulate("vehicle_list_length_mismatch.toml"),
       {"vehicle_list_length_mismatch.toml:6:", "vehicle.stiffness", "expected 3 values"}},
      {"vehicle_names_mismatch",
       Simulate("vehicle_names_mismatch.toml"),
       {"vehicle_names_mismatch.toml:5:", "vehicle.names", "expected 4 values"}},
      {"duplicate_vehicle_names",
       Simulate("duplicate_vehicle_names.toml"),
       {"duplicate_vehicle_names.toml:5:", "vehicle.names", "unique"}},
      {"override_sleeper_out_of_range",
       Simulate("override_sleeper_out_of_range.toml"),
       {"override_sleeper_out_of_range.toml:5:", "track.sleeper_override[0].sleepers",
        "sleeper 40 does not exist"}},
      {"override_list_length_mismatch",
       Simulate("override_list_length_mismatch.toml"),
       {"override_list_length_mismatch.toml:6:", "track.sleeper_override[0].ballast_stiffness",
        "expected 4 values"}},
      {"wheel_leaves_rail",
       Simulate("wheel_leaves_rail.toml"),
       {"wheel_leaves_rail.toml:8:", "simulation.duration", "leave the modelled rail"}},
      {"wheel_starts_off_rail",
       Simulate("wheel_starts_off_rail.toml"),
       {"wheel_starts_off_rail.toml:5:", "vehicle.start_position", "leave the modelled rail"}},
      {"time_step_too_coarse",
       Simulate("time_step_too_coarse.toml"),
       {"time_step_too_coarse.toml:5:", "simulation.time_step", "cannot resolve the contact"}},
      {"duration_shorter_than_step",
       Simulate("duration_shorter_than_step.toml"),
       {"duration_shorter_than_step.toml:5:", "simulation.duration", "at least one time step"}},
      {"elements_too_fine_for_contact",
       Simulate("too_fine_for_contact.toml"),
       {"too_fine_for_contact.toml:6:", "track.elements_per_bay", "contact solve takes at most"}},
      {"lowpass_above_nyquist",
       Simulate("lowpass_above_nyquist.toml"),
       {"lowpass_above_nyquist.toml:5:", "output.rail_accel_lowpass_hz", "Nyquist"}},
      {"irregularity_table_unsorted",
       Simulate("irregularity_table_unsorted.toml"),
       {"irregularity_table_unsorted.toml:6:", "irregularity.table_x", "strictly increasing"}},
      {"rail_without_support",
       Simulate("no_support.toml"),
       {"no_support.toml", "rail.foundation_stiffness", "foundation stiffness > 0"}},
      // Nonlinear supports (issue 15): data/bad/nonlinear.
      {"negative_support_gap",
       Simulate("nonlinear/negative_gap.toml"),
       {"negative_gap.toml:5:", "track.support.pad_gap", "must be >= 0, got -0.001"}},
      {"pad_table_not_monotone",
       Simulate("nonlinear/pad_table_not_monotone.toml"),
       {"pad_table_not_monotone.toml:7:", "track.support.pad_table_force", "not increasing",
        "monotone"}},
      {"pad_table_length_mismatch",
       Simulate("nonlinear/pad_table_length_mismatch.toml"),
       {"pad_table_length_mismatch.toml:7:", "track.support.pad_table_force", "expected 3 values",
        "got 2"}},
      {"bilinear_pad_without_knee",
       Simulate("nonlinear/bilinear_pad_without_knee.toml"),
       {"bilinear_pad_without_knee.toml", "track.support.pad_knee", "needs a knee > 0"}},
      {"ballast_gap_on_missing_layer",
       Simulate("nonlinear/ballast_gap_on_missing_layer.toml"),
       {"ballast_gap_on_missing_layer.toml:5:", "track.support.ballast_gap", "expected 4 values",
        "3 layers and the subgrade", "got 5"}},
      {"ballast_law_on_missing_layer",
       Simulate("nonlinear/ballast_law_on_missing_layer.toml"),
       {"ballast_law_on_missing_layer.toml:6:", "track.sleeper_override[0].ballast_law",
        "expected 4 values", "got 5"}},
      // --set.
      {"set_without_equals",
       Paper({"--set", "vehicle.speed_kmh"}),
       {"--set", "vehicle.speed_kmh", "expected KEY=VALUE"}},
      {"set_without_key", Paper({"--set", "=80"}), {"--set", "expected KEY=VALUE"}},
      {"set_unknown_key",
       Paper({"--set", "vehicle.sped_kmh=80"}),
       {"--set", "vehicle.sped_kmh", "unknown key", "did you mean 'vehicle.speed_kmh'"}},
      {"set_wrong_type",
       Paper({"--set", "vehicle.speed_kmh=fast"}),
       {"--set", "vehicle.speed_kmh", "expected a real number, got a string"}},
      {"set_negative_mass",
       Paper({"--set", "vehicle.masses[0]=-1"}),
       {"--set", "vehicle.masses[0]", "must be > 0, got -1"}},
      {"set_index_out_of_range",
       Paper({"--set", "vehicle.masses[9]=1"}),
       {"--set", "vehicle.masses[9]", "index 9 is out of range", "4 entries"}},
      {"set_malformed_index",
       Paper({"--set", "vehicle.masses[x]=1"}),
       {"--set", "vehicle.masses[x]", "is not a whole number"}},
      {"set_missing_table_array_entry",
       Paper({"--set", "track.sleeper_override[0].pad_stiffness=1e6"}),
       {"--set", "track.sleeper_override[0].pad_stiffness", "must be set in the case file"}},
      {"set_nan", Paper({"--set", "rail.youngs_modulus=nan"}), {"--set", "must be finite"}},
      // --range.
      {"range_without_step",
       Sweep("vehicle.speed_kmh=40:60"),
       {"--range", "expected KEY=FROM:TO:STEP"}},
      {"range_zero_step", Sweep("vehicle.speed_kmh=40:60:0"), {"--range", "STEP must be non-zero"}},
      {"range_not_a_number", Sweep("vehicle.speed_kmh=40:sixty:10"), {"--range", "'sixty'"}},
      {"range_unknown_key",
       Sweep("vehicle.sped_kmh=40:60:10"),
       {"--range", "vehicle.sped_kmh", "unknown key", "did you mean 'vehicle.speed_kmh'"}},
      {"range_every_value_invalid",
       Sweep("vehicle.speed_kmh=-20:0:10"),
       {"--range", "vehicle.speed_kmh", "must be (0, 1000], got -20"}},
      // The output folder.
      {"out_below_a_file",
       Paper({"--out", std::string("{scratch}/") + kBlockingFile + "/run"}),
       {"--out", "cannot create the folder", "Not a directory"}},
      {"out_is_a_file",
       Paper({"--out", std::string("{scratch}/") + kBlockingFile, "--overwrite"}),
       {"--out", "not a folder"}},
      {"out_exists",
       Paper({"--out", std::string("{scratch}/") + kForeignFolder}),
       {"--out", "already exists", "--overwrite"}},
      {"overwrite_foreign_folder",
       Paper({"--out", std::string("{scratch}/") + kForeignFolder, "--overwrite"}),
       {"--out", "only replaces a wheeltrack run folder"}},
      {"out_in_proc", Paper({"--out", "/proc/wheeltrack-test-run"}), {"--out", "/proc"}},
      // The command line itself (CLI11).
      {"unknown_option", Paper({"--bogus"}), {"--bogus"}},
      {"missing_case_argument", {"simulate"}, {"case"}},
      {"unknown_subcommand", {"simulat", "{paper}"}, {"unknown command 'simulat'", "simulate"}},
      {"negative_threads",
       {"sweep", "{paper}", "--range", "vehicle.speed_kmh=40:60:10", "--threads", "-1"},
       {"--threads"}},
      {"sweep_without_range", {"sweep", "{paper}"}, {"--range"}},
  };
  return cases;
}

std::string Substitute(std::string arg, const fs::path& scratch) {
  const std::pair<std::string, std::string> placeholders[] = {{"{bad}", kBadInputDir.string()},
                                                              {"{paper}", kPaperCase.string()},
                                                              {"{scratch}", scratch.string()}};
  for (const auto& [name, value] : placeholders)
    for (size_t at = arg.find(name); at != std::string::npos; at = arg.find(name))
      arg.replace(at, name.size(), value);
  return arg;
}

class CliBadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInputTest, ExitsWithStatus2AndOneLineAndWritesNothing) {
  const BadInput& bad = GetParam();
  ScratchDir scratch("bad-" + bad.name);
  WriteFile(scratch.path() / kBlockingFile, "a regular file\n");
  fs::create_directory(scratch.path() / kForeignFolder);
  WriteFile(scratch.path() / kForeignFile, kForeignText);
  const std::set<std::string> before = scratch.Entries();

  std::vector<std::string> args;
  bool names_out = false;
  for (const std::string& arg : bad.args) {
    args.push_back(Substitute(arg, scratch.path()));
    names_out = names_out || arg == "--out";
  }
  if (!names_out && args.size() > 1) {
    args.push_back("--out");
    args.push_back((scratch.path() / "run").string());
  }
  const RunResult result = RunWheeltrack(args, scratch.path());

  ExpectCleanInputError(result, bad.expected, scratch, before);
  EXPECT_EQ(ReadFile(scratch.path() / kForeignFile), kForeignText);
  EXPECT_FALSE(fs::exists("/proc/wheeltrack-test-run"));
}

INSTANTIATE_TEST_SUITE_P(CliBadInputs, CliBadInputTest, ::testing::ValuesIn(BadInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

TEST(CliBadInputFiles, EveryFileInDataBadIsExercised) {
  std::set<std::string> used;
  for (const BadInput& bad : BadInputs())
    for (const std::string& arg : bad.args)
      if (arg.rfind("{bad}/", 0) == 0) used.insert(arg.substr(6));
  // The case files: *.toml directly in data/bad and in data/bad/nonlinear (the other
  // sub-folders hold other kinds of bad input).
  for (const std::string folder : {"", "nonlinear/"}) {
    for (const auto& entry : fs::directory_iterator(kBadInputDir / folder)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
      const std::string name = folder + entry.path().filename().string();
      EXPECT_TRUE(used.count(name)) << "data/bad/" << name << " is not used by any case";
    }
  }
  EXPECT_GE(BadInputs().size(), 30u);
}

}  // namespace
}  // namespace wt::cli_test
