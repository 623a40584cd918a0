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
// Then the best candidate's gap, kGapRefinePoints evenly between the neighbours of its best
// point, kGapRefineRounds times (each round around the best so far).
inline constexpr int kGapRefinePoints = 6;
inline constexpr int kGapRefineRounds = 2;
// The screening's cost is that of the residuals low-passed here (the band stages' filter,
// core/problem.h): a sleeper closing its gap gives a sharp pulse whose time moves with the gap,
// and the full-band cost has a local minimum at every period of it (measured: the cost rises
// from 1.1943 to 1.1994 mm and falls again, truth 1.0 mm); low-passed, its valley is wider.
inline constexpr double kGapScreeningBandHz = 100.0;

struct GapScreening {
  std::vector<int> candidates;                // parameter indices (the gaps)
  std::vector<double> grid;                   // per candidate: kGapScreeningPoints gaps (physical)
  std::vector<double> cost;                   // per candidate and grid point, NaN if failed
  std::vector<double> refined, refined_cost;  // the refinement's gaps of the best candidate
  int best_candidate = -1;                    // index into candidates
  double best_gap = NAN, best_cost = NAN;
  std::vector<double> start;  // u: the best point (offsets aligned at the neutral start)
};

// Aligns the offsets at `u0` (one simulation), then evaluates the cost of every candidate at
// every grid point, then refines the best, in problem.threads() threads (costs in
// kGapScreeningBandHz). Progress to stderr.
GapScreening ScreenGaps(const CalibrationProblem& problem, const std::vector<double>& u0,
                        double envelope_hz);

// After the fit: the largest gap (a ballast gap of one sleeper) stepped by its resolution (the
// change of its spring's compression in the time step where it closes; one run) over
// +-kGapPolishSteps, with the other values as fitted and with the other gaps at their lower
// bounds, in the full band. At that scale the cost is a staircase (the closure falls in one step
// or the next) and the fit can stop where a few um of the other gaps make up for the largest's
// error (measured: 4.7 um of them, the largest 3.6 um = 4.8 steps off). Replaces u and *cost
// when a point is lower; returns whether it did.
inline constexpr int kGapPolishSteps = 8;
bool PolishHangingGap(const CalibrationProblem& problem, std::vector<double>& u, double* cost);

// What a fit says about the gaps: the largest is the hanging sleeper's.
struct HangingSleeper {
  bool found = false;
  int parameter = -1;                      // index of the largest gap
  std::vector<int> sleepers;               // of its override entry (1-based)
  double gap = NAN, standard_error = NAN;  // m
  double others_max = 0.0;                 // m, the largest of the other gaps
  // A ballast gap of one sleeper: one run at the fit records the top spring's compression.
  double max_compression = NAN;  // m, its largest
  bool never_closes = false;     // below the gap: nothing depends on it, gap >= max_compression
  double resolution = 0.0;       // m, its largest change in a step where it reaches the gap
  // standard_error = hypot(the fit's SE, resolution / sqrt(12)); this is the fit's alone.
  double noise_standard_error = NAN;
  std::string line;  // "hanging sleeper: 9, gap 1.21 mm +- 0.01 mm (SE); ..."
};
HangingSleeper DescribeHangingSleeper(const CalibrationProblem& problem,
                                      const FitAnalysis& analysis);

}  // namespace wt::calib
