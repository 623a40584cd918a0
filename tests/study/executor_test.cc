// The thread executor (study/executor.h): every task's result once, in any order, and a sink
// that throws stops the handing out and leaves Map with its exception (no std::terminate).
#include "study/executor.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace wt {
namespace {

TEST(StudyExecutor, EveryResultOnceAndASecondMapWorks) {
  auto executor = MakeThreadExecutor([](const std::string& r) { return r + "!"; }, 3);
  std::vector<std::string> requests;
  for (int i = 0; i < 100; ++i) requests.push_back(std::to_string(i));
  for (int round = 0; round < 2; ++round) {
    std::multiset<size_t> seen;
    const size_t n = executor->Map(requests, [&](size_t task, std::string&& result) {
      EXPECT_EQ(result, requests[task] + "!");
      seen.insert(task);
    });
    EXPECT_EQ(n, requests.size());
    EXPECT_EQ(seen.size(), requests.size());
    EXPECT_EQ(std::set<size_t>(seen.begin(), seen.end()).size(), requests.size());
  }
  EXPECT_EQ(executor->Map({}, [](size_t, std::string&&) { FAIL(); }), 0u);
}

TEST(StudyExecutor, ASinkThatThrowsLeavesMapWithItsException) {
  auto executor = MakeThreadExecutor([](const std::string& r) { return r; }, 2);
  const std::vector<std::string> requests(1000, "x");
  size_t calls = 0;
  EXPECT_THROW(executor->Map(requests,
                             [&](size_t, std::string&&) {
                               if (++calls == 3) throw std::runtime_error("disk full");
                             }),
               std::runtime_error);
  EXPECT_EQ(calls, 3u);  // the sink is not called after it threw
  // The executor is usable again.
  EXPECT_EQ(executor->Map(std::vector<std::string>(5, "y"), [](size_t, std::string&&) {}), 5u);
}

}  // namespace
}  // namespace wt
