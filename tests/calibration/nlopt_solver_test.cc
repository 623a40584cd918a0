// The NLopt adapter on closed-form objectives (MinimiseWithNlopt): convergence of the local
// methods, global methods on a multi-modal function, failed evaluations, exceptions, Ctrl-C,
// seeds, progress lines. SolveWithNlopt only wraps a CalibrationProblem around the same core.
#include "nlopt/nlopt_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/interrupt.h"

namespace wt::calib {
namespace {

OptimizerSettings Settings(Method method, int max_evaluations = 2000, double ftol = 1e-10) {
  OptimizerSettings s;
  s.method = method;
  s.max_evaluations = max_evaluations;
  s.relative_tolerance = ftol;
  s.seed = 1;
  return s;
}

NloptOptions Quiet() {
  NloptOptions o;
  o.quiet = true;
  return o;
}

void Print(const char* test, const SolverOutcome& r, double error) {
  std::printf("[%s] %s | error %.3g\n", test, r.brief_report.c_str(), error);
}

// 1 + 0.5 sum w_i (u_i - c_i)^2: minimum 1 at c. The constant makes ftol_rel meaningful
// (a relative tolerance on a cost that tends to 0 is never met before roundoff).
const std::vector<double> kCentre = {1.5, -2.0, 0.7};
const std::vector<double> kWeight = {1.0, 4.0, 0.25};
bool Quadratic(std::span<const double> u, double* cost, std::string*) {
  double f = 1.0;
  for (size_t i = 0; i < u.size(); ++i) f += 0.5 * kWeight[i] * std::pow(u[i] - kCentre[i], 2);
  *cost = f;
  return true;
}

bool Rosenbrock(std::span<const double> u, double* cost, std::string*) {
  *cost = 100.0 * std::pow(u[1] - u[0] * u[0], 2) + std::pow(1.0 - u[0], 2);
  return true;
}

// Rastrigin in 2-D, shifted so that the global minimum (0) is at kShift, neither at the centre
// of the box nor on DIRECT's first trisection points. Every other local minimum is >= ~1.
const std::vector<double> kShift = {0.37, -0.61};
bool Rastrigin(std::span<const double> u, double* cost, std::string*) {
  double f = 20.0;
  for (int i = 0; i < 2; ++i) {
    const double z = u[i] - kShift[i];
    f += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
  }
  *cost = f;
  return true;
}

double MaxAbsError(const std::vector<double>& u, const std::vector<double>& expected) {
  double e = 0.0;
  for (size_t i = 0; i < u.size(); ++i) e = std::max(e, std::abs(u[i] - expected[i]));
  return e;
}

bool BitIdentical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// ftol_rel = 1e-10 on a cost whose minimum is 1: a method stops once a step lowers the cost by
// less than ~1e-10, i.e. (curvature w >= 0.25) within |du| ~ sqrt(2e-10 / 0.25) ~ 3e-5 of the
// minimum for a model-based method. Simplex methods stop on their own spread test, which is
// looser; 1e-3 in u (a cost error of at most 0.5 * 4 * 1e-6 = 2e-6) is what every method must
// meet, and BOBYQA (exact on a quadratic) must meet 1e-6.
TEST(NloptSolver, LocalMethodsReachTheMinimumOfAShiftedQuadratic) {
  const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead}) {
    SCOPED_TRACE(NloptMethodName(m));
    const SolverOutcome r =
        MinimiseWithNlopt(Quadratic, lower, upper, {"a", "b", "c"}, u0, Settings(m), Quiet());
    const double error = MaxAbsError(r.u, kCentre);
    Print("quadratic", r, error);
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_NE(r.termination, "NLOPT_MAXEVAL_REACHED");  // converged, not out of budget
    EXPECT_LT(error, m == Method::kBobyqa ? 1e-6 : 1e-3);
    EXPECT_NEAR(r.cost, 1.0, 2e-6);
    EXPECT_EQ(r.evaluations, r.iterations);
    ASSERT_EQ(r.cost_history.size(), static_cast<size_t>(r.iterations));
    EXPECT_EQ(r.cost_history.back(), r.cost);
    for (size_t k = 1; k < r.cost_history.size(); ++k)
      EXPECT_LE(r.cost_history[k], r.cost_history[k - 1]);
  }
}

// Rosenbrock's banana valley from the classic start (-1.2, 1). The cost tends to 0, so the
// relative tolerance only ends the run near roundoff; 1e-4 in u is a cost of ~1e-8.
TEST(NloptSolver, BobyqaAndSbplxSolveRosenbrock) {
  const std::vector<double> lower = {-2.0, -2.0}, upper = {2.0, 3.0}, u0 = {-1.2, 1.0};
  for (Method m : {Method::kBobyqa, Method::kSbplx}) {
    SCOPED_TRACE(NloptMethodName(m));
    const SolverOutcome r =
        MinimiseWithNlopt(Rosenbrock, lower, upper, {}, u0, Settings(m, 5000, 1e-12), Quiet());
    const double error = MaxAbsError(r.u, {1.0, 1.0});
    Print("rosenbrock", r, error);
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_LT(error, 1e-4);
    EXPECT_LT(r.cost, 1e-8);
  }
}

// From a poor start (near a corner of the box, in the basin of a local minimum with cost ~32),
// BOBYQA alone stays in a local minimum; each global method finds the global one. Every
// non-global local minimum of Rastrigin costs >= 0.99 (the nearest, at distance ~1), so
// cost < 0.9 means the global basin was found, and cost < 1e-2 (|du| < ~7e-3, the curvature
// being 2 + 40 pi^2 per coordinate) that it was also refined. DIRECT-L, CRS2 and MLSL do both
// in 3000 evaluations; ISRES is much slower: it needs ~10^4 to reach the basin reliably (at
// 3000 its best is 0.15-0.85 over seeds 1-6) and does not always refine it.
TEST(NloptSolver, GlobalMethodsFindTheGlobalMinimumOfRastrigin) {
  const std::vector<double> lower(2, -5.12), upper(2, 5.12), u0 = {4.4, -4.6};
  {
    const SolverOutcome r =
        MinimiseWithNlopt(Rastrigin, lower, upper, {}, u0, Settings(Method::kBobyqa), Quiet());
    Print("rastrigin", r, MaxAbsError(r.u, kShift));
    EXPECT_TRUE(r.success);
    EXPECT_GT(r.cost, 1.0);  // a local minimum
  }
  for (Method m : {Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    const bool isres = m == Method::kIsres;
    const int budget = isres ? 10000 : 3000;
    const SolverOutcome r =
        MinimiseWithNlopt(Rastrigin, lower, upper, {}, u0, Settings(m, budget, 1e-10), Quiet());
    const double error = MaxAbsError(r.u, kShift);
    Print("rastrigin", r, error);
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_EQ(r.termination, "NLOPT_MAXEVAL_REACHED");  // global methods use their budget
    EXPECT_EQ(r.iterations, budget);
    EXPECT_LT(r.cost, isres ? 0.9 : 1e-2);
    EXPECT_LT(error, isres ? 0.1 : 1e-2);
  }
}

// The stochastic methods (CRS2, ISRES) for more seeds than the default: not a lucky seed.
// (DIRECT-L and MLSL with its Sobol sequence do not depend on the seed.)
TEST(NloptSolver, StochasticGlobalMethodsSucceedForSeveralSeeds) {
  const std::vector<double> lower(2, -5.12), upper(2, 5.12), u0 = {4.4, -4.6};
  for (Method m : {Method::kCrs2, Method::kIsres}) {
    for (int seed = 2; seed <= 6; ++seed) {
      SCOPED_TRACE(NloptMethodName(m) + " seed " + std::to_string(seed));
      const bool isres = m == Method::kIsres;
      OptimizerSettings s = Settings(m, isres ? 10000 : 1000, 1e-10);
      s.seed = seed;
      const SolverOutcome r = MinimiseWithNlopt(Rastrigin, lower, upper, {}, u0, s, Quiet());
      Print("rastrigin-seeds", r, MaxAbsError(r.u, kShift));
      EXPECT_LT(r.cost, isres ? 0.9 : 1e-2);
    }
  }
}

// A region where the "simulation" fails (u0 > 2.25), next to the minimum (u0 = 2, on the
// quadratic with centre moved): the failures get the penalty, are counted, and the run still
// converges to the minimum.
TEST(NloptSolver, FailedEvaluationsArePenalisedAndTheRunCompletes) {
  const std::vector<double> centre = {2.0, -1.0};
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead,
                   Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    long failures = 0;
    NloptObjective objective = [&](std::span<const double> u, double* cost, std::string* error) {
      if (u[0] > 2.25) {
        ++failures;
        *error = "diverged";
        return false;
      }
      *cost = 1.0 + 0.5 * (std::pow(u[0] - centre[0], 2) + std::pow(u[1] - centre[1], 2));
      return true;
    };
    const std::vector<double> lower(2, -5.0), upper(2, 5.0), u0 = {0.0, 0.0};
    const SolverOutcome r =
        MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(m, 3000, 1e-10), Quiet());
    const double error = MaxAbsError(r.u, centre);
    Print("failing-region", r, error);
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_GT(failures, 0);
    char counted[48];  // (not string concatenation: GCC 12 -O3 warns falsely, -Wrestrict)
    std::snprintf(counted, sizeof counted, "(%ld failed)", failures);
    EXPECT_NE(r.brief_report.find(counted), std::string::npos) << r.brief_report;
    EXPECT_LT(error, 2e-2);
    EXPECT_LE(r.u[0], 2.25);
    EXPECT_LT(r.cost, kNloptFailurePenalty);
  }
}

TEST(NloptSolver, EveryEvaluationFailingIsReportedNotCrashed) {
  NloptObjective objective = [](std::span<const double>, double*, std::string* error) {
    *error = "the solver diverged";
    return false;
  };
  const std::vector<double> lower(2, -1.0), upper(2, 1.0), u0 = {0.5, 3.0};  // u0[1] clamped
  for (Method m : {Method::kBobyqa, Method::kNelderMead, Method::kDirectL, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    const SolverOutcome r =
        MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(m, 100), Quiet());
    EXPECT_FALSE(r.success);
    EXPECT_TRUE(std::isnan(r.cost));
    EXPECT_EQ(r.u, (std::vector<double>{0.5, 1.0}));
    EXPECT_EQ(r.termination, "failure: every evaluation failed (first: the solver diverged)");
    EXPECT_GT(r.iterations, 0);
    EXPECT_LE(r.iterations, 100);
    for (double c : r.cost_history) EXPECT_EQ(c, kNloptFailurePenalty);
  }
}

// The C++ wrapper turns an exception in the objective into "nlopt failure"; the adapter keeps
// the original message and the best point before it.
TEST(NloptSolver, AnExceptionStopsTheRunWithItsOriginalMessage) {
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead,
                   Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    int calls = 0;
    NloptObjective objective = [&](std::span<const double> u, double* cost, std::string* e) {
      if (++calls == 8) throw std::runtime_error("boom");
      return Quadratic(u, cost, e);
    };
    const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
    const SolverOutcome r =
        MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(m), Quiet());
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.termination, "failure: boom");
    EXPECT_EQ(r.termination.find("nlopt failure"), std::string::npos);
    EXPECT_EQ(calls, 8);         // stopped at once
    EXPECT_EQ(r.iterations, 7);  // the throwing call did not count
    ASSERT_EQ(r.cost_history.size(), 7u);
    EXPECT_EQ(r.cost, r.cost_history.back());
    double check = NAN;
    Quadratic(r.u, &check, nullptr);
    EXPECT_EQ(check, r.cost);  // u and cost belong together
  }
}

TEST(NloptSolver, InterruptReturnsTheBestPointSoFar) {
  const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
  for (Method m : {Method::kBobyqa, Method::kNelderMead, Method::kCrs2, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    int calls = 0;
    NloptObjective objective = [&](std::span<const double> u, double* cost, std::string* e) {
      ++calls;
      return Quadratic(u, cost, e);
    };
    NloptOptions options = Quiet();
    options.interrupt_requested = [&] { return calls >= 12; };  // Ctrl-C after 12 evaluations
    const SolverOutcome r =
        MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(m), options);
    EXPECT_EQ(r.termination, "interrupted");
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.iterations, 12);
    EXPECT_EQ(calls, 12);
    EXPECT_EQ(r.cost, *std::min_element(r.cost_history.begin(), r.cost_history.end()));
    EXPECT_LT(r.cost, 1.0 + 0.5 * (1.5 * 1.5 + 4 * 2 * 2 + 0.25 * 0.7 * 0.7));  // < cost at u0
  }
  // A simulation that throws wt::Interrupted (the simulator polls the flag) is Ctrl-C too.
  int calls = 0;
  NloptObjective objective = [&](std::span<const double> u, double* cost, std::string* e) {
    if (++calls == 5) throw Interrupted();
    return Quadratic(u, cost, e);
  };
  const SolverOutcome r =
      MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(Method::kBobyqa), Quiet());
  EXPECT_EQ(r.termination, "interrupted");
  EXPECT_EQ(r.iterations, 4);
}

TEST(NloptSolver, TheSameSeedReproducesCrs2BitForBit) {
  const std::vector<double> lower(2, -5.12), upper(2, 5.12), u0 = {4.4, -4.6};
  auto run = [&](int seed) {
    OptimizerSettings s = Settings(Method::kCrs2, 400, 1e-10);
    s.seed = seed;
    return MinimiseWithNlopt(Rastrigin, lower, upper, {}, u0, s, Quiet());
  };
  const SolverOutcome a = run(7), b = run(7), c = run(8);
  EXPECT_TRUE(BitIdentical(a.u, b.u));
  EXPECT_TRUE(BitIdentical(a.cost_history, b.cost_history));
  EXPECT_EQ(std::memcmp(&a.cost, &b.cost, sizeof(double)), 0);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_FALSE(BitIdentical(a.cost_history, c.cost_history));
  EXPECT_FALSE(BitIdentical(a.u, c.u));
}

TEST(NloptSolver, ProgressLinesShowTheBestPointInPhysicalUnits) {
  std::ostringstream out;
  NloptOptions options;
  options.progress = &out;
  options.to_physical = [](int, double u) { return std::exp(u); };  // log-scaled parameters
  const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
  const SolverOutcome r = MinimiseWithNlopt(Quadratic, lower, upper, {"k", "c", "m"}, u0,
                                            Settings(Method::kBobyqa), options);
  const std::string text = out.str();
  // The first evaluation (at u0 = 0, physical 1) always improves on "nothing yet".
  EXPECT_EQ(text.rfind("nlopt bobyqa eval 1 cost 10.18625 best [k=1, c=1, m=1] t=0.0 s\n", 0), 0u)
      << text.substr(0, 200);
  EXPECT_NE(text.find(" s\n"), std::string::npos);
  // The last line is the brief report.
  EXPECT_NE(text.find(r.brief_report + "\n"), std::string::npos);
  EXPECT_EQ(r.brief_report.rfind("NLopt LN_BOBYQA: ", 0), 0u) << r.brief_report;
  // Failed evaluations are shown (the first few).
  std::ostringstream out2;
  options.progress = &out2;
  NloptObjective failing = [](std::span<const double> u, double* cost, std::string* error) {
    if (u[0] > 0.5) {
      *error = "no convergence";
      return false;
    }
    return Quadratic(u, cost, error);
  };
  MinimiseWithNlopt(failing, lower, upper, {"k", "c", "m"}, u0, Settings(Method::kBobyqa), options);
  EXPECT_NE(out2.str().find("failed: no convergence"), std::string::npos) << out2.str();
  // The heartbeat: with an interval of 0 s every evaluation prints a line.
  std::ostringstream out3;
  options.progress = &out3;
  options.progress_interval_s = 0.0;
  const SolverOutcome r3 = MinimiseWithNlopt(Quadratic, lower, upper, {"k", "c", "m"}, u0,
                                             Settings(Method::kBobyqa), options);
  int lines = 0;
  for (size_t at = out3.str().find("nlopt bobyqa eval "); at != std::string::npos;
       at = out3.str().find("nlopt bobyqa eval ", at + 1))
    ++lines;
  EXPECT_EQ(lines, r3.iterations);
}

TEST(NloptSolver, BoundsAreHonouredAndActiveBoundsReached) {
  // Minimum outside the box: the solution is on its boundary; no evaluation outside.
  const std::vector<double> centre = {7.0, -7.0, 0.5};
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead,
                   Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    int outside = 0;
    NloptObjective objective = [&](std::span<const double> u, double* cost, std::string*) {
      double f = 1.0;
      for (int i = 0; i < 3; ++i) {
        if (u[i] < -5.0 || u[i] > 5.0) ++outside;
        f += 0.5 * std::pow(u[i] - centre[i], 2);
      }
      *cost = f;
      return true;
    };
    const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
    const SolverOutcome r =
        MinimiseWithNlopt(objective, lower, upper, {}, u0, Settings(m, 3000), Quiet());
    const double error = MaxAbsError(r.u, {5.0, -5.0, 0.5});
    Print("active-bounds", r, error);
    EXPECT_EQ(outside, 0);
    EXPECT_TRUE(r.success) << r.termination;
    // ISRES (an evolution strategy) approaches a bound slowly: 0.17 after 3000 evaluations.
    EXPECT_LT(error, m == Method::kIsres ? 0.3 : 2e-2);
    EXPECT_LE(r.iterations, 3000);
  }
}

// A parameter with lower == upper (held fixed) is accepted by every method.
TEST(NloptSolver, AFixedParameterIsAllowed) {
  NloptObjective objective = [](std::span<const double> u, double* c, std::string*) {
    *c = 1.0 + std::pow(u[0] - 1.0, 2) + std::pow(u[1] - 2.0, 2) + std::pow(u[2] + 1.0, 2);
    return true;
  };
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead,
                   Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    const SolverOutcome r =
        MinimiseWithNlopt(objective, {-5.0, 0.5, -5.0}, {5.0, 0.5, 5.0}, {},
                          std::vector<double>{0.0, 0.5, 0.0}, Settings(m, 1000), Quiet());
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_EQ(r.u[1], 0.5);
    EXPECT_NEAR(r.cost, 3.25, m == Method::kIsres ? 2e-2 : 1e-6);
  }
}

// CRS2 evaluates its whole initial population (10 (n + 1) = 30 points here) before it looks at
// maxeval; the adapter's own cap makes max_evaluations exact for every method.
TEST(NloptSolver, MaxEvaluationsIsABudget) {
  const std::vector<double> lower(2, -5.12), upper(2, 5.12), u0 = {4.4, -4.6};
  for (Method m : {Method::kBobyqa, Method::kCobyla, Method::kSbplx, Method::kNelderMead,
                   Method::kDirectL, Method::kCrs2, Method::kIsres, Method::kMlsl}) {
    SCOPED_TRACE(NloptMethodName(m));
    const SolverOutcome r =
        MinimiseWithNlopt(Rastrigin, lower, upper, {}, u0, Settings(m, 37, 1e-15), Quiet());
    EXPECT_LE(r.iterations, 37);
    if (m == Method::kDirectL || m == Method::kCrs2 || m == Method::kIsres || m == Method::kMlsl) {
      EXPECT_EQ(r.iterations, 37);
      EXPECT_EQ(r.termination, "NLOPT_MAXEVAL_REACHED");
    }
    EXPECT_TRUE(r.success) << r.termination;  // a budget end is a usable result
  }
}

TEST(NloptSolver, NamesAndArgumentChecks) {
  EXPECT_EQ(NloptMethodName(Method::kBobyqa), "bobyqa");
  EXPECT_EQ(NloptMethodName(Method::kNelderMead), "neldermead");
  EXPECT_EQ(NloptMethodName(Method::kDirectL), "direct_l");
  EXPECT_EQ(NloptMethodName(Method::kMlsl), "mlsl");
  EXPECT_EQ(NloptMethodName(Method::kCeresLevenbergMarquardt), "ceres_lm");
  EXPECT_EQ(NloptAlgorithmName(Method::kMlsl), "G_MLSL_LDS+LN_BOBYQA");
  EXPECT_EQ(NloptAlgorithmName(Method::kCeresDogleg), "");
  const std::vector<double> lower(3, -5.0), upper(3, 5.0), u0(3, 0.0);
  EXPECT_THROW(MinimiseWithNlopt(Quadratic, lower, upper, {}, u0,
                                 Settings(Method::kCeresLevenbergMarquardt), Quiet()),
               std::invalid_argument);
  EXPECT_THROW(
      MinimiseWithNlopt(Quadratic, {-5.0, -5.0}, upper, {}, u0, Settings(Method::kBobyqa), Quiet()),
      std::invalid_argument);
  EXPECT_THROW(MinimiseWithNlopt(Quadratic, lower, {5.0, -6.0, 5.0}, {}, u0,
                                 Settings(Method::kBobyqa), Quiet()),
               std::invalid_argument);
  // No free parameter: one evaluation.
  const SolverOutcome r = MinimiseWithNlopt(
      [](std::span<const double>, double* c, std::string*) {
        *c = 2.0;
        return true;
      },
      {}, {}, {}, {}, Settings(Method::kBobyqa), Quiet());
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.cost, 2.0);
  EXPECT_EQ(r.iterations, 1);
}

}  // namespace
}  // namespace wt::calib
