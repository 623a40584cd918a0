// The generalized-alpha family on linear systems (no local nonlinearity) against closed-form
// free vibrations and the methods' published accuracy and dissipation properties.
#include "integration/generalized_alpha.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "verification/analytic_solutions.h"

namespace wt {
namespace {

using analytic::kPi;

SecondOrderSystem MakeSystem(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                             const Eigen::MatrixXd& k) {
  SecondOrderSystem s;
  s.mass = m.sparseView();
  s.damping = c.sparseView();
  s.stiffness = k.sparseView();
  s.constant_load = Eigen::VectorXd::Zero(m.rows());
  return s;
}

// Consistent initial acceleration a0 = M^-1 (f - C v0 - K u0).
Eigen::VectorXd ConsistentAcceleration(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                                       const Eigen::MatrixXd& k, const Eigen::VectorXd& u0,
                                       const Eigen::VectorXd& v0) {
  return m.ldlt().solve(-c * v0 - k * u0);
}

// Max over the steps of |u_h(t_n) - u(t_n)| (all DOFs), integrating to `duration`.
double MaxDisplacementError(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                            const Eigen::MatrixXd& k, const Eigen::VectorXd& u0,
                            const Eigen::VectorXd& v0, const GeneralizedAlphaOptions& options,
                            double duration, const std::function<Eigen::VectorXd(double)>& exact) {
  const SecondOrderSystem system = MakeSystem(m, c, k);
  GeneralizedAlpha integrator(system, nullptr, options);
  integrator.Initialize(0.0, u0, v0, ConsistentAcceleration(m, c, k, u0, v0));
  const long steps = std::lround(duration / options.time_step);
  double error = 0.0;
  for (long n = 1; n <= steps; ++n) {
    integrator.Step();
    const Eigen::VectorXd e = integrator.displacement() - exact(integrator.time());
    error = std::max(error, e.cwiseAbs().maxCoeff());
  }
  return error;
}

// ---------------------------------------------------------------------------------------------
// (a) Single damped oscillator.

TEST(IntegrationNewmark, DampedOscillatorFreeVibrationMatchesClosedForm) {
  const double mass = 2.0, stiffness = 800.0, zeta = 0.05;  // omega = 20 rad/s
  const double omega = std::sqrt(stiffness / mass), u0 = 0.01, v0 = -0.05;
  const double period = 2 * kPi / omega, duration = 5 * period, dt = period / 1000;
  Eigen::MatrixXd m(1, 1), c(1, 1), k(1, 1);
  m << mass;
  c << 2 * zeta * mass * omega;
  k << stiffness;
  const double error = MaxDisplacementError(
      m, c, k, Eigen::VectorXd::Constant(1, u0), Eigen::VectorXd::Constant(1, v0),
      GeneralizedAlphaOptions::Newmark(dt), duration, [&](double t) {
        return Eigen::VectorXd::Constant(1,
                                         analytic::DampedOscillatorFree(omega, zeta, u0, v0, t).u);
      });
  // The error is Newmark's period elongation: a phase lag omega t eps(Omega) on the decaying
  // amplitude A e^(-zeta omega t), so |error(t)| <= A e^(-zeta omega t) omega t eps. Its
  // maximum over the run, with 10% for the O(zeta Omega^2) damping error and higher orders.
  const double amplitude =
      std::hypot(u0, (v0 + zeta * omega * u0) / (omega * std::sqrt(1 - zeta * zeta)));
  double bound = 0.0;
  for (double t = 0.0; t <= duration; t += dt)
    bound = std::max(bound, amplitude * std::exp(-zeta * omega * t) * omega * t *
                                analytic::NewmarkRelativeFrequencyError(omega * dt));
  const double tolerance = 1.1 * bound;
  EXPECT_LE(error, tolerance);
  std::printf("[sdof] max error %.3e m (%.3e of amplitude), tolerance %.3e m\n", error,
              error / amplitude, tolerance);
}

// ---------------------------------------------------------------------------------------------
// (b) Two-mass chain.

TEST(IntegrationNewmark, TwoMassChainFreeVibrationMatchesModalSolution) {
  const double m1 = 1.0, m2 = 0.5, k1 = 1000.0, k2 = 500.0;
  const std::array<double, 2> u0 = {0.01, 0.02}, v0 = {0.0, 0.1};
  const analytic::TwoMassChainModes modes = analytic::TwoMassChainModal(m1, m2, k1, k2, u0, v0);
  const auto& omegas = modes.omega;
  const double duration = 5 * 2 * kPi / omegas[0], dt = 2 * kPi / omegas[1] / 1000;
  Eigen::MatrixXd m(2, 2), c = Eigen::MatrixXd::Zero(2, 2), k(2, 2);
  m << m1, 0, 0, m2;
  k << k1 + k2, -k2, -k2, k2;
  const double error =
      MaxDisplacementError(m, c, k, Eigen::Vector2d(u0[0], u0[1]), Eigen::Vector2d(v0[0], v0[1]),
                           GeneralizedAlphaOptions::Newmark(dt), duration, [&](double t) {
                             const auto s = analytic::TwoMassChainFree(m1, m2, k1, k2, u0, v0, t);
                             return Eigen::VectorXd(Eigen::Vector2d(s.u[0], s.u[1]));
                           });
  // Period elongation of each mode: a phase lag omega_i t eps(Omega_i) on its amplitude
  // |phi_ij| sqrt(q0_i^2 + (p0_i/omega_i)^2); their sum at t = duration, plus 10%.
  double tolerance = 0.0;
  for (int j = 0; j < 2; ++j) {
    double bound = 0.0;
    for (int i = 0; i < 2; ++i)
      bound += std::abs(modes.phi[i][j]) * std::hypot(modes.q0[i], modes.p0[i] / omegas[i]) *
               omegas[i] * duration * analytic::NewmarkRelativeFrequencyError(omegas[i] * dt);
    tolerance = std::max(tolerance, 1.1 * bound);
  }
  EXPECT_LE(error, tolerance);
  std::printf("[2dof] max error %.3e m, tolerance %.3e m\n", error, tolerance);
}

// ---------------------------------------------------------------------------------------------
// (c) Second-order convergence in dt.

struct Scheme {
  const char* name;
  std::function<GeneralizedAlphaOptions(double)> make;
};

TEST(IntegrationConvergence, NewmarkGeneralizedAlphaAndHhtAreSecondOrder) {
  const double mass = 1.0, stiffness = 400.0, zeta = 0.05;  // omega = 20 rad/s
  const double omega = std::sqrt(stiffness / mass), u0 = 0.01, v0 = 0.3;
  Eigen::MatrixXd m(1, 1), c(1, 1), k(1, 1);
  m << mass;
  c << 2 * zeta * mass * omega;
  k << stiffness;
  const double period = 2 * kPi / omega, duration = 3 * period;
  const std::vector<Scheme> schemes = {
      {"newmark", [](double dt) { return GeneralizedAlphaOptions::Newmark(dt); }},
      {"generalized-alpha rho=0.8",
       [](double dt) { return GeneralizedAlphaOptions::ChungHulbert(dt, 0.8); }},
      {"hht alpha=0.05", [](double dt) { return GeneralizedAlphaOptions::Hht(dt, 0.05); }},
  };
  // Observed order from halving dt in the asymptotic range (omega dt = 0.1 .. 0.025): the next
  // error term is O(dt^4) / O(dt^2) ~ Omega^2 ~ 1%, so +-0.1 on the order is a real check.
  constexpr double kOrderTolerance = 0.1;
  for (const Scheme& scheme : schemes) {
    std::vector<double> errors;
    for (int steps_per_period : {64, 128, 256}) {
      const double dt = period / steps_per_period;
      errors.push_back(MaxDisplacementError(
          m, c, k, Eigen::VectorXd::Constant(1, u0), Eigen::VectorXd::Constant(1, v0),
          scheme.make(dt), duration, [&](double t) {
            return Eigen::VectorXd::Constant(
                1, analytic::DampedOscillatorFree(omega, zeta, u0, v0, t).u);
          }));
    }
    for (size_t i = 0; i + 1 < errors.size(); ++i) {
      const double order = std::log2(errors[i] / errors[i + 1]);
      EXPECT_NEAR(order, 2.0, kOrderTolerance) << scheme.name << " refinement " << i;
      std::printf("[order] %s: errors %.3e -> %.3e, observed order %.4f\n", scheme.name, errors[i],
                  errors[i + 1], order);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The local-force path: a linear spring-damper handed to the integrator as a LocalNonlinearity
// must give the trajectory of the same element assembled into K and C, for every scheme (this
// exercises the in-step Newton solve, the unit responses and the alpha_f weighting of the
// local force).

class LocalSpringDamper final : public LocalNonlinearity {
 public:
  LocalSpringDamper(double k, double c) : k_(k), c_(c) {}
  std::vector<int> PotentialDofs() const override { return {0, 1}; }
  void BeginStep(double) override {}
  std::span<const int> dofs() const override { return {dofs_, 2}; }
  void Evaluate(const LocalVector& u, const LocalVector& v, LocalVector* force,
                LocalMatrix* dforce_du, LocalMatrix* dforce_dv) override {
    // Element between DOFs 0 and 1: f = -(k (u0 - u1) + c (v0 - v1)) [1, -1].
    const double f = -(k_ * (u(0) - u(1)) + c_ * (v(0) - v(1)));
    if (force) {
      force->resize(2);
      *force << f, -f;
    }
    if (dforce_du) {
      dforce_du->resize(2, 2);
      *dforce_du << -k_, k_, k_, -k_;
    }
    if (dforce_dv) {
      dforce_dv->resize(2, 2);
      *dforce_dv << -c_, c_, c_, -c_;
    }
  }
  void AcceptStep() override {}

 private:
  double k_, c_;
  int dofs_[2] = {0, 1};
};

TEST(IntegrationLocalForce, LinearLocalElementMatchesAssembledElement) {
  const double m1 = 1.0, m2 = 0.5, k1 = 1000.0, k2 = 500.0, c1 = 2.0, c2 = 1.0;
  Eigen::MatrixXd m(2, 2), c_full(2, 2), k_full(2, 2), c_ground(2, 2), k_ground(2, 2);
  m << m1, 0, 0, m2;
  k_full << k1 + k2, -k2, -k2, k2;
  c_full << c1 + c2, -c2, -c2, c2;
  k_ground << k1, 0, 0, 0;
  c_ground << c1, 0, 0, 0;
  const Eigen::Vector2d u0(0.01, -0.02), v0(0.3, 0.0);
  const double dt = 1e-3, duration = 1.0;
  // Linear local law: one Newton step is exact; the residue is the Newton tolerance (1e-13 m)
  // and round-off, against an amplitude of ~0.02 m.
  constexpr double kTolerance = 1e-11;  // m
  const std::vector<Scheme> schemes = {
      {"newmark", [](double h) { return GeneralizedAlphaOptions::Newmark(h); }},
      {"generalized-alpha rho=0.6",
       [](double h) { return GeneralizedAlphaOptions::ChungHulbert(h, 0.6); }},
      {"hht alpha=0.1", [](double h) { return GeneralizedAlphaOptions::Hht(h, 0.1); }},
  };
  for (const Scheme& scheme : schemes) {
    const SecondOrderSystem full = MakeSystem(m, c_full, k_full);
    const SecondOrderSystem ground = MakeSystem(m, c_ground, k_ground);
    LocalSpringDamper element(k2, c2);
    GeneralizedAlpha assembled(full, nullptr, scheme.make(dt));
    GeneralizedAlpha local(ground, &element, scheme.make(dt));
    const Eigen::VectorXd a0 = ConsistentAcceleration(m, c_full, k_full, u0, v0);
    assembled.Initialize(0.0, u0, v0, a0);
    local.Initialize(0.0, u0, v0, a0);
    double error = 0.0;
    for (long n = 0; n < std::lround(duration / dt); ++n) {
      assembled.Step();
      local.Step();
      error =
          std::max(error, (assembled.displacement() - local.displacement()).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(error, kTolerance) << scheme.name;
    // With the exact Jacobian a linear law is solved by the first Newton step; the second only
    // confirms it.
    EXPECT_GT(local.stats().newton_iterations, 0) << scheme.name;
    EXPECT_LE(local.stats().max_newton_iterations, 2) << scheme.name;
    std::printf("[local] %s: max |u_local - u_assembled| = %.2e m\n", scheme.name, error);
  }
}

// ---------------------------------------------------------------------------------------------
// (d) Numerical dissipation: spectral radius of the amplification matrix.

// The one-step map (u, v dt, a dt^2)_n -> (...)_{n+1} of an undamped oscillator with
// omega dt = `omega_dt`, built column by column from steps on unit initial states.
Eigen::Matrix3d AmplificationMatrix(const GeneralizedAlphaOptions& options, double omega_dt) {
  const double dt = options.time_step, omega = omega_dt / dt;
  Eigen::MatrixXd m(1, 1), c = Eigen::MatrixXd::Zero(1, 1), k(1, 1);
  m << 1.0;
  k << omega * omega;
  const SecondOrderSystem system = MakeSystem(m, c, k);
  Eigen::Matrix3d a;
  constexpr double kUnit = 0.25;  // m: stays below the integrator's 1 m divergence guard
  for (int j = 0; j < 3; ++j) {
    GeneralizedAlpha integrator(system, nullptr, options);
    const Eigen::VectorXd u0 = Eigen::VectorXd::Constant(1, j == 0 ? kUnit : 0.0);
    const Eigen::VectorXd v0 = Eigen::VectorXd::Constant(1, j == 1 ? kUnit / dt : 0.0);
    const Eigen::VectorXd a0 = Eigen::VectorXd::Constant(1, j == 2 ? kUnit / (dt * dt) : 0.0);
    integrator.Initialize(0.0, u0, v0, a0);
    integrator.Step();
    a(0, j) = integrator.displacement()(0) / kUnit;
    a(1, j) = integrator.velocity()(0) * dt / kUnit;
    a(2, j) = integrator.acceleration()(0) * dt * dt / kUnit;
  }
  return a;
}

double SpectralRadius(const Eigen::Matrix3d& a) {
  return Eigen::EigenSolver<Eigen::Matrix3d>(a, false).eigenvalues().cwiseAbs().maxCoeff();
}

constexpr double kRadiusCoefficient = 1.5;

TEST(IntegrationDissipation, GeneralizedAlphaSpectralRadiusAtHighFrequencyIsRhoInfinity) {
  const double dt = 1e-5;
  for (double rho : {0.0, 0.5, 0.8, 1.0}) {
    for (double omega_dt : {1e3, 1e4, 1e5}) {
      const double radius = SpectralRadius(
          AmplificationMatrix(GeneralizedAlphaOptions::ChungHulbert(dt, rho), omega_dt));
      // For rho_inf < 1 the three eigenvalues coalesce at -rho_inf as Omega -> infinity (a
      // Jordan block), so at finite Omega they sit O(Omega^(-2/3)) away (perturbation of a
      // triple eigenvalue by O(1/Omega^2)); the measured coefficient is 0.77-1.0, so
      // 1.5 Omega^(-2/3) (0.015 at 1e3, 7e-4 at 1e5) bounds it and checks the scaling.
      const double tolerance = kRadiusCoefficient * std::pow(omega_dt, -2.0 / 3.0);
      EXPECT_NEAR(radius, rho, tolerance) << "rho_inf " << rho << ", omega dt " << omega_dt;
      std::printf("[rho] rho_inf %.2f, omega dt %.0e: spectral radius %.6f (error %.2e)\n", rho,
                  omega_dt, radius, radius - rho);
    }
  }
}

TEST(IntegrationDissipation, HhtSpectralRadiusAtHighFrequency) {
  const double dt = 1e-5;
  for (double alpha : {0.05, 0.1, 1.0 / 3.0}) {
    const double omega_dt = 1e4;
    const double radius =
        SpectralRadius(AmplificationMatrix(GeneralizedAlphaOptions::Hht(dt, alpha), omega_dt));
    const double expected = analytic::HhtSpectralRadiusAtInfinity(alpha);
    const double tolerance = kRadiusCoefficient * std::pow(omega_dt, -2.0 / 3.0);  // as above
    EXPECT_NEAR(radius, expected, tolerance) << "alpha " << alpha;
    std::printf("[rho] hht alpha %.3f: spectral radius %.6f, expected %.6f\n", alpha, radius,
                expected);
  }
}

TEST(IntegrationDissipation, NewmarkHasNoAmplitudeDecay) {
  const double dt = 1e-5;
  // Spectral radius exactly 1 at every omega dt (eigenvalues (1 - O^2/4 +- i O)/(1 + O^2/4)).
  constexpr double kRadiusTolerance = 1e-10;  // round-off of a 3x3 eigenproblem
  for (double omega_dt : {0.1, 1.0, 10.0, 1e3, 1e4}) {
    const double radius =
        SpectralRadius(AmplificationMatrix(GeneralizedAlphaOptions::Newmark(dt), omega_dt));
    EXPECT_NEAR(radius, 1.0, kRadiusTolerance) << omega_dt;
  }
  // The trapezoidal rule conserves the energy (m v^2 + k u^2)/2 of a linear undamped system
  // exactly (Hughes 1987, sec. 9.3): 10^4 steps at omega dt = 1e3, round-off only.
  const double omega = 1e3 / dt;
  Eigen::MatrixXd m(1, 1), c = Eigen::MatrixXd::Zero(1, 1), k(1, 1);
  m << 1.0;
  k << omega * omega;
  const SecondOrderSystem system = MakeSystem(m, c, k);
  GeneralizedAlpha integrator(system, nullptr, GeneralizedAlphaOptions::Newmark(dt));
  const Eigen::VectorXd u0 = Eigen::VectorXd::Constant(1, 1e-3), v0 = Eigen::VectorXd::Zero(1);
  integrator.Initialize(0.0, u0, v0, ConsistentAcceleration(m, c, k, u0, v0));
  auto energy = [&] {
    const double u = integrator.displacement()(0), v = integrator.velocity()(0);
    return 0.5 * (v * v + omega * omega * u * u);
  };
  const double e0 = energy();
  for (int n = 0; n < 10000; ++n) integrator.Step();
  constexpr double kEnergyTolerance = 1e-9;  // relative: 10^4 steps of ~1e-16 round-off each
  EXPECT_NEAR(energy() / e0, 1.0, kEnergyTolerance);
  std::printf("[newmark] energy ratio after 1e4 steps at omega dt = 1e3: %.15f\n", energy() / e0);
}

}  // namespace
}  // namespace wt
