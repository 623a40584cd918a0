// A journal line read back on --resume (study/study_point.h): the lines RunStudyPoint writes are
// taken as they are; anything else (a hand-edited or foreign file) is one InputError naming the
// file and line, never a crash or a row with a point that is not a whole number.
#include "study/study_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/errors.h"

namespace wt {
namespace {

const char kWhere[] = "runs/s.progress/points.jsonl:3";

TEST(StudyPointLine, TheLinesAStudyWritesAreTaken) {
  const nlohmann::json ok = ParseStudyPointLine(
      R"({"point":4,"status":"ok","summary":{"peak":{"contact_force_N":1.5e5}},"wall_s":0.1})",
      kWhere);
  EXPECT_EQ(ok.at("point").get<size_t>(), 4u);
  EXPECT_EQ(ok.at("summary").at("peak").at("contact_force_N").get<double>(), 1.5e5);
  const nlohmann::json failed =
      ParseStudyPointLine(R"({"point":0,"status":"failed","error":"diverged"})", kWhere);
  EXPECT_EQ(failed.at("status"), "failed");
}

TEST(StudyPointLine, AnythingElseIsOneErrorNamingTheFileAndLine) {
  for (const char* line : {
           R"({"status":"ok","summary":{}})",                // no point
           R"({"point":-1,"status":"failed"})",              // not a whole number
           R"({"point":1.5,"status":"failed"})",             // nor this
           R"({"point":"2","status":"failed"})",             // text
           R"({"point":2,"status":7})",                      // status not text
           R"({"point":2,"status":"ok"})",                   // ok without its summary
           R"({"point":2,"status":"ok","summary":[1,2]})",   // a summary that is no object
           R"([{"point":2,"status":"ok"}])",                 // not an object
           R"({"point":2,"status":"ok","summ)",              // cut short
           "",                                               // empty
           R"({"point":2,"status":"not run"})",              // never journaled
           R"({"point":2,"status":"failed","error":5})",     // an error that is no text
           R"({"point":2,"status":"failed","wall_s":"x"})",  // nor a number
           R"({"point":2,"status":"failed","summary":5})",   // a summary that is no object
       }) {
    try {
      ParseStudyPointLine(line, kWhere);
      ADD_FAILURE() << "taken: " << line;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), kWhere) << line;
      EXPECT_EQ(e.where(), "--resume") << line;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << line;
    }
  }
}

TEST(StudyPointLine, ALineNestedDeeperThanAnyWheeltrackWritesIsRefused) {
  std::string deep = "1";
  for (int level = 0; level < 17; ++level) deep = R"({"a":)" + deep + "}";
  const std::string line = R"({"point":0,"status":"ok","summary":)" + deep + "}";
  EXPECT_THROW(ParseStudyPointLine(line, kWhere), InputError);
  std::string fits = "1";
  for (int level = 0; level < 16; ++level) fits = R"({"a":)" + fits + "}";
  EXPECT_NO_THROW(
      ParseStudyPointLine(R"({"point":0,"status":"ok","summary":)" + fits + "}", kWhere));
}

// Contact losses that are not {start_s, end_s} objects count for nothing, not an exception.
TEST(ScalarOutputs, MalformedContactLossesAddNothing) {
  const nlohmann::json summary = nlohmann::json::parse(
      R"({"contact_loss":[{"start_s":0.1,"end_s":0.3},7,{"start_s":"x","end_s":1},{}]})");
  double total = NAN;
  for (const auto& [name, value] : ScalarOutputs(summary))
    if (name == "contact_loss.total_s") total = value;
  EXPECT_DOUBLE_EQ(total, 0.2);
}

}  // namespace
}  // namespace wt
