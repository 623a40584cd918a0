#include "wheel/rail_irregularity.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "base/errors.h"
#include "base/format.h"

namespace wt {
namespace {

// As a stream prints it (%g, 6 digits).
std::string FormatIrregularityNumber(double value) { return FormatSignificant(value, 6); }

void RequireFinite(double value, const char* key) {
  if (!std::isfinite(value)) {
    throw InputError("case", key,
                     "must be a finite number, got " + FormatIrregularityNumber(value));
  }
}

}  // namespace

RailIrregularity::RailIrregularity(const IrregularityParams& params) : type_(params.type) {
  switch (params.type) {
    case IrregularityType::kNone:
      return;
    case IrregularityType::kHarmonic:
      RequireFinite(params.amplitude, "irregularity.amplitude");
      RequireFinite(params.phase, "irregularity.phase");
      if (!(std::isfinite(params.wavelength) && params.wavelength > 0.0)) {
        throw InputError("case", "irregularity.wavelength",
                         "wavelength must be positive and finite, got " +
                             FormatIrregularityNumber(params.wavelength) + " m");
      }
      amplitude_ = params.amplitude;
      wavenumber_ = 2.0 * std::numbers::pi / params.wavelength;
      phase_ = params.phase;
      return;
    case IrregularityType::kTable: {
      const std::vector<double>& x = params.table_x;
      const std::vector<double>& dz = params.table_dz;
      if (x.size() < 3) {
        throw InputError(
            "case", "irregularity.table_x",
            "an irregularity table needs at least 3 points, got " + std::to_string(x.size()));
      }
      if (dz.size() != x.size()) {
        throw InputError("case", "irregularity.table_dz",
                         "has " + std::to_string(dz.size()) +
                             " values but irregularity.table_x has " + std::to_string(x.size()));
      }
      for (std::size_t i = 0; i < x.size(); ++i) {
        RequireFinite(x[i], "irregularity.table_x");
        RequireFinite(dz[i], "irregularity.table_dz");
        if (i > 0 && !(x[i] > x[i - 1])) {
          throw InputError("case", "irregularity.table_x",
                           "positions must be strictly increasing, but x[" + std::to_string(i) +
                               "] = " + FormatIrregularityNumber(x[i]) + " m follows " +
                               FormatIrregularityNumber(x[i - 1]) + " m");
        }
      }
      x_ = x;
      dz_ = dz;
      // Natural cubic spline: moments M_i = dz''(x_i), M_0 = M_{n-1} = 0, from
      // h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}), d = divided
      // differences; tridiagonal, diagonally dominant, solved by the Thomas algorithm.
      const std::size_t n = x.size();
      std::vector<double> diagonal(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const double h_left = x[i] - x[i - 1], h_right = x[i + 1] - x[i];
        const double lower = h_left;
        diagonal[i] = 2.0 * (h_left + h_right);
        upper[i] = h_right;
        rhs[i] = 6.0 * ((dz[i + 1] - dz[i]) / h_right - (dz[i] - dz[i - 1]) / h_left);
        // Eliminate the sub-diagonal against row i - 1 (row 0 is M_0 = 0).
        const double factor = lower / diagonal[i - 1];
        diagonal[i] -= factor * upper[i - 1];
        rhs[i] -= factor * rhs[i - 1];
      }
      dz_second_derivative_.assign(n, 0.0);
      for (std::size_t i = n - 2; i >= 1; --i) {
        dz_second_derivative_[i] = (rhs[i] - upper[i] * dz_second_derivative_[i + 1]) / diagonal[i];
      }
      return;
    }
  }
  throw InputError("case", "irregularity.type", "unknown irregularity type");
}

IrregularitySample RailIrregularity::Evaluate(double x) const {
  switch (type_) {
    case IrregularityType::kNone:
      return {0.0, 0.0, 0.0};
    case IrregularityType::kHarmonic: {
      const double phase = wavenumber_ * x + phase_;
      const double sine = std::sin(phase), cosine = std::cos(phase);
      return {amplitude_ * sine, amplitude_ * wavenumber_ * cosine,
              -amplitude_ * wavenumber_ * wavenumber_ * sine};
    }
    case IrregularityType::kTable: {
      if (x < x_.front()) return {dz_.front(), 0.0, 0.0};
      if (x > x_.back()) return {dz_.back(), 0.0, 0.0};
      std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin();
      i = std::min(i, x_.size() - 1) - 1;  // segment [x_i, x_i+1]
      const double h = x_[i + 1] - x_[i];
      const double a = (x_[i + 1] - x) / h, b = 1.0 - a;
      const double m_left = dz_second_derivative_[i], m_right = dz_second_derivative_[i + 1];
      const double height = a * dz_[i] + b * dz_[i + 1] +
                            ((a * a * a - a) * m_left + (b * b * b - b) * m_right) * h * h / 6.0;
      const double slope = (dz_[i + 1] - dz_[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m_left +
                           (3.0 * b * b - 1.0) / 6.0 * h * m_right;
      const double curvature = a * m_left + b * m_right;
      return {height, slope, curvature};
    }
  }
  return {0.0, 0.0, 0.0};
}

double RailIrregularity::InverseRadius(double x) const {
  if (type_ == IrregularityType::kNone) return 0.0;
  const IrregularitySample sample = Evaluate(x);
  // Eq. (8): R_R = (1 + dz'^2)^(3/2) / dz''; sign chosen so a crest (dz'' < 0) is positive.
  const double stretch = 1.0 + sample.slope * sample.slope;
  return -sample.curvature / (stretch * std::sqrt(stretch));
}

}  // namespace wt
