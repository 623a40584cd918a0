// The schema machinery of base/schema.h: ranges, key suggestions, --set paths, and decoding a
// small owner type.
#include "base/schema.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"

namespace wt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(IoSchemaRange, PositiveExcludesZeroAndNonFiniteValues) {
  const Range positive = Range::Positive();
  EXPECT_FALSE(positive.Contains(0.0));
  EXPECT_FALSE(positive.Contains(-1e-300));
  EXPECT_TRUE(positive.Contains(1e-300));
  EXPECT_FALSE(positive.Contains(kInf));
  EXPECT_FALSE(positive.Contains(kNan));
  EXPECT_EQ(positive.Describe(), "> 0");
}

TEST(IoSchemaRange, ClosedAndHalfOpenEnds) {
  EXPECT_TRUE(Range::NonNegative().Contains(0.0));
  EXPECT_EQ(Range::NonNegative().Describe(), ">= 0");
  const Range unit = Range::Closed(0.0, 1.0);
  EXPECT_TRUE(unit.Contains(0.0));
  EXPECT_TRUE(unit.Contains(1.0));
  EXPECT_FALSE(unit.Contains(1.0 + 1e-12));
  EXPECT_EQ(unit.Describe(), "[0, 1]");
  const Range poisson{0.0, 0.5, false, true};
  EXPECT_TRUE(poisson.Contains(0.0));
  EXPECT_FALSE(poisson.Contains(0.5));
  EXPECT_EQ(poisson.Describe(), "[0, 0.5)");
  EXPECT_EQ(Range::Any().Describe(), "finite");
  EXPECT_FALSE(Range::Any().Contains(-kInf));
  EXPECT_EQ(Range::Closed(1, 1).Describe(), "1");
  EXPECT_EQ(Range::Closed(2, 100000).Describe(), "[2, 100000]");
}

TEST(IoSchemaClosestKey, SuggestsATypoFixOrAMisplacedSection) {
  const std::vector<std::string> keys = {"vehicle.speed_kmh", "vehicle.masses", "rail.radius",
                                         "wheel.radius"};
  EXPECT_EQ(ClosestKey("vehicle.sped_kmh", keys), "vehicle.speed_kmh");
  EXPECT_EQ(ClosestKey("vehicle.mases", keys), "vehicle.masses");
  // Same leaf under another section.
  EXPECT_EQ(ClosestKey("track.speed_kmh", keys), "vehicle.speed_kmh");
  EXPECT_EQ(ClosestKey("completely.different", keys), "");
}

TEST(IoSchemaSetByPath, ParsesTomlValuesAndTakesOtherWordsAsStrings) {
  toml::table doc;
  SetByPath(doc, "vehicle.speed_kmh", "80");
  SetByPath(doc, "rail.youngs_modulus", "2.1e11");
  SetByPath(doc, "contact.model", "point");
  SetByPath(doc, "name", "\"quoted name\"");
  SetByPath(doc, "track.discrete_supports", "false");
  SetByPath(doc, "vehicle.masses", "[1.0, 2.0]");
  EXPECT_EQ(doc.at_path("vehicle.speed_kmh").value<int64_t>(), 80);
  EXPECT_EQ(doc.at_path("rail.youngs_modulus").value<double>(), 2.1e11);
  EXPECT_EQ(doc.at_path("contact.model").value<std::string>(), "point");
  EXPECT_EQ(doc.at_path("name").value<std::string>(), "quoted name");
  EXPECT_EQ(doc.at_path("track.discrete_supports").value<bool>(), false);
  ASSERT_TRUE(doc.at_path("vehicle.masses").is_array());
  EXPECT_EQ(doc.at_path("vehicle.masses[1]").value<double>(), 2.0);
}

TEST(IoSchemaSetByPath, ReplacesListElementsAndEntriesOfArraysOfTables) {
  toml::table doc = toml::parse(R"(
    [vehicle]
    masses = [1.0, 2.0, 3.0]
    [[track.sleeper_override]]
    sleepers = [5]
    pad_stiffness = 1.0
  )");
  SetByPath(doc, "vehicle.masses[2]", "30.0");
  SetByPath(doc, "track.sleeper_override[0].pad_stiffness", "7e7");
  SetByPath(doc, "track.sleeper_override[0].sleeper_mass", "300.0");
  EXPECT_EQ(doc.at_path("vehicle.masses[0]").value<double>(), 1.0);
  EXPECT_EQ(doc.at_path("vehicle.masses[2]").value<double>(), 30.0);
  EXPECT_EQ(doc.at_path("vehicle.masses").as_array()->size(), 3u);
  EXPECT_EQ(doc.at_path("track.sleeper_override[0].pad_stiffness").value<double>(), 7e7);
  EXPECT_EQ(doc.at_path("track.sleeper_override[0].sleeper_mass").value<double>(), 300.0);
}

// Runs SetByPath and returns the InputError it throws ("" if none).
std::string SetError(toml::table doc, const std::string& path, const std::string& value) {
  try {
    SetByPath(doc, path, value);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--set");
    EXPECT_EQ(e.where(), path);
    return e.reason();
  }
  return "";
}

TEST(IoSchemaSetByPath, RejectsMalformedPaths) {
  const toml::table doc = toml::parse("[vehicle]\nmasses = [1.0, 2.0]\nspeed_kmh = 60.0\n");
  EXPECT_EQ(SetError(doc, "vehicle.masses[2]", "1"),
            "index 2 is out of range (the list has 2 entries)");
  EXPECT_EQ(SetError(doc, "vehicle.stiffness[0]", "1"),
            "'stiffness' must be set in the case file before indexing it");
  EXPECT_EQ(SetError(doc, "vehicle.masses[-1]", "1"), "index '-1' is not a whole number");
  EXPECT_EQ(SetError(doc, "vehicle.masses[1", "1"), "malformed index in key");
  EXPECT_EQ(SetError(doc, "vehicle..masses", "1"), "empty key component");
  EXPECT_EQ(SetError(doc, "vehicle.speed_kmh.x", "1"), "'x' is inside a value");
}

// A small owner to exercise Schema<> on its own.
struct Gadget {
  double length = 1.5;
  std::optional<double> mass;
  int count = 3;
  bool enabled = true;
  std::vector<double> weights = {1.0, 2.0};
};

Schema<Gadget> GadgetSchema() {
  Schema<Gadget> s;
  s.Real(
      "size.length", "m", Range::Positive(), "Length.",
      [](Gadget & g) -> auto& { return g.length; });
  s.OptionalReal(
      "mass", "kg", Range::Positive(), "Mass.", [](Gadget & g) -> auto& { return g.mass; });
  s.Integer(
      "count", Range::Closed(1, 10), "Count.", [](Gadget & g) -> auto& { return g.count; });
  s.Bool(
      "enabled", "On.", [](Gadget & g) -> auto& { return g.enabled; });
  s.RealList(
      "weights", "kg", Range::NonNegative(), "Weights.",
      [](Gadget & g) -> auto& { return g.weights; });
  return s;
}

InputError DecodeError(const std::string& text, const std::vector<std::string>& required = {}) {
  const toml::table doc = toml::parse(text, std::string_view("gadget.toml"));
  Gadget gadget;
  try {
    GadgetSchema().Decode(doc, gadget, "gadget.toml", required);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error decoding: " << text;
  return InputError("", "", "");
}

TEST(IoSchemaDecode, ReadsEveryKindAndLeavesOtherKeysAtTheirDefaults) {
  const toml::table doc = toml::parse("count = 7\nweights = [0, 4.5]\n[size]\nlength = 2\n");
  Gadget gadget;
  GadgetSchema().Decode(doc, gadget, "gadget.toml");
  EXPECT_EQ(gadget.length, 2.0);  // an integer literal is a valid real
  EXPECT_EQ(gadget.count, 7);
  EXPECT_EQ(gadget.weights, (std::vector<double>{0.0, 4.5}));
  EXPECT_FALSE(gadget.mass.has_value());
  EXPECT_TRUE(gadget.enabled);
}

TEST(IoSchemaDecode, NamesFileLineAndKeyOfEachProblem) {
  InputError type = DecodeError("count = 2\nenabled = \"yes\"\n");
  EXPECT_EQ(type.source(), "gadget.toml:2");
  EXPECT_EQ(type.where(), "enabled");
  EXPECT_EQ(type.reason(), "expected true or false, got a string");

  InputError range = DecodeError("\n\ncount = 11\n");
  EXPECT_EQ(range.source(), "gadget.toml:3");
  EXPECT_EQ(range.reason(), "must be [1, 10], got 11");

  InputError element = DecodeError("weights = [1.0, -2.0]\n");
  EXPECT_EQ(element.where(), "weights[1]");
  EXPECT_EQ(element.reason(), "must be >= 0, got -2");

  InputError non_finite = DecodeError("[size]\nlength = -inf\n");
  EXPECT_EQ(non_finite.where(), "size.length");
  EXPECT_EQ(non_finite.reason(), "must be finite, got -inf");

  InputError unknown = DecodeError("[size]\nlenght = 1.0\n");
  EXPECT_EQ(unknown.where(), "size.lenght");
  EXPECT_EQ(unknown.reason(), "unknown key (did you mean 'size.length'?)");

  InputError missing = DecodeError("count = 2\n", {"mass"});
  EXPECT_EQ(missing.source(), "gadget.toml");
  EXPECT_EQ(missing.where(), "mass");
  EXPECT_EQ(missing.reason(), "required key is missing");
  EXPECT_EQ(std::string(missing.what()), "gadget.toml: mass: required key is missing");
}

TEST(IoSchemaEncode, WritesEveryKeyButAnUnsetOptional) {
  Gadget gadget;
  toml::table table = GadgetSchema().Encode(gadget);
  EXPECT_EQ(table.at_path("size.length").value<double>(), 1.5);
  EXPECT_FALSE(table.at_path("mass"));
  gadget.mass = 4.0;
  table = GadgetSchema().Encode(gadget);
  EXPECT_EQ(table.at_path("mass").value<double>(), 4.0);
  // And it decodes back to the same values.
  Gadget back;
  back.count = 9;
  GadgetSchema().Decode(table, back, "encoded");
  EXPECT_EQ(back.mass, gadget.mass);
  EXPECT_EQ(back.count, gadget.count);
  EXPECT_EQ(back.weights, gadget.weights);
}

TEST(IoSchemaReference, ListsEachKeyWithUnitDefaultAndRange) {
  const std::string reference = GadgetSchema().Reference(Gadget{});
  EXPECT_NE(reference.find("| `size.length` | real | m | `1.5` | > 0 | Length. |"),
            std::string::npos)
      << reference;
  EXPECT_NE(reference.find("| `mass` | real | kg | `(inherited)` | > 0 | Mass. |"),
            std::string::npos);
  EXPECT_NE(reference.find("| `weights` | real list | kg | `[1, 2]` | each >= 0 | Weights. |"),
            std::string::npos);
}

// --- Mounted sections and rules -------------------------------------------------------------

struct Spring {
  double stiffness = 2.0;
  std::vector<double> layers = {1.0, 2.0};
};

struct Rig {
  double mass = 3.0;
  Spring spring;
};

Schema<Spring> SpringSchema() {
  Schema<Spring> s;
  s.Real(
      "stiffness", "N/m", Range::Positive(), "k.",
      [](Spring & sp) -> auto& { return sp.stiffness; });
  s.RealList(
      "layers", "N/m", Range::NonNegative(), "Layer stiffnesses.",
      [](Spring & sp) -> auto& { return sp.layers; });
  s.AddRule("two layers", {"layers"}, [](const Spring& sp, const std::string& source) {
    if (sp.layers.size() != 2) throw InputError(source, "spring.layers", "expected 2 values");
  });
  return s;
}

Schema<Rig> RigSchema(const Schema<Spring>& spring) {
  Schema<Rig> s;
  s.Real(
      "mass", "kg", Range::Positive(), "m.", [](Rig & r) -> auto& { return r.mass; });
  s.Mount<Spring>(
      "spring.", spring, [](Rig & r) -> auto& { return r.spring; });
  s.AddRule("mass against stiffness", {"mass", "spring.stiffness"},
            [](const Rig& r, const std::string& source) {
              if (r.mass > r.spring.stiffness) throw InputError(source, "mass", "too heavy");
            });
  return s;
}

TEST(IoSchemaMount, DecodesEncodesAndNamesTheFullKey) {
  const Schema<Spring> spring = SpringSchema();
  const Schema<Rig> schema = RigSchema(spring);
  ASSERT_NE(schema.Find("spring.stiffness"), nullptr);
  EXPECT_EQ(schema.Find("spring.stiffness")->unit, "N/m");
  Rig rig;
  schema.Decode(toml::parse("mass = 1.5\n[spring]\nstiffness = 7.0\n"), rig, "rig.toml");
  EXPECT_EQ(rig.mass, 1.5);
  EXPECT_EQ(rig.spring.stiffness, 7.0);
  const toml::table encoded = schema.Encode(rig);
  EXPECT_EQ(encoded.at_path("spring.stiffness").value<double>(), 7.0);
  EXPECT_EQ(encoded.at_path("spring.layers").as_array()->size(), 2u);
  try {
    Rig bad;
    schema.Decode(toml::parse("[spring]\nstiffness = -1.0\n"), bad, "rig.toml");
    ADD_FAILURE() << "a negative stiffness was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "spring.stiffness");
  }
}

TEST(IoSchemaMount, RulesRunInOrderAndOnlyForTheKeysTheyRead) {
  const Schema<Spring> spring = SpringSchema();
  const Schema<Rig> schema = RigSchema(spring);
  ASSERT_EQ(schema.rules().size(), 2u);
  EXPECT_EQ(schema.rules()[0].keys, std::vector<std::string>{"spring.layers"});
  Rig rig;
  rig.spring.layers = {1.0};
  rig.mass = 10.0;  // breaks both rules; the mounted one is declared first
  EXPECT_THROW(schema.CheckRules(rig, "rig.toml"), InputError);
  try {
    schema.CheckRules(rig, "rig.toml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "spring.layers");
  }
  try {
    schema.CheckRulesFor(rig, {"spring.stiffness"}, "rig.toml");
    ADD_FAILURE() << "the mass rule reads spring.stiffness";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "mass");
  }
  EXPECT_THROW(schema.CheckRulesFor(rig, {"spring.layers[0]"}, "rig.toml"), InputError);
  rig.mass = 1.0;
  EXPECT_NO_THROW(schema.CheckRulesFor(rig, {"mass", "spring.stiffness"}, "rig.toml"));
}

TEST(IoSchemaMount, RealSlotsReachMountedRealsAndListElements) {
  const Schema<Spring> spring = SpringSchema();
  const Schema<Rig> schema = RigSchema(spring);
  Rig rig;
  const auto element = schema.FindReal("spring.layers[1]");
  ASSERT_TRUE(element);
  element->Set(rig, 5.0, "spec.toml");
  EXPECT_EQ(rig.spring.layers[1], 5.0);
  EXPECT_EQ(schema.FindReal("spring.layers[2]")->In(rig), nullptr);
  EXPECT_EQ(schema.FindReal("spring.layers")->In(rig), nullptr);  // a list is not one real
  EXPECT_EQ(schema.FindReal("mass[0]")->In(rig), nullptr);
  EXPECT_THROW(element->Set(rig, -1.0, "spec.toml"), InputError);
  EXPECT_THROW(element->Set(rig, kNan, "spec.toml"), InputError);
}

TEST(IoSchemaStats, DecodeEncodeAndSetByPathAreCounted) {
  const Schema<Spring> spring = SpringSchema();
  const long decodes = schema_stats().decodes, encodes = schema_stats().encodes;
  const long parses = schema_stats().parses;
  Spring s;
  toml::table doc = spring.Encode(s);
  SetByPath(doc, "stiffness", "4.0");
  spring.Decode(doc, s, "x.toml");
  EXPECT_EQ(schema_stats().decodes, decodes + 1);
  EXPECT_EQ(schema_stats().encodes, encodes + 1);
  EXPECT_EQ(schema_stats().parses, parses + 1);
}

}  // namespace
}  // namespace wt
