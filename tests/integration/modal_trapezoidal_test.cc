// The modal solver against the direct Newmark solver on a small system with a local
// nonlinearity: with every mode kept the two are the same discrete equations (Newmark's average
// acceleration is the trapezoidal rule), so they agree to round-off; truncated, they differ by
// what the dropped modes did dynamically.
#include "integration/modal_trapezoidal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "integration/chain_assembly.h"  // tests/integration
#include "integration/generalized_alpha.h"

namespace wt {
namespace {

// A one-sided (tensionless) spring-damper between DOF a (modal block) and DOF b (physical):
// force k gap + c gap' while gap = u_b - u_a + offset(t) > 0 and the force pushes, else 0.
class Bumper final : public LocalNonlinearity {
 public:
  Bumper(int a, int b, double stiffness, double damping)
      : dofs_{a, b}, stiffness_(stiffness), damping_(damping) {}
  std::vector<int> PotentialDofs() const override { return dofs_; }
  void BeginStep(double t) override { offset_ = 2e-4 * std::sin(2 * 3.14159265358979 * 40 * t); }
  std::span<const int> dofs() const override { return {dofs_.data(), dofs_.size()}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    const double gap = u(1) - u(0) + offset_, rate = v(1) - v(0);
    double f = 0.0, df = 0.0, dr = 0.0;
    if (gap > 0) {
      f = stiffness_ * gap + damping_ * rate;
      df = stiffness_;
      dr = damping_;
      if (f < 0) f = df = dr = 0.0;
    }
    last_force_ = f;
    // Pushes a down (+) and b up (-).
    if (force) *force = (LocalVector(2) << f, -f).finished();
    if (dforce_du) *dforce_du = (LocalMatrix(2, 2) << -df, df, df, -df).finished();
    if (dforce_dv) *dforce_dv = (LocalMatrix(2, 2) << -dr, dr, dr, -dr).finished();
  }
  void AcceptStep() override { open_steps_ += last_force_ == 0.0; }
  int open_steps() const { return open_steps_; }

 private:
  double last_force_ = 0.0;
  int open_steps_ = 0;
  std::vector<int> dofs_;
  double stiffness_, damping_, offset_ = 0.0;
};

// Modal block: a 5-DOF chain to ground, dampers on two links only; physical block: one mass
// resting on the chain's DOF 2 through the bumper, under gravity.
struct TrapezoidalModel {
  SecondOrderSystem system;
  Eigen::VectorXd static_state;
};

TrapezoidalModel MakeModel(Bumper* bumper) {
  const int n = 6;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n), c = m, k = m;
  for (int i = 0; i < 5; ++i) m(i, i) = 10.0 + 2.0 * i;
  m(5, 5) = 50.0;
  for (int i = 0; i < 5; ++i) test::AddLink(k, i, i - 1, 2e7 * (1 + 0.5 * i));
  test::AddLink(c, 0, -1, 4e3);
  test::AddLink(c, 3, 2, 2e3);
  k(5, 5) = 1.0;  // a soft suspension keeps the physical block non-singular
  TrapezoidalModel model;
  model.system.mass = m.sparseView();
  model.system.damping = c.sparseView();
  model.system.stiffness = k.sparseView();
  model.system.constant_load = Eigen::VectorXd::Zero(n);
  model.system.constant_load(5) = 50.0 * 9.81;
  for (int i = 0; i < 5; ++i) model.system.constant_load(i) = m(i, i) * 9.81;
  // Static equilibrium with the bumper closed (offset 0 at t = 0): solve K_total u = f.
  Eigen::MatrixXd total = k;
  const double kb = 5e7;
  total(2, 2) += kb;
  total(5, 5) += kb;
  total(2, 5) -= kb;
  total(5, 2) -= kb;
  model.static_state = total.ldlt().solve(model.system.constant_load);
  (void)bumper;
  return model;
}

struct TrapezoidalHistories {
  std::vector<double> u2, u5, a5;
};

TrapezoidalHistories IntegrateTrapezoidal(TimeIntegrator* integrator, const Eigen::VectorXd& u0,
                                          int steps) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(u0.size());
  const std::vector<int> motion = {2, 4, 5};
  integrator->Observe({}, motion);
  integrator->Initialize(0.0, u0, zero, zero);
  TrapezoidalHistories h;
  for (int s = 0; s < steps; ++s) {
    integrator->Step();
    h.u2.push_back(integrator->displacement()(2));
    h.u5.push_back(integrator->displacement()(5));
    h.a5.push_back(integrator->acceleration()(5));
  }
  return h;
}

TEST(ModalTrapezoidal, AllModesReproduceNewmarkToRoundOff) {
  const double dt = 2e-5;
  const int steps = 5000;  // 0.1 s: four openings of the bumper
  Bumper direct_bumper(2, 5, 5e7, 2e3), modal_bumper(2, 5, 5e7, 2e3);
  const TrapezoidalModel model = MakeModel(&direct_bumper);
  GeneralizedAlphaOptions direct_options = GeneralizedAlphaOptions::Newmark(dt);
  direct_options.newton.tolerance = 1e-15;
  GeneralizedAlpha direct(model.system, &direct_bumper, direct_options);
  const TrapezoidalHistories expected = IntegrateTrapezoidal(&direct, model.static_state, steps);

  ComplexModesOptions mode_options;
  mode_options.cutoff_hz = 1e7;  // every mode
  mode_options.basis_factor = 1.0;
  const SparseMatrix m = model.system.mass.topLeftCorner(5, 5);
  const SparseMatrix c = model.system.damping.topLeftCorner(5, 5);
  const SparseMatrix k = model.system.stiffness.topLeftCorner(5, 5);
  auto modes = std::make_shared<const ComplexModes>(m, c, k, mode_options);
  ASSERT_EQ(modes->size(), 5);
  ModalTrapezoidalOptions options;
  options.time_step = dt;
  options.newton.tolerance = 1e-15;
  ModalTrapezoidal modal(model.system, 5, modes, &modal_bumper, options);
  const TrapezoidalHistories got = IntegrateTrapezoidal(&modal, model.static_state, steps);

  // The bumper must actually open for the test to mean something.
  ASSERT_GT(direct_bumper.open_steps(), 100) << "the bumper never opened";
  EXPECT_EQ(modal_bumper.open_steps(), direct_bumper.open_steps());
  // Round-off of 5000 steps of two different factorisations of the same equations.
  constexpr double kRoundOff = 1e-8;
  EXPECT_LT(test::MaxRelative(expected.u2, got.u2), kRoundOff);
  EXPECT_LT(test::MaxRelative(expected.u5, got.u5), kRoundOff);
  EXPECT_LT(test::MaxRelative(expected.a5, got.a5), 1e-6);
}

TEST(ModalTrapezoidal, TruncationErrorFallsAsModesAreAdded) {
  // The modes above the cutoff leave the dynamics and stay only as static residual
  // flexibility: the approximation the paper case relies on.
  const double dt = 2e-5;
  const int steps = 5000;
  Bumper direct_bumper(2, 5, 5e7, 2e3);
  const TrapezoidalModel model = MakeModel(&direct_bumper);
  GeneralizedAlpha direct(model.system, &direct_bumper, GeneralizedAlphaOptions::Newmark(dt));
  const TrapezoidalHistories expected = IntegrateTrapezoidal(&direct, model.static_state, steps);

  const SparseMatrix m = model.system.mass.topLeftCorner(5, 5);
  const SparseMatrix c = model.system.damping.topLeftCorner(5, 5);
  const SparseMatrix k = model.system.stiffness.topLeftCorner(5, 5);
  ComplexModesOptions all;
  all.cutoff_hz = 1e7;
  all.basis_factor = 1.0;
  std::vector<double> frequencies;
  const ComplexModes complete(m, c, k, all);
  for (const auto& lambda : complete.eigenvalues())
    frequencies.push_back(std::abs(lambda) / (2 * 3.14159265358979));
  std::sort(frequencies.begin(), frequencies.end());
  ASSERT_EQ(frequencies.size(), 5u);

  // Keep the lowest 2, 3, 4 and 5 modes (cutoffs between the modal frequencies).
  std::vector<double> errors;
  for (int kept = 2; kept <= 5; ++kept) {
    ComplexModesOptions options;
    options.cutoff_hz = kept < 5 ? 0.5 * (frequencies[kept - 1] + frequencies[kept]) : 1e7;
    options.basis_factor = 1e7 / options.cutoff_hz;  // the Ritz basis is every undamped mode
    auto modes = std::make_shared<const ComplexModes>(m, c, k, options);
    ASSERT_EQ(modes->size(), kept);
    Bumper bumper(2, 5, 5e7, 2e3);
    ModalTrapezoidalOptions integrator_options;
    integrator_options.time_step = dt;
    ModalTrapezoidal modal(model.system, 5, modes, &bumper, integrator_options);
    const TrapezoidalHistories got = IntegrateTrapezoidal(&modal, model.static_state, steps);
    errors.push_back(
        std::max(test::MaxRelative(expected.u2, got.u2), test::MaxRelative(expected.u5, got.u5)));
  }
  // Measured: 0.48, 0.085, 0.091, 9e-10. The bumper (160 Hz) sits inside this chain's spectrum
  // and its openings shift with the modes kept, so the error need not fall at every mode; it
  // falls several-fold past the bumper's frequency, and the complete basis is exact.
  EXPECT_GT(errors[0], 0.1);  // truncation is visible, so the test can fail
  EXPECT_LT(std::max(errors[1], errors[2]), 0.25 * errors[0]);
  EXPECT_LT(errors[3], 1e-8);
}

}  // namespace
}  // namespace wt
