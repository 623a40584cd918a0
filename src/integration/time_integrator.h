// A time integrator of a SecondOrderSystem with a LocalNonlinearity. The simulator sees only
// this interface, so that a faster solver can replace the direct one without touching physics.
#pragma once

#include <Eigen/Dense>
#include <span>
#include <sstream>
#include <string>

#include "base/errors.h"

namespace wt {

struct IntegratorStats {
  long steps = 0;        // of time_step(): the time advanced is steps * time_step()
  long steps_taken = 0;  // the steps solved (fewer than `steps` with a variable step; 0: = steps)
  long newton_iterations = 0;
  int max_newton_iterations = 0;  // in one step
};

class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;
  // Sets the state at time t0 (normally a static equilibrium: a0 = 0).
  // The DOFs the caller reads after each step: displacement only, or displacement, velocity and
  // acceleration (motion). An integrator may leave the other entries of the state vectors stale
  // (the modal solver does); the local nonlinearity's DOFs are always current in displacement
  // and velocity. Call before Initialize.
  virtual void Observe(std::span<const int> displacement_dofs, std::span<const int> motion_dofs) {
    (void)displacement_dofs;
    (void)motion_dofs;
  }
  virtual void Initialize(double t0, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                          const Eigen::VectorXd& a0) = 0;
  // Advances one step; throws SimulationError if the local Newton iteration fails or the state
  // stops being finite.
  virtual void Step() = 0;
  // A variable-step integrator (the modal solver with integration.max_step_factor > 1) may
  // advance several steps of time_step() in one Step(), staying on the grid of time_step(). It
  // does so only after the caller allows it: LimitNextSpan(n) lets the next Step() advance at
  // most n steps of time_step() (n < 1 counts as 1; default: every Step() advances one), and
  // last_step_span() is how many the last Step() advanced. A caller that never calls
  // LimitNextSpan sees a fixed step.
  virtual void LimitNextSpan(long fine_steps) { (void)fine_steps; }
  virtual int last_step_span() const { return 1; }
  virtual double time() const = 0;
  virtual double time_step() const = 0;
  virtual const Eigen::VectorXd& displacement() const = 0;
  virtual const Eigen::VectorXd& velocity() const = 0;
  virtual const Eigen::VectorXd& acceleration() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual std::string name() const = 0;
};

// The integrators' run-time failures (SimulationError), with the step, the time and the remedy.
[[noreturn]] inline void ThrowContactNotConverged(long step, double time, int max_iterations) {
  std::ostringstream s;
  s << "the contact iteration did not converge at step " << step << " (t = " << time
    << " s) within " << max_iterations
    << " iterations; reduce simulation.time_step or raise contact.max_iterations";
  throw SimulationError(s.str());
}
// `advice` replaces the default "reduce simulation.time_step or check the parameters".
[[noreturn]] inline void ThrowDiverged(long step, double time, double max_displacement,
                                       const char* advice = nullptr) {
  std::ostringstream s;
  s << "the simulation diverged at step " << step << " (t = " << time
    << " s): max |displacement| = " << max_displacement << " m; "
    << (advice ? advice : "reduce simulation.time_step or check the parameters");
  throw SimulationError(s.str());
}

}  // namespace wt
