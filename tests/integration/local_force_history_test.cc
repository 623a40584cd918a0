#include "integration/local_force_history.h"

#include <gtest/gtest.h>

#include <vector>

namespace wt {
namespace {

using LocalVector = LocalForceHistory::LocalVector;

LocalVector Values(std::initializer_list<double> values) {
  LocalVector v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// Sums of three O(100) numbers: round-off of a few 1e-14.
constexpr double kForceHistoryTolerance = 1e-12;

TEST(LocalForceHistory, ExtrapolatesAQuadraticExactly) {
  // f(n) = 5 + 3 n - 2 n^2 on DOF 7 and g(n) = -1 + n^2 on DOF 2, given in changing order.
  auto f = [](double n) { return 5 + 3 * n - 2 * n * n; };
  auto g = [](double n) { return -1 + n * n; };
  LocalForceHistory history;
  const std::vector<int> forward = {7, 2}, backward = {2, 7};
  history.Push(forward, Values({f(0), g(0)}));
  history.Push(backward, Values({g(1), f(1)}));
  history.Push(forward, Values({f(2), g(2)}));
  const std::vector<int> query = {2, 7};
  const LocalVector warm = history.Extrapolate(query);
  EXPECT_NEAR(warm(0), g(3), kForceHistoryTolerance);
  EXPECT_NEAR(warm(1), f(3), kForceHistoryTolerance);
  // One step later the oldest (n = 0) is gone and n = 1..3 predict n = 4.
  history.Push(forward, Values({f(3), g(3)}));
  EXPECT_NEAR(history.Extrapolate(query)(1), f(4), kForceHistoryTolerance);
  EXPECT_EQ(history.last_dofs(), forward);
  EXPECT_EQ(history.last_force()(0), f(3));
}

TEST(LocalForceHistory, FallsBackToTheStepsThatHadTheDof) {
  LocalForceHistory history;
  history.Push(std::vector<int>{1}, Values({10.0}));
  history.Push(std::vector<int>{1, 2}, Values({12.0, 4.0}));
  history.Push(std::vector<int>{1, 2, 3}, Values({15.0, 5.0, 9.0}));
  const LocalVector warm = history.Extrapolate(std::vector<int>{1, 2, 3, 4});
  EXPECT_NEAR(warm(0), 3 * (15.0 - 12.0) + 10.0, kForceHistoryTolerance);  // three steps: quadratic
  EXPECT_NEAR(warm(1), 2 * 5.0 - 4.0, kForceHistoryTolerance);             // two: linear
  EXPECT_EQ(warm(2), 9.0);                                                 // one: the last value
  EXPECT_EQ(warm(3), 0.0);                                                 // new: no force
  // A DOF missing from the middle step has only its last value (the steps must be consecutive).
  history.Push(std::vector<int>{2}, Values({6.0}));
  history.Push(std::vector<int>{1, 2}, Values({20.0, 7.0}));
  EXPECT_EQ(history.Extrapolate(std::vector<int>{1})(0), 20.0);
  history.Clear();
  EXPECT_EQ(history.Extrapolate(std::vector<int>{1, 2})(1), 0.0);
  EXPECT_TRUE(history.last_dofs().empty());
}

}  // namespace
}  // namespace wt
