// NLopt adapter: derivative-free local (BOBYQA, COBYLA, SBPLX, Nelder-Mead) and global
// (DIRECT-L, CRS2, ISRES, MLSL + BOBYQA) minimisation of 0.5 |r(u)|^2 within the bounds of u.
//
// The adapter's core, MinimiseWithNlopt, knows nothing of the simulator: it minimises a generic
// objective cost(u) (which may fail) and is what the tests exercise with closed-form functions.
// SolveWithNlopt wraps a CalibrationProblem into such an objective.
//
// Behaviour common to every method:
//  * A failed evaluation (the objective returns false, or a non-finite cost) is given the finite
//    penalty kNloptFailurePenalty and counted (brief_report); the run goes on. A finite value
//    rather than HUGE_VAL keeps BOBYQA's quadratic models and DIRECT's hull arithmetic finite.
//  * An exception thrown by the objective is captured, the optimisation stopped with
//    nlopt::forced_stop, and the outcome has termination "failure: <original what()>" (the C++
//    wrapper would otherwise report only "nlopt failure"). wt::Interrupted counts as Ctrl-C.
//  * Ctrl-C (InterruptRequested()) before an evaluation stops the run: the best point so far
//    is returned with termination "interrupted".
//  * nlopt::srand(settings.seed) is called before optimize (NLopt's generator is global).
//  * Points are clamped into the bounds before evaluation (a no-op for methods that honour them).
//  * Stopping: settings.max_evaluations is a hard cap on evaluations for every method (NLopt's
//    maxeval, plus the adapter's own count: GN_CRS2_LM overshoots it). settings.
//    relative_tolerance is ftol_rel for the local methods and for MLSL's local BOBYQA runs
//    (which also stop at a step of 1e-8 of each parameter's range, so that they end before
//    BOBYQA's roundoff exit, which would end the whole MLSL search). The global methods
//    (DIRECT-L, CRS2, ISRES, MLSL) run to max_evaluations: NLopt tests ftol on each gain of the
//    best point, so a tiny gain inside a local basin would end the global search.
//  * Populations: CRS2 10 (n + 1), ISRES 20 (n + 1), MLSL 4 points per iteration (the NLopt
//    defaults). DIRECT-L and MLSL (Sobol points) do not depend on the seed.
//  * Progress lines go to stderr on every improvement and at least every 5 s:
//      nlopt <method> eval N cost C best [name=value, ...] t=E s
//    with C the best cost so far and the values of the best point (physical units).
#pragma once

#include <functional>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "core/outcome.h"
#include "core/problem.h"
#include "core/spec.h"

namespace wt::calib {

// The cost given to NLopt for a failed evaluation.
inline constexpr double kNloptFailurePenalty = 1e30;

// cost(u): returns false (and may fill *error) when u cannot be evaluated.
using NloptObjective =
    std::function<bool(std::span<const double> u, double* cost, std::string* error)>;

struct NloptOptions {
  // Optimiser coordinate -> physical value of parameter i for the progress lines; empty: u.
  std::function<double(int i, double u)> to_physical;
  // Polled before every evaluation (and after a failed one); empty: wt::InterruptRequested.
  std::function<bool()> interrupt_requested;
  // Simulations run so far, for SolverOutcome::evaluations; empty: the objective calls.
  std::function<long()> simulations;
  std::ostream* progress = nullptr;  // nullptr: std::cerr
  bool quiet = false;                // no progress lines at all
  double progress_interval_s = 5.0;
};

// Minimises objective(u) for lower <= u <= upper from u0 (clamped into the bounds) with
// settings.method (an NLopt method; a Ceres method throws std::invalid_argument, as do
// mismatched sizes, lower > upper or non-finite bounds). names label the parameters in the
// progress lines (may be empty: p0, p1, ...).
//
// SolverOutcome: u and cost are the best successful evaluation (u0 and NaN if none succeeded);
// iterations counts objective evaluations, failed ones included; cost_history holds the best
// cost after each evaluation (kNloptFailurePenalty until one succeeds). success means a usable
// result: NLopt returned a success code (MAXEVAL_REACHED included: it is how the global methods
// normally end) or ROUNDOFF_LIMITED, and at least one evaluation succeeded.
SolverOutcome MinimiseWithNlopt(const NloptObjective& objective, const std::vector<double>& lower,
                                const std::vector<double>& upper,
                                const std::vector<std::string>& names, std::span<const double> u0,
                                const OptimizerSettings& settings,
                                const NloptOptions& options = {});

// Minimises 0.5 |r(u)|^2 within the bounds of problem.parameters() with NLopt (see above);
// evaluations is the growth of problem.evaluations().
// band_hz > 0: the band-limited residuals of a strategy stage (CalibrationProblem::Residuals).
SolverOutcome SolveWithNlopt(const CalibrationProblem& problem, std::span<const double> u0,
                             const OptimizerSettings& settings, double band_hz = 0.0);

// The spec's name of a method ("bobyqa", "direct_l", "ceres_lm", ...), for reports.
std::string NloptMethodName(Method method);
// NLopt's own name of the algorithm used for a method ("LN_BOBYQA", "G_MLSL_LDS+LN_BOBYQA");
// empty for a Ceres method.
std::string NloptAlgorithmName(Method method);

}  // namespace wt::calib
