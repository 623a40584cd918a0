#include "track/support_law.h"

#include <algorithm>

namespace wt {

double SupportLaw::Spring(double s, double* slope) const {
  double k = stiffness, value = stiffness * s;
  if (kind == SupportLawKind::kBilinear && s > knee) {
    k = stiffness_beyond_knee;
    value = stiffness * knee + stiffness_beyond_knee * (s - knee);
  } else if (kind == SupportLawKind::kTable && !table_compression.empty()) {
    // Segment [x0, x1] holding s: (0, 0) then the table's points; the ends extend.
    const auto upper = std::upper_bound(table_compression.begin(), table_compression.end(), s);
    const size_t i = std::min<size_t>(upper - table_compression.begin(),
                                      table_compression.size() - 1);  // right end's index
    const double x1 = table_compression[i], f1 = table_force[i];
    const double x0 = i == 0 ? 0.0 : table_compression[i - 1];
    const double f0 = i == 0 ? 0.0 : table_force[i - 1];
    k = (f1 - f0) / (x1 - x0);
    value = f0 + k * (s - x0);
  }
  if (slope) *slope = k;
  return value;
}

double SupportLaw::Force(double compression, double rate, double* d_compression,
                         double* d_rate) const {
  const double s = compression - gap;
  auto none = [&]() {
    if (d_compression) *d_compression = 0.0;
    if (d_rate) *d_rate = 0.0;
    return 0.0;
  };
  if (one_sided() && s <= 0.0) return none();
  double slope = 0.0;
  const double force = Spring(s, &slope) + damping * rate;
  if (one_sided() && force < 0.0) return none();  // the damper of a one-sided element never pulls
  if (d_compression) *d_compression = slope;
  if (d_rate) *d_rate = damping;
  return force;
}

SupportLaw SupportLawOf(const SupportParams& support, int layer) {
  SupportLaw law;
  if (layer < 0) {
    law.kind = support.pad_law;
    law.stiffness = support.pad_stiffness;
    law.damping = support.pad_damping;
    law.gap = support.pad_gap;
    law.knee = support.pad_knee;
    law.stiffness_beyond_knee = support.pad_stiffness_beyond_knee;
    law.table_compression = support.pad_table_compression;
    law.table_force = support.pad_table_force;
    return law;
  }
  const auto j = static_cast<size_t>(layer);
  law.stiffness = support.ballast_stiffness[j];
  law.damping = support.ballast_damping[j];
  if (j < support.ballast_gap.size()) law.gap = support.ballast_gap[j];
  if (j < support.ballast_law.size()) law.kind = support.ballast_law[j];
  return law;
}

std::string SupportElementName(int layer, int layers) {
  if (layer < 0) return "pad";
  if (layer >= layers) return "subgrade";
  return "ballast" + std::to_string(layer + 1);
}

}  // namespace wt
