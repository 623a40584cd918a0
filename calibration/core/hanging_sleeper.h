// Finding a hanging sleeper (docs/calibration.md, "Finding a hanging sleeper"): a spec whose
// model parameters are all support gaps of sleeper overrides (track.sleeper_override[i].
// ballast_gap[j] or .pad_gap) is screened before the fit: one candidate gap open at a time on a
// grid, the others at their lower bound, and the fit starts from the best; the result names the
// sleeper that hangs.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/analysis.h"
#include "core/problem.h"

namespace wt::calib {

// True for a free gap of a sleeper override.
bool IsSupportGapKey(const std::string& key);
// The spec's model parameters are two or more gaps and nothing else (offsets and gains may be
// fitted too).
bool FreesOnlyGaps(const CalibrationProblem& problem);

// The grid of one candidate's gap: kGapScreeningPoints values, geometric from a tenth of its
// upper bound (or its lower bound, if higher) to the upper bound.
inline constexpr int kGapScreeningPoints = 6;

struct GapScreening {
  std::vector<int> candidates;  // parameter indices (the gaps)
  std::vector<double> grid;     // per candidate: kGapScreeningPoints gaps (physical)
  std::vector<double> cost;     // per candidate and grid point, NaN if failed
  int best_candidate = -1;      // index into candidates
  double best_gap = NAN, best_cost = NAN;
  std::vector<double> start;  // u: the best point (offsets aligned at the neutral start)
};

// Aligns the offsets at `u0` (one simulation), then evaluates the cost of every candidate at
// every grid point, in problem.threads() threads. Progress to stderr.
GapScreening ScreenGaps(const CalibrationProblem& problem, const std::vector<double>& u0,
                        double envelope_hz);

// What a fit says about the gaps: the largest is the hanging sleeper's.
struct HangingSleeper {
  bool found = false;
  int parameter = -1;                      // index of the largest gap
  std::vector<int> sleepers;               // of its override entry (1-based)
  double gap = NAN, standard_error = NAN;  // m
  double others_max = 0.0;                 // m, the largest of the other gaps
  bool never_closes = false;               // its column of J is zero: the gap is only bounded below
  std::string line;                        // "hanging sleeper: 9, gap 1.21 mm +- 0.01 mm (SE); ..."
};
HangingSleeper DescribeHangingSleeper(const CalibrationProblem& problem,
                                      const FitAnalysis& analysis);

}  // namespace wt::calib
