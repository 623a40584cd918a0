// Case I/O: defaults, the resolved-case round trip, --set overrides, and the errors of
// decoding and of ValidateCase (file, line, key and reason).
#include "model/case_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "integration/second_order_system.h"
#include "model/simulation.h"

namespace wt {
namespace {

namespace fs = std::filesystem;

const std::string kPaperCase = std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml";

Case FromText(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return CaseFromToml(toml::parse(text, std::string_view("case.toml")), "case.toml", overrides);
}

// The InputError that loading `text` with `overrides` throws.
InputError ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    FromText(text, overrides);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "");
}

InputError ValidationErrorOf(const Case& c) {
  try {
    ValidateCase(c, "case.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "ValidateCase accepted the case";
  return InputError("", "", "");
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A scratch file, removed at the end of the test.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(fs::temp_directory_path() / ("wheeltrack-io-test-" + name)) {
    std::ofstream out(path_, std::ios::binary);
    out << text;
  }
  ~TempFile() { fs::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

// --- Defaults ------------------------------------------------------------------------------

TEST(IoCaseDefaults, EmptyDocumentDecodesToTheDefaultConstructedCase) {
  const Case decoded = FromText("format_version = 1\n");
  const Case defaults;
  EXPECT_EQ(CaseToToml(decoded), CaseToToml(defaults));
  // Each key's value, one by one, as the reference lists it.
  for (const auto& field : CaseSchema().fields())
    EXPECT_EQ(field.to_text(decoded), field.to_text(defaults)) << field.key;
  EXPECT_EQ(decoded.vehicle.masses, defaults.vehicle.masses);
  EXPECT_EQ(decoded.track.support.ballast_stiffness, defaults.track.support.ballast_stiffness);
  EXPECT_TRUE(decoded.track.overrides.empty());
}

TEST(IoCaseDefaults, TheDefaultCaseIsValid) { EXPECT_NO_THROW(ValidateCase(Case{}, "defaults")); }

TEST(IoCaseDefaults, EachKeyDecodesItsOwnEncodedDefault) {
  // A document holding one key at the value Case{} encodes for it decodes to Case{} again:
  // decode and encode agree key by key, whatever the kind.
  const toml::table defaults = CaseSchema().Encode(Case{});
  const std::string expected = CaseToToml(Case{});
  for (const auto& field : CaseSchema().fields()) {
    const toml::node* node = defaults.at_path(field.key).node();
    ASSERT_NE(node, nullptr) << field.key << " is not encoded";
    toml::table doc;
    doc.insert("format_version", 1);
    node->visit([&](const auto& value) {
      auto copy = value;
      schema_detail::InsertDotted(doc, field.key, std::move(copy));
    });
    Case decoded;
    CaseSchema().Decode(doc, decoded, "one-key.toml", {"format_version"});
    EXPECT_EQ(CaseToToml(decoded), expected) << field.key;
  }
}

// --- Round trip ----------------------------------------------------------------------------

// CaseToToml(c) read back gives the same encoding again.
void ExpectRoundTrip(const Case& c) {
  const std::string text = CaseToToml(c);
  const Case back =
      CaseFromToml(toml::parse(text, std::string_view("resolved.toml")), "resolved.toml");
  EXPECT_EQ(CaseToToml(back), text);
}

TEST(IoCaseRoundTrip, PaperCase) {
  const Case paper = LoadCase(kPaperCase);
  EXPECT_EQ(paper.name, "paper-60kmh");
  EXPECT_EQ(paper.wheel.defect.type, DefectType::kChordFlat);
  ExpectRoundTrip(paper);
}

TEST(IoCaseRoundTrip, ModifiedCaseWithOverridesTablesAndAwkwardNumbers) {
  Case c = FromText(R"(
    format_version = 1
    name = "modified case.v2"
    [track]
    sleepers = 41
    [track.support]
    ballast_mass = [400.0, 250.0]
    ballast_stiffness = [1e8, 2e8, 3e8]
    ballast_damping = [1e4, 2e4, 3e4]
    shear_stiffness = [1e6, 2e6]
    shear_damping = [1e3, 2e3]
    [[track.sleeper_override]]
    sleepers = [6, 7]
    pad_stiffness = 5e7
    ballast_stiffness = [1e5, 2e8, 3e8]
    [[track.sleeper_override]]
    sleepers = [20]
    sleeper_mass = 300.0
    [vehicle]
    names = ["wheel", "body"]
    masses = [600.0, 9000.0]
    stiffness = [1e6]
    damping = [2e4]
    contact_damper = "none"
    [wheel.defect]
    type = "table"
    table_angle = [-0.1, 0.0, 0.1]
    table_deviation = [0.0, -1e-3, 0.0]
    [irregularity]
    type = "table"
    table_x = [0.0, 1.0, 2.0]
    table_dz = [0.0, 1e-4, 0.0]
    [contact]
    model = "minimum_gap"
    hertz_constant_mode = "fixed"
    [integration]
    scheme = "hht"
    [output]
    rail_positions = [2.5, 3.25]
    sleepers = []
  )");
  c.rail.axial_force = 0.1 + 0.2;  // 0.30000000000000004: no digits may be lost
  c.irregularity.phase = 1.0 / 3.0;
  c.simulation.time_step = 5e-6;
  ExpectRoundTrip(c);
  const Case back = CaseFromToml(toml::parse(CaseToToml(c)), "resolved.toml");
  EXPECT_EQ(back.rail.axial_force, 0.1 + 0.2);
  EXPECT_EQ(back.irregularity.phase, 1.0 / 3.0);
  ASSERT_EQ(back.track.overrides.size(), 2u);
  EXPECT_EQ(back.track.overrides[0].sleepers, (std::vector<int>{6, 7}));
  EXPECT_EQ(back.track.overrides[0].pad_stiffness, 5e7);
  EXPECT_FALSE(back.track.overrides[0].pad_damping.has_value());
  EXPECT_EQ(back.track.overrides[1].sleeper_mass, 300.0);
  EXPECT_EQ(back.vehicle.contact_damper, ContactDamperMode::kNone);
  EXPECT_EQ(back.integration.scheme, SchemeKind::kHht);
  EXPECT_EQ(back.name, "modified case.v2");
}

TEST(IoCaseRoundTrip, ResolvedTomlWritesEveryKeyInReadableForm) {
  const std::string text = CaseToToml(LoadCase(kPaperCase));
  const toml::table parsed = toml::parse(text);
  for (const auto& field : CaseSchema().fields()) {
    if (!field.optional) {
      EXPECT_TRUE(parsed.at_path(field.key)) << field.key;
    }
  }
  EXPECT_TRUE(Contains(text, "\n[simulation]\nduration = 0.4\ntime_step = 5e-06\n")) << text;
  EXPECT_TRUE(Contains(text, "speed_kmh = 60.0\n"));  // a real stays a real
}

// --- --set ---------------------------------------------------------------------------------

TEST(IoCaseSet, ScalarChoiceListElementAndWholeList) {
  const Case c = LoadCase(kPaperCase, {"vehicle.speed_kmh=80", "contact.model=point",
                                       "track.support.ballast_stiffness[1]=1e6",
                                       "vehicle.damping=[1.0, 2.0, 3.0]", "name = spaced"});
  EXPECT_EQ(c.vehicle.speed_kmh, 80.0);
  EXPECT_EQ(c.contact.model, ContactModel::kPoint);
  EXPECT_EQ(c.track.support.ballast_stiffness, (std::vector<double>{180e6, 1e6, 160e6, 150e6}));
  EXPECT_EQ(c.vehicle.damping, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(c.name, "spaced");
}

TEST(IoCaseSet, ListElementOfAKeyTheFileLeavesAtItsDefault) {
  const Case c = FromText("format_version = 1\n", {"vehicle.masses[3]=9000"});
  EXPECT_EQ(c.vehicle.masses, (std::vector<double>{110.0, 640.0, 700.0, 9000.0}));
}

TEST(IoCaseSet, EntryOfAnArrayOfTablesTheFileHas) {
  const std::string text =
      "format_version = 1\n[[track.sleeper_override]]\nsleepers = [5]\npad_stiffness = 1e6\n";
  const Case c = FromText(text, {"track.sleeper_override[0].pad_stiffness=7e7",
                                 "track.sleeper_override[0].sleepers=[5, 6]"});
  ASSERT_EQ(c.track.overrides.size(), 1u);
  EXPECT_EQ(c.track.overrides[0].pad_stiffness, 7e7);
  EXPECT_EQ(c.track.overrides[0].sleepers, (std::vector<int>{5, 6}));
}

TEST(IoCaseSet, UnknownKeyIsNamedWithAHint) {
  const InputError e = ErrorOf("format_version = 1\n", {"vehicle.sped_kmh=80"});
  EXPECT_EQ(e.source(), "--set");
  EXPECT_EQ(e.where(), "vehicle.sped_kmh");
  EXPECT_EQ(e.reason(), "unknown key (did you mean 'vehicle.speed_kmh'?)");
}

TEST(IoCaseSet, WrongTypeAndOutOfRangeValuesNameTheSet) {
  const InputError type = ErrorOf("format_version = 1\n", {"vehicle.speed_kmh=fast"});
  EXPECT_EQ(type.source(), "--set");
  EXPECT_EQ(type.reason(), "expected a real number, got a string");
  const InputError negative = ErrorOf("format_version = 1\n", {"vehicle.masses[0]=-110"});
  EXPECT_EQ(negative.source(), "--set");
  EXPECT_EQ(negative.where(), "vehicle.masses[0]");
  EXPECT_EQ(negative.reason(), "must be > 0, got -110");
  const InputError malformed = ErrorOf("format_version = 1\n", {"vehicle.speed_kmh"});
  EXPECT_EQ(std::string(malformed.what()), "--set: vehicle.speed_kmh: expected KEY=VALUE");
}

// --- Errors in the file --------------------------------------------------------------------

TEST(IoCaseErrors, UnknownKeyInTheFileHasLineAndHint) {
  const InputError e = ErrorOf("format_version = 1\n[rail]\nyoungs_modulu = 1e9\n");
  EXPECT_EQ(e.source(), "case.toml:3");
  EXPECT_EQ(e.where(), "rail.youngs_modulu");
  EXPECT_TRUE(Contains(e.reason(), "did you mean 'rail.youngs_modulus'")) << e.what();
}

TEST(IoCaseErrors, WrongTypeAndNegativeMass) {
  const InputError type = ErrorOf("format_version = 1\n[track]\nsleepers = 3.5\n");
  EXPECT_EQ(type.source(), "case.toml:3");
  EXPECT_EQ(type.where(), "track.sleepers");
  EXPECT_EQ(type.reason(), "expected an integer, got a real number");
  const InputError mass = ErrorOf("format_version = 1\n[track.support]\nsleeper_mass = -265.0\n");
  EXPECT_EQ(mass.where(), "track.support.sleeper_mass");
  EXPECT_EQ(mass.reason(), "must be > 0, got -265");
}

TEST(IoCaseErrors, NanAndInfinityLiteralsAreRejected) {
  for (const std::string literal : {"nan", "+nan", "-nan", "inf", "+inf", "-inf"}) {
    const InputError e = ErrorOf("format_version = 1\n[rail]\naxial_force = " + literal + "\n");
    EXPECT_EQ(e.where(), "rail.axial_force") << literal;
    EXPECT_TRUE(Contains(e.reason(), "must be finite")) << literal << ": " << e.what();
  }
}

TEST(IoCaseErrors, MissingFormatVersion) {
  const InputError e = ErrorOf("name = \"x\"\n");
  EXPECT_EQ(std::string(e.what()), "case.toml: format_version: required key is missing");
}

TEST(IoCaseErrors, DuplicateKeyIsATomlErrorWithItsLine) {
  const TempFile file("duplicate.toml",
                      "format_version = 1\n[vehicle]\nspeed_kmh = 60.0\n"
                      "speed_kmh = 80.0\n");
  try {
    ReadTomlFile(file.path());
    FAIL() << "a duplicate key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), file.path() + ":4");
    EXPECT_TRUE(Contains(e.reason(), "TOML syntax error")) << e.what();
    EXPECT_TRUE(Contains(e.reason(), "speed_kmh")) << e.what();
  }
}

TEST(IoCaseErrors, UnreadableFiles) {
  const TempFile empty("empty.toml", " \n\t\n");
  const TempFile binary("binary.toml", std::string("a = 1\0\1\2", 8));
  const std::pair<std::string, std::string> cases[] = {
      {empty.path(), "the file is empty"},
      {binary.path(), "the file is binary, not a TOML text file"},
      {"/nonexistent/case.toml", "cannot open the file"},
      {fs::temp_directory_path().string(), "is a folder, not a case file"}};
  for (const auto& [path, reason] : cases) {
    try {
      ReadTomlFile(path);
      ADD_FAILURE() << path << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_EQ(e.reason(), reason);
    }
  }
}

TEST(IoCaseErrors, CrossFieldErrorsPointAtTheKeysLine) {
  const InputError e = ErrorOf("format_version = 1\n\n[vehicle]\nstiffness = [1e6]\n");
  EXPECT_EQ(e.source(), "case.toml:4");
  EXPECT_EQ(e.where(), "vehicle.stiffness");
  EXPECT_EQ(e.reason(), "expected 3 values (one between each pair of masses), got 1");
}

// --- ValidateCase --------------------------------------------------------------------------

TEST(IoCaseValidate, MismatchedListLengths) {
  Case c;
  c.track.support.ballast_damping = {1.0, 2.0};
  EXPECT_EQ(ValidationErrorOf(c).where(), "track.support.ballast_damping");
  c = Case{};
  c.track.support.shear_stiffness = {1.0};
  EXPECT_EQ(ValidationErrorOf(c).reason(), "expected 3 values (one per layer), got 1");
  c = Case{};
  c.vehicle.names = {"a", "b", "c"};
  EXPECT_EQ(ValidationErrorOf(c).where(), "vehicle.names");
  c = Case{};
  c.vehicle.names = {"a", "b", "b", "c"};
  EXPECT_EQ(ValidationErrorOf(c).reason(), "names must be unique");
  c = Case{};
  c.vehicle.names[1] = "wheel set";
  EXPECT_EQ(ValidationErrorOf(c).where(), "vehicle.names[1]");
}

TEST(IoCaseValidate, OverrideOfASleeperThatDoesNotExist) {
  Case c;
  c.track.overrides.push_back(SupportOverride{});
  EXPECT_EQ(ValidationErrorOf(c).reason(), "list at least one sleeper");
  c.track.overrides[0].sleepers = {3, 32};
  const InputError e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "track.sleeper_override[0].sleepers");
  EXPECT_EQ(e.reason(), "sleeper 32 does not exist (the track has 31)");
  c.track.overrides[0].sleepers = {31};
  c.track.overrides[0].ballast_mass = std::vector<double>{1.0};
  EXPECT_EQ(ValidationErrorOf(c).where(), "track.sleeper_override[0].ballast_mass");
}

TEST(IoCaseValidate, WheelLeavingTheRail) {
  Case c;
  c.vehicle.start_position = 0.05;  // the 0.08 m zone hangs over the rail's start
  InputError e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "vehicle.start_position");
  EXPECT_TRUE(Contains(e.reason(), "leave the modelled rail (0 to 16.305 m)")) << e.what();
  c = Case{};
  c.vehicle.speed_kmh = 300.0;  // 33 m in 0.4 s
  e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "simulation.duration");
  EXPECT_TRUE(Contains(e.reason(), "leave the modelled rail")) << e.what();
  c.simulation.duration = 0.1;  // 8.3 m: stays on
  EXPECT_NO_THROW(ValidateCase(c, "case.toml"));
}

TEST(IoCaseValidate, TimeStepThatCannotResolveTheContact) {
  Case c;
  c.simulation.time_step = 1e-4;
  const InputError e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "simulation.time_step");
  EXPECT_TRUE(Contains(e.reason(), "cannot resolve the contact")) << e.what();
  c.simulation.time_step = 5e-5;  // the bound is about 6.9e-5 s for the default case
  EXPECT_NO_THROW(ValidateCase(c, "case.toml"));
}

TEST(IoCaseValidate, HugeElementCountIsRefusedWithAMemoryEstimate) {
  Case c;
  c.track.sleepers = 100000;
  c.track.elements_per_bay = 40;
  EXPECT_GT(EstimateMemoryBytes(c), 8e9);
  const InputError e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "track.sleepers");
  EXPECT_TRUE(Contains(e.reason(), "GB of memory (limit")) << e.what();
  EXPECT_TRUE(Contains(e.reason(), "3999961 rail nodes")) << e.what();
  // The estimate grows with the model.
  Case smaller;
  EXPECT_LT(EstimateMemoryBytes(smaller), 1e9);
  smaller.track.sleepers = 62;
  EXPECT_GT(EstimateMemoryBytes(smaller), EstimateMemoryBytes(Case{}));
}

TEST(IoCaseValidate, TheMemoryEstimateCountsTheInMemoryHdf5File) {
  // channels.h5 is built in memory (io/channels_hdf5.h): up to twice the recorded numbers more.
  Case c;
  c.simulation.duration = 2.0;  // records dominate the estimate
  const double csv = EstimateMemoryBytes(c);
  c.output.format = OutputFormat::kHdf5;
  const double hdf5 = EstimateMemoryBytes(c);
  c.output.format = OutputFormat::kCsvAndHdf5;
  EXPECT_EQ(EstimateMemoryBytes(c), hdf5);
  const double steps = std::ceil(c.simulation.duration / c.simulation.time_step);
  EXPECT_GT(hdf5 - csv, 2.0 * steps * 8 * 20) << "at least twice 20 channels of 8 bytes a step";
  EXPECT_LT(hdf5, 3.0 * csv) << "twice the records at most";
}

TEST(IoCaseValidate, ImpossibleFlatFailsInLoadCaseNotInTheSimulation) {
  // The WheelProfile constructor holds these checks; LoadCase must run them, so that the CLI
  // refuses the case before it makes an output folder.
  try {
    LoadCase(kPaperCase, {"wheel.defect.length=0.9", "contact.model=point"});
    FAIL() << "a 0.9 m chord flat on a 0.495 m wheel was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--set");
    EXPECT_EQ(e.where(), "wheel.defect.length");
    EXPECT_TRUE(Contains(e.reason(), "impossible flat")) << e.what();
  }
  Case haversine;
  haversine.contact.model = ContactModel::kPoint;
  haversine.wheel.defect.type = DefectType::kHaversineFlat;
  haversine.wheel.defect.length = 0.05;
  haversine.wheel.defect.depth = 0.0;  // a haversine flat needs a depth
  const InputError e = ValidationErrorOf(haversine);
  EXPECT_EQ(e.source(), "case.toml");
  EXPECT_EQ(e.where(), "wheel.defect.depth");
}

TEST(IoCaseValidate, BadDefectAndIrregularityTables) {
  Case c;
  c.wheel.defect.type = DefectType::kTable;
  c.wheel.defect.table_angle = {0.0, -0.1};
  c.wheel.defect.table_deviation = {0.0, -1e-3};
  EXPECT_EQ(ValidationErrorOf(c).where(), "wheel.defect.table_angle");
  c = Case{};
  c.irregularity.type = IrregularityType::kTable;
  c.irregularity.table_x = {0.0, 1.0};
  c.irregularity.table_dz = {0.0, 0.0};
  EXPECT_EQ(ValidationErrorOf(c).where(), "irregularity.table_x");
}

TEST(IoCaseValidate, SensorsOutsideTheRail) {
  Case c;
  c.output.rail_positions = {1.0, 16.4};
  InputError e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "output.rail_positions[1]");
  EXPECT_EQ(e.reason(), "position 16.4 m is beyond the rail end at 16.305 m");
  c = Case{};
  c.output.rail_nodes = {301, 302};
  e = ValidationErrorOf(c);
  EXPECT_EQ(e.where(), "output.rail_nodes[1]");
  EXPECT_EQ(e.reason(), "node 302 does not exist (the rail has 301 nodes)");
}

TEST(IoCaseValidate, RunShorterThanOneStep) {
  Case c;
  c.simulation.duration = 1e-6;
  EXPECT_EQ(ValidationErrorOf(c).where(), "simulation.duration");
}

// The contact zone check must be exactly as strict as the contact solve: the largest
// elements_per_bay it accepts runs, the next one would hit the internal DOF limit.
TEST(IoCaseValidate, ContactZoneElementLimitMatchesTheContactSolve) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Case c = LoadCase(kPaperCase, {"simulation.duration=0.003"});
  int largest_accepted = 0;
  for (int per_bay = 30; per_bay <= 60; ++per_bay) {
    c.track.elements_per_bay = per_bay;
    try {
      ValidateCase(c, "case.toml");
      largest_accepted = per_bay;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "track.elements_per_bay");
      EXPECT_TRUE(
          Contains(e.reason(), "use track.elements_per_bay <= " + std::to_string(largest_accepted)))
          << e.what();
      break;
    }
  }
  ASSERT_EQ(largest_accepted, 44);  // 0.16 m zone, 0.5435 m bays, 32 local unknowns
  c.track.elements_per_bay = largest_accepted;
  EXPECT_EXIT(
      {
        Simulation simulation(c);
        simulation.Run();
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "");
  c.track.elements_per_bay = largest_accepted + 1;
  EXPECT_EXIT(
      {
        Simulation simulation(c);
        simulation.Run();
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "too many DOFs");
}

}  // namespace
}  // namespace wt

// Values a typo makes implausible are refused naming the key that is wrong, not a rule
// downstream of it (issue 13: speed 1e308 km/h blamed track.elements_per_bay through the
// memory estimate; a pad stiffness of 1e300 N/m and a compression of 1e12 N failed in the
// contact iteration with advice to reduce the time step).
namespace wt {
namespace {

std::string WhereLoadFails(const std::vector<std::string>& overrides) {
  try {
    LoadCase(kPaperCase, overrides);
  } catch (const InputError& e) {
    return e.where() + ": " + e.reason();
  }
  return "(loaded)";
}

TEST(IoCaseImplausible, AnAbsurdValueIsBlamedOnItsOwnKey) {
  EXPECT_EQ(WhereLoadFails({"vehicle.speed_kmh=1e308"}).rfind("vehicle.speed_kmh: must be", 0), 0u);
  EXPECT_EQ(WhereLoadFails({"track.support.pad_stiffness=1e300"})
                .rfind("track.support.pad_stiffness: must be [0, 1e+12]", 0),
            0u);
  EXPECT_EQ(WhereLoadFails({"track.support.ballast_stiffness[1]=1e13"})
                .rfind("track.support.ballast_stiffness", 0),
            0u);
}

// The buckling load of the paper's rail (E_R J_R = 206e9 x 3.54e-5 = 7.29e6 N m^2) on its
// supports: series stiffness of the pad (140 MN/m) and the four ballast springs
// (180, 170, 160, 150 MN/m) = 31.75 MN/m per 0.5435 m bay, k_f = 5.84e7 N/m^2, so
// 2 sqrt(k_f E_R J_R) = 4.13e7 N (by hand); the bay's Euler load pi^2 E_R J_R / L^2 = 2.44e8 N
// is higher.
TEST(IoCaseImplausible, ACompressionBeyondTheBucklingLoadIsRefused) {
  const std::string error = WhereLoadFails({"rail.axial_force=-1e12"});
  EXPECT_EQ(error.rfind("rail.axial_force: a compression of 1e+12 N reaches the rail's buckling "
                        "load 4.1",
                        0),
            0u)
      << error;
  EXPECT_EQ(WhereLoadFails({"rail.axial_force=-4e7"}), "(loaded)");  // just below
  EXPECT_EQ(WhereLoadFails({"rail.axial_force=-1e6"}), "(loaded)");  // a thermal force
  EXPECT_EQ(WhereLoadFails({"rail.axial_force=1e12"}), "(loaded)");  // tension never buckles
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

// A NUL in a name used to end the message there (it was printed as a C string): it is shown
// as \x00 and the message goes on.
TEST(IoCaseImplausible, AControlCharacterInTheNameIsShownEscaped) {
  toml::table doc;
  doc.insert("format_version", 1);
  doc.insert("name", std::string("ab\0cd", 5));
  try {
    CaseFromToml(doc, "nul.toml");
    ADD_FAILURE() << "a NUL in the name was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'ab\\x00cd' may only contain letters"), std::string::npos) << what;
    EXPECT_EQ(what.find('\0'), std::string::npos);
  }
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

// receptance and hammer use the track alone: the [output] selection and the vehicle's contact
// zone must not refuse it, but the track's own rules still run.
TEST(IoCaseSections, OnlyTheRulesWithinTheSectionsRun) {
  const std::string paper = std::string(WHEELTRACK_SOURCE_DIR) + "/data/cases/paper-60kmh.toml";
  const std::vector<std::string> coarse = {"track.elements_per_bay=1"};  // no node 41 to output
  EXPECT_THROW(LoadCase(paper, coarse), InputError);
  EXPECT_EQ(LoadCaseSections(paper, {"rail", "track"}, coarse).track.elements_per_bay, 1);
  const std::vector<std::string> short_track = {"track.sleepers=2"};  // the wheel leaves it
  EXPECT_THROW(LoadCase(paper, short_track), InputError);
  EXPECT_NO_THROW(LoadCaseSections(paper, {"rail", "track"}, short_track));
  // A track rule (the ballast lists one longer than the masses) and a range still refuse.
  EXPECT_THROW(
      LoadCaseSections(paper, {"rail", "track"}, {"track.support.ballast_stiffness=[1e8, 1e8]"}),
      InputError);
  EXPECT_THROW(LoadCaseSections(paper, {"rail", "track"}, {"track.support.pad_stiffness=-1"}),
               InputError);
}

}  // namespace
}  // namespace wt
