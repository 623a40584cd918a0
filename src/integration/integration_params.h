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
  double rho_infinity = 0.8;         // generalized-alpha spectral radius at infinite frequency
  double hht_alpha = 0.05;           // HHT alpha in [0, 1/3]
};

}  // namespace wt
