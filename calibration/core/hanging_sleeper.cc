#include "core/hanging_sleeper.h"

#include <algorithm>
#include <atomic>
#include <iostream>
#include <thread>

#include "base/format.h"
#include "core/override_slot.h"

namespace wt::calib {
namespace {

// The override entry i of "track.sleeper_override[i]....".
int OverrideEntry(const std::string& key) {
  const size_t open = key.find('['), close = key.find(']');
  return std::stoi(key.substr(open + 1, close - open - 1));
}

std::string Millimetres(double metres) { return FormatSignificant(metres * 1e3, 3) + " mm"; }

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
  for (int j : s.candidates) {
    const ParameterInfo& p = problem.parameters()[j];
    const double from = std::max(p.lower, 0.1 * p.upper);
    for (int k = 0; k < kGapScreeningPoints; ++k)
      s.grid.push_back(from * std::pow(p.upper / from, k / (kGapScreeningPoints - 1.0)));
  }
  const int count = static_cast<int>(s.grid.size());
  s.cost.assign(count, NAN);
  std::atomic<int> next{0};
  auto work = [&] {
    std::vector<double> r(problem.num_residuals());
    for (int i = next++; i < count; i = next++) {
      std::vector<double> u = base;
      u[s.candidates[i / kGapScreeningPoints]] = s.grid[i];
      std::string failure;
      if (!problem.Residuals(u, r, &failure, "screening")) continue;
      double cost = 0;
      for (double x : r) cost += 0.5 * x * x;
      s.cost[i] = cost;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, problem.threads()); ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  int best = -1;
  for (int i = 0; i < count; ++i)
    if (std::isfinite(s.cost[i]) && (best < 0 || s.cost[i] < s.cost[best])) best = i;
  s.start = base;
  if (best < 0) return s;
  s.best_candidate = best / kGapScreeningPoints;
  s.best_gap = s.grid[best];
  s.best_cost = s.cost[best];
  s.start[s.candidates[s.best_candidate]] = s.best_gap;
  std::cerr << "calibrate: gap screening (" << count << " simulations): best "
            << problem.parameters()[s.candidates[s.best_candidate]].name << " = "
            << Millimetres(s.best_gap) << ", cost " << FormatSignificant(s.best_cost, 6) << "\n";
  return s;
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
      h.never_closes = e.sensitivity == 0.0;
    } else {
      h.others_max = std::max(h.others_max, e.value);
    }
  }
  if (h.parameter < 0) return h;
  h.found = true;
  const Case c = problem.CaseAt(problem.InitialPoint());
  h.sleepers = c.track.overrides[OverrideEntry(analysis.parameters[h.parameter].name)].sleepers;
  std::string names;
  for (int s : h.sleepers) names += (names.empty() ? "" : ",") + std::to_string(s);
  h.line = "hanging sleeper: " + names + ", gap " + Millimetres(h.gap);
  if (h.never_closes)
    h.line += " (never closes in the run: the data say only gap >= " + Millimetres(h.gap) + ")";
  else if (std::isfinite(h.standard_error))
    h.line += " +- " + Millimetres(h.standard_error) + " (1 SE)";
  h.line += "; others <= " + Millimetres(h.others_max);
  return h;
}

}  // namespace wt::calib
