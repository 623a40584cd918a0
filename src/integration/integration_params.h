// The choice of time integrator and its parameters (case section [integration]).
#pragma once

namespace wt {

enum class SchemeKind { kNewmark, kGeneralizedAlpha, kHht };

enum class SolverKind { kDirect, kModal };

struct IntegrationParams {
  SchemeKind scheme = SchemeKind::kNewmark;
  SolverKind solver = SolverKind::kDirect;
  double modal_cutoff_hz = 20000.0;  // Hz, highest complex mode kept by the modal solver
  double modal_basis_factor = 1.5;   // -, Ritz basis up to this multiple of the cutoff
  // Modal solver: a new track reuses the undamped Ritz basis of an earlier track of the same
  // mass and pattern (one subspace iteration) instead of a full eigensolution.
  bool modal_basis_reuse = false;
  // Modal solver: steps of up to this many simulation.time_step away from contact events; 1 is
  // the fixed step.
  int max_step_factor = 1;
  double rho_infinity = 0.8;  // generalized-alpha spectral radius at infinite frequency
  double hht_alpha = 0.05;    // HHT alpha in [0, 1/3]
};

}  // namespace wt
