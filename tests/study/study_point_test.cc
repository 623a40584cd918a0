// A journal line read back on --resume (study/study_point.h): the lines RunStudyPoint writes are
// taken as they are; anything else (a hand-edited or foreign file) is one InputError naming the
// file and line, never a crash or a row with a point that is not a whole number.
#include "study/study_point.h"

#include <gtest/gtest.h>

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
           R"({"status":"ok","summary":{}})",               // no point
           R"({"point":-1,"status":"failed"})",             // not a whole number
           R"({"point":1.5,"status":"failed"})",            // nor this
           R"({"point":"2","status":"failed"})",            // text
           R"({"point":2,"status":7})",                     // status not text
           R"({"point":2,"status":"ok"})",                  // ok without its summary
           R"({"point":2,"status":"ok","summary":[1,2]})",  // a summary that is no object
           R"([{"point":2,"status":"ok"}])",                // not an object
           R"({"point":2,"status":"ok","summ)",             // cut short
           "",                                              // empty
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

}  // namespace
}  // namespace wt
