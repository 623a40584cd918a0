// CalibrationProblem's evaluations edit typed fields of the case loaded at construction: the
// same case as writing the values as TOML text and loading it again, and no TOML work at all.
#include "core/problem.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/schema.h"
#include "calibration/twin_support.h"
#include "model/case_io.h"

namespace wt::calib {
namespace {

// Three model parameters of different kinds (a real, a real-list element, a defect value) and
// the clock offset: the twin set-up of twin_test.cc at a few points inside the bounds.
CalibrationSpec SmallSpec() {
  const std::vector<twin::Free> free = {
      {twin::kPadStiffness, twin::kTruePadStiffness, 120e6, 60e6, 300e6},
      {twin::kBallastStiffness, twin::kTrueBallastStiffness, 150e6, 60e6, 400e6},
      {twin::kDepth, twin::kTrueDepth, 0.0009, 0.0005, 0.002}};
  OptimizerSettings settings;
  settings.threads = 1;
  return twin::TwinSpec("problem-test", free, true, 0.0, settings);
}

std::vector<std::vector<double>> SomePoints(const CalibrationProblem& problem) {
  std::vector<std::vector<double>> points = {problem.InitialPoint()};
  for (double fraction : {0.1, 0.37, 0.9}) {
    std::vector<double> u;
    for (const ParameterInfo& p : problem.parameters())
      u.push_back(p.lower + fraction * (p.upper - p.lower));
    points.push_back(u);
  }
  return points;
}

TEST(CalibrationProblemCase, TypedEditsGiveTheCaseTheTomlPathGives) {
  const CalibrationProblem problem(SmallSpec());
  for (const std::vector<double>& u : SomePoints(problem)) {
    const Case typed = problem.CaseAt(u);
    const Case decoded = CaseFromToml(problem.CaseTableAt(u), problem.spec().base_case);
    // Shortest round-trip text of every field: equal text is equal bits.
    EXPECT_EQ(CaseToToml(typed), CaseToToml(decoded));
    EXPECT_EQ(typed.track.support.pad_stiffness, decoded.track.support.pad_stiffness);
    EXPECT_EQ(typed.track.support.ballast_stiffness, decoded.track.support.ballast_stiffness);
    EXPECT_EQ(typed.wheel.defect.depth, decoded.wheel.defect.depth);
    EXPECT_EQ(typed.track.support.pad_stiffness, problem.ToPhysical(0, u[0]));
  }
}

TEST(CalibrationProblemCase, EvaluationsDoNoTomlEncodingOrDecoding) {
  const CalibrationProblem problem(SmallSpec());
  const std::vector<std::vector<double>> points = SomePoints(problem);
  std::vector<double> r(problem.num_residuals());
  std::vector<double> jacobian(r.size() * problem.num_parameters());
  const long decodes = schema_stats().decodes, encodes = schema_stats().encodes;
  const long parses = schema_stats().parses;
  std::string error;
  for (size_t k = 0; k + 1 < points.size(); ++k)
    ASSERT_TRUE(problem.Residuals(points[k], r, &error)) << error;
  ASSERT_TRUE(problem.Jacobian(points[0], r, jacobian, &error)) << error;
  EXPECT_EQ(schema_stats().decodes, decodes);
  EXPECT_EQ(schema_stats().encodes, encodes);
  EXPECT_EQ(schema_stats().parses, parses);
  // The counters do count: the TOML path of the same case decodes it.
  CaseFromToml(problem.CaseTableAt(points[0]), problem.spec().base_case);
  EXPECT_GT(schema_stats().decodes, decodes);
}

TEST(CalibrationProblemCase, AnEditBreakingARuleFailsTheEvaluationWithTheRulesMessage) {
  // A flat depth at R/10 passes its own range (> 0) but not the wheel's rule.
  CalibrationSpec spec = SmallSpec();
  spec.parameters[2].upper = 0.06;
  const CalibrationProblem problem(spec);
  std::vector<double> u = problem.InitialPoint();
  u[2] = problem.ToScaled(2, 0.05);
  std::vector<double> r(problem.num_residuals());
  std::string error;
  EXPECT_FALSE(problem.Residuals(u, r, &error));
  EXPECT_NE(error.find("wheel.defect.depth"), std::string::npos) << error;
  EXPECT_NE(error.find("is not below R/10"), std::string::npos) << error;
}

}  // namespace
}  // namespace wt::calib
