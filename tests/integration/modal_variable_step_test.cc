// The modal solver's variable step (ModalTrapezoidalOptions::max_step_factor) on a small system
// whose local force is a smooth spring with a hinted event (SmoothUntil): the long steps stay on
// the fine grid and never step over the hint, the caller's span limit holds, a caller that never
// allows long steps gets the fixed step bit for bit, and the long steps agree with the fixed
// step to the trapezoidal rule's O(h^2).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "integration/chain_assembly.h"  // tests/integration
#include "integration/modal_trapezoidal.h"

namespace wt {
namespace {

// A spring-damper between DOF a (modal block) and DOF b (physical) with a slowly moving rest
// length (the wheel's smooth excitation): force k gap + c gap', gap = u_b - u_a + offset(t).
// SmoothUntil: smooth up to `event` (then no hint: fine steps).
class HintedSpring final : public LocalNonlinearity {
 public:
  HintedSpring(int a, int b, double event) : dofs_{a, b}, event_(event) {}
  std::vector<int> PotentialDofs() const override { return dofs_; }
  void BeginStep(double t) override { offset_ = 2e-6 * std::sin(2 * 3.14159265358979 * 10 * t); }
  std::span<const int> dofs() const override { return {dofs_.data(), dofs_.size()}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    const double f = kStiffness * (u(1) - u(0) + offset_) + kDamping * (v(1) - v(0));
    if (force) *force = (LocalVector(2) << f, -f).finished();
    if (dforce_du)
      *dforce_du =
          (LocalMatrix(2, 2) << -kStiffness, kStiffness, kStiffness, -kStiffness).finished();
    if (dforce_dv)
      *dforce_dv = (LocalMatrix(2, 2) << -kDamping, kDamping, kDamping, -kDamping).finished();
  }
  void AcceptStep() override {}
  double SmoothUntil(double t) const override { return t < event_ ? event_ : t; }
  static constexpr double kStiffness = 5e7, kDamping = 2e3;

 private:
  std::vector<int> dofs_;
  double event_, offset_ = 0.0;
};

// A 5-DOF chain to ground (the modal block) and a 50 kg mass on its DOF 2 through the spring.
struct VariableStepModel {
  SecondOrderSystem system;
  Eigen::VectorXd static_state;
  std::shared_ptr<const ComplexModes> modes;
};

VariableStepModel MakeModel() {
  const int n = 6;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n), c = m, k = m;
  for (int i = 0; i < 5; ++i) m(i, i) = 10.0 + 2.0 * i;
  m(5, 5) = 50.0;
  for (int i = 0; i < 5; ++i) test::AddLink(k, i, i - 1, 2e7 * (1 + 0.5 * i));
  for (int i = 0; i < 5; ++i) test::AddLink(c, i, i - 1, 2e3);
  k(5, 5) = 1.0;
  VariableStepModel model;
  model.system.mass = m.sparseView();
  model.system.damping = c.sparseView();
  model.system.stiffness = k.sparseView();
  model.system.constant_load = Eigen::VectorXd::Zero(n);
  model.system.constant_load(5) = 50.0 * 9.81;
  Eigen::MatrixXd total = k;
  test::AddLink(total, 2, 5, HintedSpring::kStiffness);
  model.static_state = total.ldlt().solve(model.system.constant_load);
  ComplexModesOptions mode_options;
  mode_options.cutoff_hz = 1e7;  // every mode
  mode_options.basis_factor = 1.0;
  model.modes = std::make_shared<const ComplexModes>(
      model.system.mass.topLeftCorner(5, 5), model.system.damping.topLeftCorner(5, 5),
      model.system.stiffness.topLeftCorner(5, 5), mode_options);
  return model;
}

constexpr double kDt = 1e-5;
constexpr long kSteps = 20000;  // 0.2 s
constexpr double kEvent = 0.1234;

struct History {
  std::vector<double> time, u5;  // after each Step
  std::vector<int> span;
};

// `limit` > 0: LimitNextSpan(min(limit, steps left)) before each step; 0: never called.
History Integrate(const VariableStepModel& model, int max_step_factor, long limit) {
  HintedSpring spring(2, 5, kEvent);
  ModalTrapezoidalOptions options;
  options.time_step = kDt;
  options.newton.tolerance = 1e-13;
  options.max_step_factor = max_step_factor;
  ModalTrapezoidal modal(model.system, 5, model.modes, &spring, options);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  const std::vector<int> motion = {5};
  modal.Observe({}, motion);
  modal.Initialize(0.0, model.static_state, zero, zero);
  History run;
  for (long step = 0; step < kSteps;) {
    if (limit > 0) modal.LimitNextSpan(std::min(limit, kSteps - step));
    modal.Step();
    step += modal.last_step_span();
    run.time.push_back(modal.time());
    run.u5.push_back(modal.displacement()(5));
    run.span.push_back(modal.last_step_span());
  }
  EXPECT_EQ(modal.stats().steps, kSteps);
  EXPECT_EQ(modal.stats().steps_taken, static_cast<long>(run.span.size()));
  return run;
}

TEST(ModalVariableStep, WithoutTheCallersLimitItIsTheFixedStep) {
  const VariableStepModel model = MakeModel();
  const History fixed = Integrate(model, 1, 0), variable = Integrate(model, 16, 0);
  ASSERT_EQ(fixed.u5.size(), static_cast<size_t>(kSteps));
  EXPECT_EQ(fixed.u5, variable.u5);  // bit for bit
  EXPECT_EQ(fixed.time, variable.time);
}

TEST(ModalVariableStep, StaysOnTheGridAndNeverStepsOverTheHint) {
  const VariableStepModel model = MakeModel();
  const History run = Integrate(model, 16, 1000);
  int longest = 1;
  double before = 0.0;
  for (size_t i = 0; i < run.time.size(); ++i) {
    const double t = run.time[i];
    const double index = t / kDt;
    EXPECT_NEAR(index, std::round(index), 1e-6) << "off the fine grid at " << t;
    EXPECT_FALSE(before < kEvent - 1e-12 && t > kEvent + 1e-12)
        << "stepped over the hint: " << before << " -> " << t;
    if (before >= kEvent - 1e-12) EXPECT_EQ(run.span[i], 1) << "a long step after the event";
    longest = std::max(longest, run.span[i]);
    before = t;
  }
  EXPECT_EQ(longest, 16);  // the smooth part did take the longest steps
}

TEST(ModalVariableStep, TheCallersLimitHolds) {
  const VariableStepModel model = MakeModel();
  const History run = Integrate(model, 16, 3);  // powers of two: at most 2
  int longest = 1;
  for (int span : run.span) longest = std::max(longest, span);
  EXPECT_EQ(longest, 2);
}

// max |u5 - u5_fixed| over the times the run reached, relative to the fixed run's dynamic range
// max |u5 - u5(0)|.
double DeviationFromFixed(const History& fixed, const History& run) {
  double range = 0.0, error = 0.0;
  for (double u : fixed.u5) range = std::max(range, std::abs(u - fixed.u5[0]));
  for (size_t i = 0; i < run.time.size(); ++i) {
    const long index = std::lround(run.time[i] / kDt) - 1;
    error = std::max(error, std::abs(run.u5[i] - fixed.u5[index]));
  }
  return error / range;
}

TEST(ModalVariableStep, LongStepsConvergeToTheFixedStepAsHSquared) {
  // The trapezoidal rule is second order: with steps up to 2 and up to 4 dt the deviation from
  // the fixed step grows ~4x (measured 5.0x: 1.31e-5 -> 6.57e-5 of the dynamic range); a
  // predictor not rebuilt for the new h at each change of step would be first order or worse.
  const VariableStepModel model = MakeModel();
  const History fixed = Integrate(model, 1, 0);
  const double up_to_2 = DeviationFromFixed(fixed, Integrate(model, 2, 1000));
  const double up_to_4 = DeviationFromFixed(fixed, Integrate(model, 4, 1000));
  EXPECT_GT(up_to_4 / up_to_2, 3.0);
  EXPECT_LT(up_to_4 / up_to_2, 6.5);
  // Up to 16 dt: 5.8e-4 of the dynamic range measured (the 160 Hz mass-spring mode's phase
  // error, (omega h)^2 / 12 at h <= 16 dt), in 1,299 steps to the event instead of 12,340.
  constexpr double kMeasuredTwice = 1.2e-3;
  const History variable = Integrate(model, 16, 1000);
  long before_event = 0;
  for (double t : variable.time) before_event += t <= kEvent;
  EXPECT_LT(before_event, std::lround(kEvent / kDt) / 4) << "too few long steps to test them";
  EXPECT_LT(DeviationFromFixed(fixed, variable), kMeasuredTwice);
}

}  // namespace
}  // namespace wt
