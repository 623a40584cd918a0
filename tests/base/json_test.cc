// The JSON helpers of base/json.h: the script-safe text (every character that could end or
// disturb the <script> element the report embeds it in is escaped, and the text reads back to
// the same value), the null-safe accessors and the TOML conversion.
#include "base/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace wt {
namespace {

TEST(DumpScriptSafe, EscapesEveryCharacterThatCouldEndTheScriptElement) {
  Json j = Json::object();
  const std::string text = "</script><!-- a & b --> http://x.invalid/ \u2028\u2029 \"q\" \\ \n";
  j["text"] = text;
  j["</script>"] = Json::array({1, 2.5, NAN});
  const std::string dumped = DumpScriptSafe(j);
  for (const char* forbidden : {"<", ">", "&", "//", "\u2028", "\u2029", "\n"})
    EXPECT_EQ(dumped.find(forbidden), std::string::npos) << forbidden << " in " << dumped;
  EXPECT_NE(dumped.find("\\u003c\\/script\\u003e"), std::string::npos) << dumped;
  EXPECT_NE(dumped.find("\\u2028\\u2029"), std::string::npos) << dumped;
  EXPECT_NE(dumped.find("[1,2.5,null]"), std::string::npos) << dumped;  // NaN: null
  const Json back = Json::parse(dumped);
  EXPECT_EQ(back["text"].get<std::string>(), text);
  EXPECT_EQ(back["</script>"][1].get<double>(), 2.5);
}

TEST(DumpScriptSafe, ReplacesInvalidUtf8InsteadOfThrowing) {
  const Json j = std::string("caf\xE9");                // Latin-1, not UTF-8
  EXPECT_EQ(DumpScriptSafe(j), "\"caf\xEF\xBF\xBD\"");  // U+FFFD
}

TEST(JsonAccessors, GiveTheFallbackForMissingOrMistypedValues) {
  const Json j = Json::parse(R"({"n": 2, "s": "x", "a": [1, 2], "o": {"k": 3}})");
  EXPECT_EQ(JsonNumberOr(JsonMember(j, "n"), -1), 2.0);
  EXPECT_EQ(JsonNumberOr(JsonMember(j, "s"), -1), -1.0);
  EXPECT_EQ(JsonNumberOr(JsonMember(JsonMember(j, "o"), "k"), -1), 3.0);
  EXPECT_EQ(JsonNumberOr(JsonMember(JsonMember(j, "n"), "k"), -1), -1.0);  // not an object
  EXPECT_EQ(JsonStringOr(JsonMember(j, "s"), "?"), "x");
  EXPECT_EQ(JsonStringOr(JsonMember(j, "missing"), "?"), "?");
  EXPECT_EQ(JsonItems(JsonMember(j, "a")).size(), 2u);
  EXPECT_TRUE(JsonItems(JsonMember(j, "o")).empty());
}

TEST(TomlToJson, KeepsTypesAndNesting) {
  const toml::table doc = toml::parse(R"(
    name = "paper"
    speed = 60.0
    count = 3
    on = true
    list = [1.5, 2]
    [wheel]
    radius = 0.46
  )");
  const Json j = TomlToJson(doc);
  EXPECT_EQ(j["name"], "paper");
  EXPECT_TRUE(j["speed"].is_number_float());
  EXPECT_EQ(j["speed"].get<double>(), 60.0);
  EXPECT_TRUE(j["count"].is_number_integer());
  EXPECT_EQ(j["count"].get<int>(), 3);
  EXPECT_TRUE(j["on"].get<bool>());
  EXPECT_EQ(j["list"].dump(), "[1.5,2]");
  EXPECT_EQ(j["wheel"]["radius"].get<double>(), 0.46);
}

}  // namespace
}  // namespace wt
