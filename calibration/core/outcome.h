// What an optimiser adapter returns.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace wt::calib {

struct SolverOutcome {
  std::vector<double> start;  // where the optimiser started (optimiser coordinates)
  std::vector<double> u;      // best point found (optimiser coordinates)
  double cost = NAN;          // 0.5 |r|^2 at u
  int iterations = 0;         // optimiser iterations (NLopt: objective evaluations)
  long evaluations = 0;       // residual evaluations (the problem's evaluation log's growth)
  std::string termination;    // the optimiser's reason, "interrupted", or "failure: ..."
  bool success = false;
  std::vector<double> cost_history;  // best cost after each iteration
  std::string brief_report;          // one or two lines
};

}  // namespace wt::calib
