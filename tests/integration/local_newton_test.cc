// The local Newton solve on its own (closed forms, a dense Newton written here) and inside both
// integrators with two independent local nonlinearities.
#include "integration/local_newton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "base/errors.h"
#include "integration/chain_assembly.h"  // tests/integration
#include "integration/complex_modes.h"
#include "integration/generalized_alpha.h"
#include "integration/local_nonlinearity_set.h"
#include "integration/modal_trapezoidal.h"

namespace wt {
namespace {

using LocalVector = LocalNonlinearity::LocalVector;
using LocalMatrix = LocalNonlinearity::LocalMatrix;

// A law on one DOF: f(u) given by a function, the points of evaluation recorded.
class ScalarLaw final : public LocalNonlinearity {
 public:
  using Law = double (*)(double u, double* slope);
  ScalarLaw(int dof, Law law) : dof_{dof}, law_(law) {}
  std::vector<int> PotentialDofs() const override { return dof_; }
  void BeginStep(double) override {}
  std::span<const int> dofs() const override { return {dof_.data(), 1}; }
  void Evaluate(const LocalVector& u, const LocalVector&, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    double slope;
    const double f = law_(u(0), &slope);
    points_.push_back(u(0));
    if (force) *force = LocalVector::Constant(1, f);
    if (dforce_du) *dforce_du = LocalMatrix::Constant(1, 1, slope);
    if (dforce_dv) *dforce_dv = LocalMatrix::Zero(1, 1);
  }
  void AcceptStep() override {}
  const std::vector<double>& points() const { return points_; }

 private:
  std::vector<int> dof_;
  Law law_;
  std::vector<double> points_;
};

// Sets a scalar problem u = p + h f(u) (no velocity dependence).
void SetScalarProblem(LocalNewton* newton, double predicted, double flexibility) {
  LocalLinearization& l = newton->Linearization(1);
  l.predicted(0) = predicted;
  l.velocity_offset(0) = 0.0;
  l.flexibility(0, 0) = flexibility;
  l.rate = 0.0;
  l.use_rate_map = false;
}

TEST(LocalNewton, ConvergesQuadraticallyOnASmoothLaw) {
  // u = 2 - u^2 (p = 2, h = 1, f = -u^2): root u* = 1. Newton on r = u - 2 + u^2 has
  // e_{k+1} / e_k^2 -> r'' / (2 r') = 2 / (2 * 3) = 1/3 at the root.
  ScalarLaw law(0, [](double u, double* slope) {
    *slope = -2 * u;
    return -u * u;
  });
  LocalNewton newton;
  SetScalarProblem(&newton, 2.0, 1.0);
  const LocalNewtonResult result = newton.Solve(&law, law.dofs());
  ASSERT_TRUE(result.converged());
  EXPECT_NEAR(newton.displacement()(0), 1.0, 1e-15);
  std::vector<double> ratios;
  const std::vector<double>& x = law.points();
  for (size_t k = 0; k + 1 < x.size(); ++k) {
    const double e = std::abs(x[k] - 1.0), next = std::abs(x[k + 1] - 1.0);
    // In the asymptotic range and above round-off.
    if (e < 0.02 && next > 1e-13) ratios.push_back(next / (e * e));
  }
  ASSERT_GE(ratios.size(), 2u) << "too few iterates in the asymptotic range";
  // Exactly e_{k+1} = e_k^2 / (3 + 2 e_k) here: 0.3307, 0.3333 for the two iterates in range.
  // Within 5 % of the asymptotic constant: quadratic order.
  constexpr double kAsymptoticSpread = 0.05;
  for (double ratio : ratios) EXPECT_NEAR(ratio, 1.0 / 3.0, kAsymptoticSpread / 3.0);
}

TEST(LocalNewton, ModifiedNewtonKeepsTheJacobianAndFindsTheSameRoot) {
  // The smooth law of ConvergesQuadraticallyOnASmoothLaw, solved twice on the same DOF: with
  // reuse_jacobian the second solve starts from the recorded force and needs no new Jacobian
  // while it contracts fast.
  auto law_function = [](double u, double* slope) {
    *slope = -2 * u;
    return -u * u;
  };
  LocalNewtonOptions options;
  options.reuse_jacobian = true;
  ScalarLaw law(0, law_function);
  LocalNewton modified(options);
  SetScalarProblem(&modified, 2.0, 1.0);
  const LocalNewtonResult first = modified.Solve(&law, law.dofs());
  ASSERT_TRUE(first.converged());
  EXPECT_LT(modified.jacobian_factorizations(), first.iterations);
  modified.Record(law.dofs(), modified.force());
  const long factorizations = modified.jacobian_factorizations();
  SetScalarProblem(&modified, 2.0 + 1e-6, 1.0);
  const LocalNewtonResult second = modified.Solve(&law, law.dofs());
  ASSERT_TRUE(second.converged());
  EXPECT_EQ(modified.jacobian_factorizations(), factorizations);
  // Root of u = p - u^2: (-1 + sqrt(1 + 4 p)) / 2. Stopped within the tolerance, or stalled
  // within 100 tolerances (modified Newton's stall test).
  const double p = 2.0 + 1e-6, root = (-1 + std::sqrt(1 + 4 * p)) / 2;
  constexpr double kStallBand = 100 * 1e-13;
  EXPECT_NEAR(modified.displacement()(0), root, kStallBand);
}

// A law with a jump at u = 0 (like the contact damper engaging at first touch): f = -u - 0.3
// for u > 0, -u otherwise. With p = 0.1, h = 1 no u solves u = p + h f(u): plain Newton cycles
// between -0.1 and 0.05 for ever (ReportsMaxIterationsWhenItCannotConverge), and the halved
// corrections must make the iteration settle near the jump instead.
double JumpLaw(double u, double* slope) {
  *slope = -1.0;
  return u > 0.0 ? -u - 0.3 : -u;
}

TEST(LocalNewton, SettlesNearAJumpOfTheLaw) {
  LocalNewtonOptions options;
  options.tolerance = 1e-12;
  options.max_iterations = 60;
  ScalarLaw law(0, JumpLaw);
  LocalNewton newton(options);
  SetScalarProblem(&newton, 0.1, 1.0);
  const LocalNewtonResult result = newton.Solve(&law, law.dofs());
  ASSERT_TRUE(result.converged());
  EXPECT_GT(result.iterations, options.bisect_after) << "converged without halving";
  // Before the halving the iterates are the two cycle points.
  const std::vector<double>& x = law.points();
  ASSERT_GT(x.size(), 12u);
  EXPECT_NEAR(x[10], 0.05, 1e-15);
  EXPECT_NEAR(x[11], -0.1, 1e-15);
  // The halving from the cycle (width 0.15) leaves the iterate at -0.0021 (the same
  // recursion in double precision elsewhere: 49 iterations), 1.4 % of the width from the jump.
  constexpr double kSettledFraction = 0.02;
  EXPECT_LT(std::abs(newton.displacement()(0)), kSettledFraction * 0.15);
  EXPECT_NEAR(newton.displacement()(0), -0.0021193752568643, 1e-12);
  // The reported force is the law at the reported point (one side of the jump).
  double slope;
  EXPECT_EQ(newton.force()(0), JumpLaw(newton.displacement()(0), &slope));
}

TEST(LocalNewton, ReportsMaxIterationsWhenItCannotConverge) {
  LocalNewtonOptions options;
  options.max_iterations = 30;
  options.bisect_after = options.max_iterations;  // plain Newton: cycles forever
  ScalarLaw law(0, JumpLaw);
  LocalNewton newton(options);
  SetScalarProblem(&newton, 0.1, 1.0);
  const LocalNewtonResult result = newton.Solve(&law, law.dofs());
  EXPECT_EQ(result.status, LocalNewtonStatus::kMaxIterations);
  EXPECT_EQ(result.iterations, options.max_iterations);
}

double NanLaw(double, double* slope) {
  *slope = std::numeric_limits<double>::quiet_NaN();
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(LocalNewton, ReportsANonFiniteLaw) {
  ScalarLaw law(0, NanLaw);
  LocalNewton newton;
  SetScalarProblem(&newton, 0.1, 1.0);
  const LocalNewtonResult result = newton.Solve(&law, law.dofs());
  EXPECT_EQ(result.status, LocalNewtonStatus::kNonFinite);
}

TEST(LocalNewton, OptionsAreValidated) {
  std::string error;
  EXPECT_TRUE(LocalNewtonOptions().IsValid(&error));
  LocalNewtonOptions bad;
  bad.tolerance = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("tolerance"), std::string::npos);
  bad = LocalNewtonOptions();
  bad.max_iterations = 0;
  EXPECT_FALSE(bad.IsValid(&error));
}

// A tensionless Hertz support under one DOF: f = -k delta^1.5 for delta = u - gap > 0 (the
// support pushes back up), 0 otherwise; optionally viscous (-c v while in contact).
class HertzSupport final : public LocalNonlinearity {
 public:
  HertzSupport(int dof, double stiffness, double gap, double damping = 0.0)
      : dof_{dof}, stiffness_(stiffness), gap_(gap), damping_(damping) {}
  std::vector<int> PotentialDofs() const override { return dof_; }
  void BeginStep(double) override {}
  std::span<const int> dofs() const override { return {dof_.data(), 1}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    const double delta = u(0) - gap_;
    double f = 0.0, df = 0.0, dr = 0.0;
    if (delta > 0.0) {
      f = -stiffness_ * delta * std::sqrt(delta) - damping_ * v(0);
      df = -1.5 * stiffness_ * std::sqrt(delta);
      dr = -damping_;
      if (f > 0.0) f = df = dr = 0.0;  // never pulls
    }
    last_force_ = f;
    if (force) *force = LocalVector::Constant(1, f);
    if (dforce_du) *dforce_du = LocalMatrix::Constant(1, 1, df);
    if (dforce_dv) *dforce_dv = LocalMatrix::Constant(1, 1, dr);
  }
  void AcceptStep() override { closed_steps_ += last_force_ != 0.0; }
  int closed_steps() const { return closed_steps_; }

 private:
  std::vector<int> dof_;
  double stiffness_, gap_, damping_;
  double last_force_ = 0.0;
  int closed_steps_ = 0;
};

TEST(LocalNewton, TwoIndependentSupportsMatchADenseNewton) {
  // Two masses in a chain (DOF 0 on a spring to ground, DOF 1 on DOF 0), each also resting on
  // a Hertz support with a gap. The local solve works in flexibility form, u = K^-1 (f_ext +
  // f(u)); the check is a Newton iteration on K u - f_ext - f(u) = 0 in stiffness form.
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2, 2);
  test::AddLink(k, 0, -1, 1e7);
  test::AddLink(k, 1, 0, 2e7);
  const Eigen::Vector2d load(1e4, 2e4);  // N, downwards
  const double hertz = 1e9, gap0 = 1e-4, gap1 = 2e-4;
  HertzSupport support0(0, hertz, gap0), support1(1, hertz, gap1);
  LocalNonlinearity* members[] = {&support0, &support1};
  LocalNonlinearitySet set(members);
  set.BeginStep(0.0);
  ASSERT_EQ(set.dofs().size(), 2u);

  const Eigen::Matrix2d flexibility = k.inverse();
  LocalNewton newton;
  LocalLinearization& l = newton.Linearization(2);
  l.use_rate_map = false;
  l.rate = 0.0;
  l.velocity_offset.setZero();
  l.predicted = flexibility * load;
  l.flexibility = flexibility;
  const LocalNewtonResult result = newton.Solve(&set, set.dofs());
  ASSERT_TRUE(result.converged());

  Eigen::Vector2d u = flexibility * load;
  const double gaps[] = {gap0, gap1};
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Vector2d residual = k * u - load;
    Eigen::Matrix2d jacobian = k;
    for (int i = 0; i < 2; ++i) {
      const double delta = u(i) - gaps[i];
      if (delta <= 0.0) continue;
      residual(i) += hertz * delta * std::sqrt(delta);
      jacobian(i, i) += 1.5 * hertz * std::sqrt(delta);
    }
    const Eigen::Vector2d step = jacobian.partialPivLu().solve(residual);
    u -= step;
    if (step.cwiseAbs().maxCoeff() < 1e-17) break;
  }
  ASSERT_GT(u(0), gap0);  // both supports carry load
  ASSERT_GT(u(1), gap1);
  // Two formulations of the same equations, both converged to ~1e-13 m of ~1e-3 m.
  constexpr double kFormulations = 1e-9;
  EXPECT_NEAR(newton.displacement()(0), u(0), kFormulations * u(0));
  EXPECT_NEAR(newton.displacement()(1), u(1), kFormulations * u(1));
  // The set's force is block diagonal: each support's own law at its own DOF.
  EXPECT_NEAR(newton.force()(0), -hertz * std::pow(u(0) - gap0, 1.5), 1e-6 * load.sum());
  EXPECT_NEAR(newton.force()(1), -hertz * std::pow(u(1) - gap1, 1.5), 1e-6 * load.sum());
}

// Both supports in one hand-written LocalNonlinearity: the reference for the set.
class TwoSupports final : public LocalNonlinearity {
 public:
  TwoSupports(HertzSupport* a, HertzSupport* b) : a_(a), b_(b) {
    dofs_ = {a->dofs()[0], b->dofs()[0]};
  }
  std::vector<int> PotentialDofs() const override { return dofs_; }
  void BeginStep(double) override {}
  std::span<const int> dofs() const override { return {dofs_.data(), 2}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    LocalVector fa, fb;
    LocalMatrix ua, ub, va, vb;
    a_->Evaluate(u.head(1), v.head(1), &fa, &ua, &va);
    b_->Evaluate(u.tail(1), v.tail(1), &fb, &ub, &vb);
    if (force) *force = (LocalVector(2) << fa(0), fb(0)).finished();
    if (dforce_du) *dforce_du = (LocalMatrix(2, 2) << ua(0), 0, 0, ub(0)).finished();
    if (dforce_dv) *dforce_dv = (LocalMatrix(2, 2) << va(0), 0, 0, vb(0)).finished();
  }
  void AcceptStep() override {
    a_->AcceptStep();
    b_->AcceptStep();
  }

 private:
  HertzSupport *a_, *b_;
  std::vector<int> dofs_;
};

// A 5-DOF chain to ground (the modal block) under gravity, with a sixth, physical DOF (a soft
// suspension) that only the local laws may couple to it; supports under DOFs 1 and 3 (gaps
// below the static deflection, so both close) and, for the modal solver's physical block, none.
SecondOrderSystem MakeNewtonChain() {
  const int n = 6;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n), c = m, k = m;
  for (int i = 0; i < 5; ++i) m(i, i) = 10.0 + 2.0 * i;
  m(5, 5) = 50.0;
  for (int i = 0; i < 5; ++i) test::AddLink(k, i, i - 1, 2e7 * (1 + 0.5 * i));
  test::AddLink(c, 0, -1, 4e3);
  test::AddLink(c, 3, 2, 2e3);
  k(5, 5) = 1e5;
  SecondOrderSystem s;
  s.mass = m.sparseView();
  s.damping = c.sparseView();
  s.stiffness = k.sparseView();
  s.constant_load = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) s.constant_load(i) = m(i, i) * 9.81;
  return s;
}

struct NewtonHistories {
  std::vector<double> u1, u3, a3;
};

NewtonHistories IntegrateNewton(TimeIntegrator* integrator, const SecondOrderSystem& system,
                                int steps) {
  const int n = system.size();
  // Start at rest at the linear static state (the supports then close and the chain rings).
  const Eigen::VectorXd u0 = Eigen::MatrixXd(system.stiffness).ldlt().solve(system.constant_load);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const std::vector<int> motion = {1, 3};
  integrator->Observe({}, motion);
  integrator->Initialize(0.0, u0, zero, zero);
  NewtonHistories run;
  for (int s = 0; s < steps; ++s) {
    integrator->Step();
    run.u1.push_back(integrator->displacement()(1));
    run.u3.push_back(integrator->displacement()(3));
    run.a3.push_back(integrator->acceleration()(3));
  }
  return run;
}

TEST(LocalNewtonInIntegrators, TwoSupportsInBothIntegrators) {
  const double dt = 2e-5;
  const int steps = 3000;
  const SecondOrderSystem system = MakeNewtonChain();
  const Eigen::VectorXd u_static =
      Eigen::MatrixXd(system.stiffness).ldlt().solve(system.constant_load);
  // Gaps at 80 % of the static deflection; viscous supports, so their law jumps on closing.
  auto supports = [&] {
    return std::make_pair(std::make_unique<HertzSupport>(1, 5e10, 0.8 * u_static(1), 2e3),
                          std::make_unique<HertzSupport>(3, 5e10, 0.8 * u_static(3), 2e3));
  };
  GeneralizedAlphaOptions direct_options = GeneralizedAlphaOptions::Newmark(dt);
  direct_options.newton.tolerance = 1e-15;

  // Reference: one hand-written nonlinearity holding both supports.
  auto [ref_a, ref_b] = supports();
  TwoSupports combined(ref_a.get(), ref_b.get());
  GeneralizedAlpha reference(system, &combined, direct_options);
  const NewtonHistories expected = IntegrateNewton(&reference, system, steps);
  ASSERT_GT(ref_a->closed_steps(), 100) << "support 1 never closed";
  ASSERT_GT(ref_b->closed_steps(), 100) << "support 3 never closed";

  // The direct solver with the two as separate nonlinearities: the same equations in the same
  // order, so the same numbers.
  auto [direct_a, direct_b] = supports();
  LocalNonlinearity* direct_members[] = {direct_a.get(), direct_b.get()};
  GeneralizedAlpha direct(system, direct_members, direct_options);
  const NewtonHistories got_direct = IntegrateNewton(&direct, system, steps);
  constexpr double kSameEquations = 1e-14;
  EXPECT_LT(test::MaxRelative(expected.u1, got_direct.u1), kSameEquations);
  EXPECT_LT(test::MaxRelative(expected.u3, got_direct.u3), kSameEquations);
  EXPECT_EQ(direct_a->closed_steps(), ref_a->closed_steps());

  // The modal solver with every mode kept: the same discrete equations, another factorisation.
  ComplexModesOptions mode_options;
  mode_options.cutoff_hz = 1e7;  // every mode
  mode_options.basis_factor = 1.0;
  auto modes = std::make_shared<const ComplexModes>(
      SparseMatrix(system.mass.topLeftCorner(5, 5)),
      SparseMatrix(system.damping.topLeftCorner(5, 5)),
      SparseMatrix(system.stiffness.topLeftCorner(5, 5)), mode_options);
  ASSERT_EQ(modes->size(), 5);
  auto [modal_a, modal_b] = supports();
  LocalNonlinearity* modal_members[] = {modal_a.get(), modal_b.get()};
  ModalTrapezoidalOptions modal_options;
  modal_options.time_step = dt;
  modal_options.newton.tolerance = 1e-15;
  ModalTrapezoidal modal(system, 5, modes, modal_members, modal_options);
  const NewtonHistories got_modal = IntegrateNewton(&modal, system, steps);
  // As in ModalTrapezoidal.AllModesReproduceNewmarkToRoundOff.
  constexpr double kRoundOff = 1e-8;
  EXPECT_LT(test::MaxRelative(expected.u1, got_modal.u1), kRoundOff);
  EXPECT_LT(test::MaxRelative(expected.u3, got_modal.u3), kRoundOff);
  EXPECT_LT(test::MaxRelative(expected.a3, got_modal.a3), 1e-6);
  EXPECT_EQ(modal_a->closed_steps(), ref_a->closed_steps());
  EXPECT_EQ(modal_b->closed_steps(), ref_b->closed_steps());
  std::printf("[two supports] closed %d and %d of %d steps; set vs one law %.2e, modal %.2e\n",
              ref_a->closed_steps(), ref_b->closed_steps(), steps,
              test::MaxRelative(expected.u3, got_direct.u3),
              test::MaxRelative(expected.u3, got_modal.u3));
}

TEST(LocalNewtonInIntegrators, ANonFiniteLawIsASimulationError) {
  const SecondOrderSystem system = MakeNewtonChain();
  ScalarLaw law(1, NanLaw);
  GeneralizedAlpha direct(system, &law, GeneralizedAlphaOptions::Newmark(1e-5));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  direct.Initialize(0.0, zero, zero, zero);
  EXPECT_THROW(direct.Step(), SimulationError);
}

}  // namespace
}  // namespace wt
