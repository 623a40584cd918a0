#include "core/hanging_sleeper.h"

#include <algorithm>
#include <atomic>
#include <iostream>
#include <thread>

#include "base/format.h"
#include "base/interrupt.h"
#include "core/override_slot.h"
#include "model/simulation.h"
#include "track/support_law.h"

namespace wt::calib {
namespace {

// The override entry i of "track.sleeper_override[i]....".
int OverrideEntry(const std::string& key) {
  const size_t open = key.find('['), close = key.find(']');
  return std::stoi(key.substr(open + 1, close - open - 1));
}

// The support element a gap key frees: "pad", or the ballast spring ballast_gap[k] names
// (SupportElementName: "ballast1".."ballastL", "subgrade").
std::string GapElement(const std::string& key, int layers) {
  const size_t at = key.find("].ballast_gap[");
  if (at == std::string::npos) return "pad";
  return SupportElementName(std::stoi(key.substr(at + 14)), layers);
}

// The compression of that element of sleeper S at every step of a run of `c`; empty when the
// run cannot tell (the element is linear at this point, the run failed or was interrupted:
// the callers then skip what they would have derived from it).
std::vector<double> GapCompression(const Case& c, int sleeper, const std::string& key) {
  if (InterruptRequested()) return {};
  OutputRequest request;
  request.every = 1;
  request.load_distribution_every = 0;
  const int layers = static_cast<int>(c.track.support.ballast_mass.size());
  request.channels = {"support_compression:sleeper=" + std::to_string(sleeper) +
                      ":element=" + GapElement(key, layers)};
  try {
    Simulation simulation(c);
    return simulation.Run(request).Find(request.channels[0]).values;
  } catch (const std::exception&) {
    return {};
  }
}

std::string Millimetres(double metres) { return FormatSignificant(metres * 1e3, 4) + " mm"; }

}  // namespace

bool IsSupportGapKey(const std::string& key) {
  if (!IsSleeperOverrideKey(key)) return false;
  return key.find("].ballast_gap[") != std::string::npos ||
         (key.size() > 8 && key.compare(key.size() - 8, 8, ".pad_gap") == 0);
}

bool FreesOnlyGaps(const CalibrationProblem& problem) {
  int gaps = 0;
  for (const ParameterInfo& p : problem.parameters()) {
    if (p.kind != ParameterInfo::Kind::kModel) continue;
    if (!IsSupportGapKey(p.name) || p.log) return false;
    ++gaps;
  }
  return gaps >= 2;
}

namespace {

// 0.5 |r(u_k)|^2 of each point in the screening's band (NaN where the simulation failed), in
// problem.threads() threads.
std::vector<double> Costs(const CalibrationProblem& problem,
                          const std::vector<std::vector<double>>& points, double band_hz) {
  const int count = static_cast<int>(points.size());
  std::vector<double> cost(count, NAN);
  std::atomic<int> next{0};
  auto work = [&] {
    std::vector<double> r(problem.num_residuals());
    for (int i = next++; i < count; i = next++) {
      std::string failure;
      if (!problem.Residuals(points[i], r, &failure, "screening", band_hz)) continue;
      double sum = 0;
      for (double x : r) sum += 0.5 * x * x;
      cost[i] = sum;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, problem.threads()); ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  return cost;
}

int Lowest(const std::vector<double>& cost) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(cost.size()); ++i)
    if (std::isfinite(cost[i]) && (best < 0 || cost[i] < cost[best])) best = i;
  return best;
}

}  // namespace

GapScreening ScreenGaps(const CalibrationProblem& problem, const std::vector<double>& u0,
                        double envelope_hz) {
  GapScreening s;
  std::vector<double> base = u0;
  for (int j = 0; j < problem.num_parameters(); ++j) {
    const ParameterInfo& p = problem.parameters()[j];
    if (p.kind == ParameterInfo::Kind::kModel) {
      s.candidates.push_back(j);
      base[j] = p.lower;  // every gap closed but the candidate's
    }
  }
  std::string error;
  for (const OffsetAlignment& a : problem.AlignOffsets(base, envelope_hz, &error))
    base[a.parameter] = problem.ToScaled(a.parameter, a.offset);
  std::vector<std::vector<double>> points;
  for (int j : s.candidates) {
    const ParameterInfo& p = problem.parameters()[j];
    const double from = std::max(p.lower, 0.1 * p.upper);
    for (int k = 0; k < kGapScreeningPoints; ++k) {
      s.grid.push_back(from * std::pow(p.upper / from, k / (kGapScreeningPoints - 1.0)));
      points.push_back(base);
      points.back()[j] = s.grid.back();
    }
  }
  s.cost = Costs(problem, points, kGapScreeningBandHz);
  s.start = base;
  const int best = Lowest(s.cost);
  if (best < 0) return s;
  s.best_candidate = best / kGapScreeningPoints;
  const int j = s.candidates[s.best_candidate];
  const ParameterInfo& p = problem.parameters()[j];
  // The refinement: kGapRefinePoints evenly between the neighbours of the best point, twice.
  const int k = best % kGapScreeningPoints;
  double below = k > 0 ? s.grid[best - 1] : p.lower,
         above = k + 1 < kGapScreeningPoints ? s.grid[best + 1] : p.upper;
  s.best_gap = s.grid[best];
  s.best_cost = s.cost[best];
  for (int round = 0; round < kGapRefineRounds; ++round) {
    std::vector<double> gaps;
    points.clear();
    for (int i = 1; i <= kGapRefinePoints; ++i) {
      gaps.push_back(below + (above - below) * i / (kGapRefinePoints + 1.0));
      points.push_back(base);
      points.back()[j] = gaps.back();
    }
    const std::vector<double> cost = Costs(problem, points, kGapScreeningBandHz);
    const int i = Lowest(cost);
    const double step = (above - below) / (kGapRefinePoints + 1.0);
    if (i >= 0 && cost[i] < s.best_cost) {
      s.best_gap = gaps[i];
      s.best_cost = cost[i];
    }
    s.refined.insert(s.refined.end(), gaps.begin(), gaps.end());
    s.refined_cost.insert(s.refined_cost.end(), cost.begin(), cost.end());
    below = std::max(p.lower, s.best_gap - step);
    above = std::min(p.upper, s.best_gap + step);
  }
  s.start[j] = s.best_gap;
  std::cerr << "calibrate: gap screening (" << s.grid.size() + s.refined.size()
            << " simulations, residuals low-passed at " << kGapScreeningBandHz << " Hz): best "
            << p.name << " = " << Millimetres(s.best_gap) << ", cost "
            << FormatSignificant(s.best_cost, 6) << "\n";
  return s;
}

bool PolishHangingGap(const CalibrationProblem& problem, std::vector<double>& u, double* cost) {
  int j = -1;
  for (int i = 0; i < problem.num_parameters(); ++i)
    if (problem.parameters()[i].kind == ParameterInfo::Kind::kModel && (j < 0 || u[i] > u[j]))
      j = i;
  const std::string& name = problem.parameters()[j].name;
  const Case c = problem.CaseAt(u);
  const auto& sleepers = c.track.overrides[OverrideEntry(name)].sleepers;
  if (sleepers.size() != 1) return false;
  const std::vector<double> d = GapCompression(c, sleepers[0], name);
  double step = 0;
  for (size_t k = 1; k < d.size(); ++k)
    if (d[k - 1] < u[j] && d[k] >= u[j]) step = std::max(step, d[k] - d[k - 1]);
  if (!(step > 0)) return false;
  // The other gaps as fitted, and at their lower bounds (the fit can stop where a few um of them
  // make up for the largest's error: measured, 4.7 um and 3.6 um, cost 4 above the truth's).
  std::vector<double> closed = u;
  for (int i = 0; i < problem.num_parameters(); ++i)
    if (i != j && problem.parameters()[i].kind == ParameterInfo::Kind::kModel)
      closed[i] = problem.parameters()[i].lower;
  std::vector<std::vector<double>> points;
  for (const std::vector<double>* from : {&u, &closed})
    for (int m = -kGapPolishSteps; m <= kGapPolishSteps; ++m) {
      points.push_back(*from);
      points.back()[j] =
          std::clamp(u[j] + m * step, problem.parameters()[j].lower, problem.parameters()[j].upper);
    }
  const std::vector<double> costs = Costs(problem, points, 0.0);
  const int best = Lowest(costs);
  if (best < 0 || !(costs[best] < *cost)) return false;
  std::cerr << "calibrate: polish: " << name << " " << Millimetres(u[j]) << " -> "
            << Millimetres(points[best][j])
            << (best > 2 * kGapPolishSteps ? ", the other gaps at their lower bounds" : "")
            << " (steps of " << Millimetres(step) << "), cost " << FormatSignificant(*cost, 8)
            << " -> " << FormatSignificant(costs[best], 8) << "\n";
  u = points[best];
  *cost = costs[best];
  return true;
}

HangingSleeper DescribeHangingSleeper(const CalibrationProblem& problem,
                                      const FitAnalysis& analysis) {
  HangingSleeper h;
  for (int j = 0; j < static_cast<int>(analysis.parameters.size()); ++j) {
    const ParameterEstimate& e = analysis.parameters[j];
    if (!IsSupportGapKey(e.name)) continue;
    if (h.parameter < 0 || e.value > h.gap) {
      if (h.parameter >= 0) h.others_max = std::max(h.others_max, h.gap);
      h.parameter = j;
      h.gap = e.value;
      h.standard_error = e.standard_error;
    } else {
      h.others_max = std::max(h.others_max, e.value);
    }
  }
  if (h.parameter < 0) return h;
  h.found = true;
  std::vector<double> u = problem.InitialPoint();
  for (int j = 0; j < problem.num_parameters(); ++j)
    u[j] = problem.ToScaled(j, analysis.parameters[j].value);
  const Case c = problem.CaseAt(u);
  h.sleepers = c.track.overrides[OverrideEntry(analysis.parameters[h.parameter].name)].sleepers;
  h.noise_standard_error = h.standard_error;
  const std::vector<double> d =
      h.sleepers.size() == 1
          ? GapCompression(c, h.sleepers[0], analysis.parameters[h.parameter].name)
          : std::vector<double>{};
  if (!d.empty()) {
    // The largest change of the compression in a step where it reaches the gap.
    h.max_compression = *std::max_element(d.begin(), d.end());
    h.never_closes = h.max_compression < h.gap;
    for (size_t k = 1; k < d.size(); ++k)
      if (d[k - 1] < h.gap && d[k] >= h.gap) h.resolution = std::max(h.resolution, d[k] - d[k - 1]);
    // Gaps within one step's change close in the same step: a uniform error of that width.
    h.standard_error = std::hypot(h.standard_error, h.resolution / std::sqrt(12.0));
  }
  std::string names;
  for (int s : h.sleepers) names += (names.empty() ? "" : ",") + std::to_string(s);
  h.line = "hanging sleeper: " + names + ", gap " + Millimetres(h.gap);
  if (h.never_closes)
    h.line +=
        " (never closes in the run: the data say only gap >= " + Millimetres(h.max_compression) +
        ")";
  else if (std::isfinite(h.standard_error) && h.resolution > 0)
    h.line += " +- " + Millimetres(h.standard_error) + " (1 SE: noise " +
              Millimetres(h.noise_standard_error) + ", time step " + Millimetres(h.resolution) +
              ")";
  else if (std::isfinite(h.standard_error))
    h.line += " +- " + Millimetres(h.standard_error) + " (1 SE)";
  h.line += "; others <= " + Millimetres(h.others_max);
  return h;
}

}  // namespace wt::calib
