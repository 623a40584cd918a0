#include "nlopt/nlopt_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "base/format.h"
#include "base/interrupt.h"

namespace wt::calib {
namespace {

constexpr int kReportedFailures = 3;  // failed evaluations shown in the progress lines

bool IsNloptMethod(Method method) {
  switch (method) {
    case Method::kBobyqa:
    case Method::kCobyla:
    case Method::kSbplx:
    case Method::kNelderMead:
    case Method::kDirectL:
    case Method::kCrs2:
    case Method::kIsres:
    case Method::kMlsl:
      return true;
    case Method::kCeresLevenbergMarquardt:
    case Method::kCeresDogleg:
      return false;
  }
  return false;
}

nlopt::algorithm Algorithm(Method method) {
  switch (method) {
    case Method::kBobyqa:
      return nlopt::LN_BOBYQA;
    case Method::kCobyla:
      return nlopt::LN_COBYLA;
    case Method::kSbplx:
      return nlopt::LN_SBPLX;
    case Method::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    case Method::kDirectL:
      return nlopt::GN_DIRECT_L;
    case Method::kCrs2:
      return nlopt::GN_CRS2_LM;
    case Method::kIsres:
      return nlopt::GN_ISRES;
    case Method::kMlsl:
      return nlopt::G_MLSL_LDS;
    default:
      break;
  }
  throw std::invalid_argument("'" + NloptMethodName(method) + "' is not an NLopt method");
}

std::string ResultName(nlopt::result result) {
  switch (result) {
    case nlopt::FAILURE:
      return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case nlopt::SUCCESS:
      return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    default:
      break;
  }
  return "NLOPT_RESULT_" + std::to_string(static_cast<int>(result));
}

// Everything the C callback needs; lives on MinimiseWithNlopt's stack for one optimize call.
struct State {
  const NloptObjective* objective = nullptr;
  const std::vector<double>* lower = nullptr;
  const std::vector<double>* upper = nullptr;
  const std::vector<std::string>* names = nullptr;
  const NloptOptions* options = nullptr;
  std::string method;
  std::ostream* out = nullptr;

  std::vector<double> x;  // the (clamped) point being evaluated
  std::vector<double> best_u;
  double best_cost = std::numeric_limits<double>::infinity();
  bool have_best = false;
  double first_cost = NAN;  // of the first successful evaluation
  int calls = 0;
  long failures = 0;
  std::string first_error;
  std::vector<double> history;

  int max_calls = 0;     // hard cap on evaluations (CRS2 overshoots maxeval)
  bool stopped = false;  // forced_stop thrown: NLopt may still call (CRS2's initial population)
  bool budget_exhausted = false;
  bool interrupted = false;
  bool exception = false;
  std::string exception_message;

  std::chrono::steady_clock::time_point start, last_line;

  bool InterruptRequested() const {
    return options->interrupt_requested ? options->interrupt_requested() : wt::InterruptRequested();
  }
  double Seconds(std::chrono::steady_clock::time_point t) const {
    return std::chrono::duration<double>(t - start).count();
  }
  void Line(const std::string& text) {
    if (options->quiet) return;
    *out << text << std::flush;  // one write per line: threads do not interleave mid-line
  }
  void Progress(std::chrono::steady_clock::time_point now) {
    std::ostringstream line;
    line << "nlopt " << method << " eval " << calls << " cost "
         << (have_best ? FormatSignificant(best_cost, 8) : std::string("none")) << " best [";
    const std::vector<double>& u = have_best ? best_u : x;
    for (size_t i = 0; i < u.size(); ++i) {
      const double value =
          options->to_physical ? options->to_physical(static_cast<int>(i), u[i]) : u[i];
      line << (i ? ", " : "");
      if (i < names->size())
        line << (*names)[i];
      else
        line << 'p' << i;
      line << "=" << FormatSignificant(value, 6);
    }
    char t[32];
    std::snprintf(t, sizeof t, "%.1f", Seconds(now));
    line << "] t=" << t << " s\n";
    Line(line.str());
    last_line = now;
  }
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  State& s = *static_cast<State*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free methods never ask
  // After a forced stop NLopt does not always return at once: GN_CRS2_LM evaluates its whole
  // initial population first. Those calls must not run the objective (each is a simulation).
  if (s.stopped) return kNloptFailurePenalty;
  auto stop = [&s] {
    s.stopped = true;
    return nlopt::forced_stop();
  };
  if (s.InterruptRequested()) {
    s.interrupted = true;
    throw stop();
  }
  if (s.calls >= s.max_calls) {  // NLopt's own maxeval test is not exact for every method
    s.budget_exhausted = true;
    throw stop();
  }
  for (unsigned i = 0; i < n; ++i) s.x[i] = std::clamp(x[i], (*s.lower)[i], (*s.upper)[i]);
  double cost = NAN;
  std::string error;
  bool ok = false;
  try {
    ok = (*s.objective)(std::span<const double>(s.x), &cost, &error);
  } catch (const Interrupted&) {
    s.interrupted = true;
    throw stop();
  } catch (const std::exception& e) {
    s.exception = true;
    s.exception_message = e.what();
    throw stop();
  } catch (...) {
    s.exception = true;
    s.exception_message = "unknown exception";
    throw stop();
  }
  // A simulation cut short by Ctrl-C fails; that says nothing about the point.
  if (!ok && s.InterruptRequested()) {
    s.interrupted = true;
    throw stop();
  }
  ++s.calls;
  if (ok && !std::isfinite(cost)) {
    ok = false;
    error = "non-finite cost " + FormatSignificant(cost, 6);
  }
  const auto now = std::chrono::steady_clock::now();
  bool improved = false;
  if (!ok) {
    ++s.failures;
    if (s.first_error.empty()) s.first_error = error.empty() ? "evaluation failed" : error;
    if (s.failures <= kReportedFailures)
      s.Line("nlopt " + s.method + " eval " + std::to_string(s.calls) +
             " failed: " + (error.empty() ? std::string("evaluation failed") : error) +
             (s.failures == kReportedFailures ? " (further failures are only counted)" : "") +
             "\n");
    cost = kNloptFailurePenalty;
  } else {
    if (!s.have_best) s.first_cost = cost;
    if (!s.have_best || cost < s.best_cost) {
      s.best_cost = cost;
      s.best_u = s.x;
      s.have_best = true;
      improved = true;
    }
  }
  s.history.push_back(s.have_best ? s.best_cost : kNloptFailurePenalty);
  if (improved || s.Seconds(now) - s.Seconds(s.last_line) >= s.options->progress_interval_s)
    s.Progress(now);
  return cost;
}

}  // namespace

std::string NloptMethodName(Method method) {
  switch (method) {
    case Method::kCeresLevenbergMarquardt:
      return "ceres_lm";
    case Method::kCeresDogleg:
      return "ceres_dogleg";
    case Method::kBobyqa:
      return "bobyqa";
    case Method::kCobyla:
      return "cobyla";
    case Method::kSbplx:
      return "sbplx";
    case Method::kNelderMead:
      return "neldermead";
    case Method::kDirectL:
      return "direct_l";
    case Method::kCrs2:
      return "crs2";
    case Method::kIsres:
      return "isres";
    case Method::kMlsl:
      return "mlsl";
  }
  return "unknown";
}

std::string NloptAlgorithmName(Method method) {
  switch (method) {
    case Method::kBobyqa:
      return "LN_BOBYQA";
    case Method::kCobyla:
      return "LN_COBYLA";
    case Method::kSbplx:
      return "LN_SBPLX";
    case Method::kNelderMead:
      return "LN_NELDERMEAD";
    case Method::kDirectL:
      return "GN_DIRECT_L";
    case Method::kCrs2:
      return "GN_CRS2_LM";
    case Method::kIsres:
      return "GN_ISRES";
    case Method::kMlsl:
      return "G_MLSL_LDS+LN_BOBYQA";
    default:
      break;
  }
  return "";
}

namespace {

void CheckArguments(const std::vector<double>& lower, const std::vector<double>& upper,
                    const std::vector<std::string>& names, size_t n, Method method) {
  if (!IsNloptMethod(method))
    throw std::invalid_argument("'" + NloptMethodName(method) + "' is not an NLopt method");
  if (lower.size() != n || upper.size() != n)
    throw std::invalid_argument("NLopt: bounds and starting point differ in size");
  if (!names.empty() && names.size() != n)
    throw std::invalid_argument("NLopt: parameter names and starting point differ in size");
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("NLopt: bounds of parameter " + std::to_string(i) +
                                  " are not finite and ordered");
}

// The stopping rules and the method's own settings (population, MLSL's local optimiser).
void Configure(nlopt::opt& opt, const std::vector<double>& lower, const std::vector<double>& upper,
               const OptimizerSettings& settings, int max_calls) {
  const size_t n = lower.size();
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_maxeval(max_calls);  // 0 would mean "no limit"
  // The relative cost tolerance ends the local methods (and MLSL's local searches). The
  // global methods run to their budget: NLopt tests ftol on every improvement of the best
  // point, so a tiny gain inside a local basin would end the global search (DIRECT-L on a
  // 2-D Rastrigin stopped after 325 of 3000 evaluations in a local minimum).
  const bool global = settings.method == Method::kDirectL || settings.method == Method::kCrs2 ||
                      settings.method == Method::kIsres || settings.method == Method::kMlsl;
  if (!global) opt.set_ftol_rel(settings.relative_tolerance);
  switch (settings.method) {
    case Method::kCrs2:
      opt.set_population(static_cast<unsigned>(10 * (n + 1)));  // NLopt's default, explicit
      break;
    case Method::kIsres:
      opt.set_population(static_cast<unsigned>(20 * (n + 1)));  // NLopt's default, explicit
      break;
    case Method::kMlsl: {
      // 4 low-discrepancy samples per iteration (NLopt's default); each local BOBYQA runs to
      // ftol_rel, a step of 1e-8 of the range, or the evaluations left. MLSL itself only stops
      // on maxeval -- or on any negative result of a local run (mlsl.c): BOBYQA's
      // ROUNDOFF_LIMITED, its usual end without an x tolerance, ended a 2-D Rastrigin search
      // after 67-2335 of 3000 evaluations; with the x tolerance it runs the full budget.
      nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
      local.set_ftol_rel(settings.relative_tolerance);
      std::vector<double> xtol(n);
      for (size_t i = 0; i < n; ++i) xtol[i] = 1e-8 * (upper[i] - lower[i]);
      local.set_xtol_abs(xtol);
      opt.set_local_optimizer(local);  // copied by NLopt
      break;
    }
    default:
      break;
  }
}

// Runs the optimiser from `start` (or evaluates the single point when there is nothing to
// optimise, which NLopt rejects); NLopt's result, with its error message in *nlopt_error.
nlopt::result Optimize(State& s, const std::vector<double>& lower, const std::vector<double>& upper,
                       const std::vector<double>& start, const OptimizerSettings& settings,
                       std::string* nlopt_error) {
  const size_t n = start.size();
  if (n == 0) {
    try {
      Objective(0, nullptr, nullptr, &s);
      return nlopt::SUCCESS;
    } catch (const nlopt::forced_stop&) {
      return nlopt::FORCED_STOP;
    }
  }
  // The C++ wrapper keeps a pointer to the opt object in the objective's data: no copies or
  // moves of `opt` after set_min_objective.
  nlopt::opt opt(Algorithm(settings.method), static_cast<unsigned>(n));
  opt.set_min_objective(Objective, &s);
  Configure(opt, lower, upper, settings, s.max_calls);
  nlopt::srand(static_cast<unsigned long>(settings.seed));
  std::vector<double> x = start;  // NLopt overwrites it; the adapter keeps its own best
  double f = NAN;
  try {
    return opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    return s.budget_exhausted ? nlopt::MAXEVAL_REACHED : nlopt::FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    *nlopt_error = e.what();
    return opt.last_optimize_result();
  }
}

// Why the run ended, in words.
std::string Termination(const State& s, nlopt::result result, const std::string& nlopt_error) {
  if (s.exception) return "failure: " + s.exception_message;
  if (s.interrupted) return "interrupted";
  if (!nlopt_error.empty()) return "failure: " + nlopt_error + " (" + ResultName(result) + ")";
  if (!s.have_best && s.calls > 0)
    return "failure: every evaluation failed (first: " + s.first_error + ")";
  return ResultName(result);
}

}  // namespace

SolverOutcome MinimiseWithNlopt(const NloptObjective& objective, const std::vector<double>& lower,
                                const std::vector<double>& upper,
                                const std::vector<std::string>& names, std::span<const double> u0,
                                const OptimizerSettings& settings, const NloptOptions& options) {
  const size_t n = u0.size();
  CheckArguments(lower, upper, names, n, settings.method);
  State s;
  s.objective = &objective;
  s.lower = &lower;
  s.upper = &upper;
  s.names = &names;
  s.options = &options;
  s.method = NloptMethodName(settings.method);
  s.out = options.progress ? options.progress : &std::cerr;
  s.x.assign(n, 0.0);
  s.max_calls = std::max(1, settings.max_evaluations);
  s.start = s.last_line = std::chrono::steady_clock::now();
  const long simulations_before = options.simulations ? options.simulations() : 0;

  std::vector<double> start(n);
  for (size_t i = 0; i < n; ++i) start[i] = std::clamp(u0[i], lower[i], upper[i]);
  std::string nlopt_error;
  const nlopt::result result = Optimize(s, lower, upper, start, settings, &nlopt_error);

  SolverOutcome outcome;
  outcome.u = s.have_best ? s.best_u : start;
  outcome.cost = s.have_best ? s.best_cost : NAN;
  outcome.iterations = s.calls;
  outcome.evaluations =
      options.simulations ? options.simulations() - simulations_before : static_cast<long>(s.calls);
  outcome.cost_history = std::move(s.history);
  outcome.termination = Termination(s, result, nlopt_error);
  outcome.success = s.have_best && !s.exception && !s.interrupted && nlopt_error.empty() &&
                    (result > 0 || result == nlopt::ROUNDOFF_LIMITED);

  std::ostringstream report;
  report << "NLopt " << NloptAlgorithmName(settings.method) << ": " << s.calls << " evaluations ("
         << s.failures << " failed), ";
  if (s.have_best)
    report << "first cost " << FormatSignificant(s.first_cost, 6) << ", best cost "
           << FormatSignificant(s.best_cost, 6);
  else
    report << "no successful evaluation";
  report << ", termination: " << outcome.termination;
  outcome.brief_report = report.str();
  if (!options.quiet) *s.out << outcome.brief_report << "\n" << std::flush;
  return outcome;
}

SolverOutcome SolveWithNlopt(const CalibrationProblem& problem, std::span<const double> u0,
                             const OptimizerSettings& settings, double band_hz) {
  const int n = problem.num_parameters();
  std::vector<double> lower(n), upper(n);
  std::vector<std::string> names(n);
  for (int i = 0; i < n; ++i) {
    const ParameterInfo& p = problem.parameters()[i];
    lower[i] = p.lower;
    upper[i] = p.upper;
    names[i] = p.name;
  }
  std::vector<double> residuals(problem.num_residuals());
  NloptObjective objective = [&](std::span<const double> u, double* cost, std::string* error) {
    if (!problem.Residuals(u, residuals, error, "residual", band_hz)) return false;
    double sum = 0.0;
    for (double r : residuals) sum += 0.5 * r * r;
    *cost = sum;
    return true;
  };
  NloptOptions options;
  options.to_physical = [&](int i, double u) { return problem.ToPhysical(i, u); };
  options.simulations = [&] { return static_cast<long>(problem.evaluations().size()); };
  SolverOutcome outcome = MinimiseWithNlopt(objective, lower, upper, names, u0, settings, options);
  if (outcome.termination == "NLOPT_MAXEVAL_REACHED")  // say it in words
    outcome.termination = "evaluation budget of " + std::to_string(settings.max_evaluations) +
                          " exhausted (optimizer.max_evaluations, per start; " +
                          outcome.termination + ")";
  return outcome;
}

}  // namespace wt::calib
