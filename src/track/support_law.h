// The force-compression law of one support element (a pad, a ballast spring, the subgrade):
// the paper's linear spring and damper (eqs. 4-5), or the nonlinear element of its Fig. 1b
// (docs/theory.md, "Nonlinear supports"). With s = compression - gap (m, compression positive:
// the upper body moves down relative to the lower) and ds/dt its rate,
//
//   two-sided (gap 0, law linear, bilinear or table):  N = P(s) + c ds/dt,
//   one-sided (gap > 0 or law tensionless):            N = max(0, P(s) + c ds/dt) for s > 0,
//                                                       N = 0 for s <= 0,
//
// so that a one-sided element never pulls and its damper acts only while in contact. P is the
// spring's curve: k s (linear, tensionless); k s up to the knee, then k knee + k2 (s - knee)
// (bilinear); the piecewise-linear interpolation through (0, 0) and the table's points,
// extended by the first and the last segment's slopes (table).
#pragma once

#include <string>
#include <vector>

#include "track/track_params.h"

namespace wt {

struct SupportLaw {
  SupportLawKind kind = SupportLawKind::kLinear;
  double stiffness = 0.0;              // N/m, k: the linear value (also the assembled one)
  double damping = 0.0;                // N s/m, c
  double gap = 0.0;                    // m, >= 0
  double knee = 0.0;                   // m, > 0 (bilinear)
  double stiffness_beyond_knee = 0.0;  // N/m (bilinear)
  std::vector<double> table_compression, table_force;  // m, N (table): increasing, > 0

  bool one_sided() const { return gap > 0.0 || kind == SupportLawKind::kTensionless; }
  // False for the paper's linear spring, which the assembled matrices carry alone.
  bool nonlinear() const { return gap > 0.0 || kind != SupportLawKind::kLinear; }

  // The spring's curve P(s) (N) and dP/ds (N/m).
  double Spring(double s, double* slope) const;
  // The element's force N (N, compressive positive) at compression (m) and its rate (m/s), with
  // dN/dcompression and dN/drate (either may be null).
  double Force(double compression, double rate, double* d_compression, double* d_rate) const;
};

// The law of a pad or a ballast spring as SupportParams gives it. `layer` -1 is the pad, 0..L-1
// the ballast springs above each layer (k_s01, k_s12, ...), L the subgrade below the last.
SupportLaw SupportLawOf(const SupportParams& support, int layer);

// "pad", "ballast1".."ballastL" (the spring above layer j), "subgrade" (below the last layer).
std::string SupportElementName(int layer, int layers);

}  // namespace wt
