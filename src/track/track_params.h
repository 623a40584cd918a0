// Parameters of the rail and its supports (case sections [rail] and [track]), in SI units.
#pragma once

#include <optional>
#include <vector>

namespace wt {

enum class RailEnd { kFree, kPinned, kClamped };

struct RailParams {
  double youngs_modulus = 206e9;      // Pa, E_R
  double second_moment = 3.54e-5;     // m^4, J_R
  double mass_per_length = 65.0;      // kg/m, m_R
  double poisson_ratio = 0.30;        // -, nu_R (contact only)
  double axial_force = 0.0;           // N, F_a, tension positive (eq. 3)
  double foundation_stiffness = 0.0;  // N/m^2, k_S of eq. (3), continuous Winkler foundation
  double foundation_damping = 0.0;    // N s/m^2, viscous companion of k_S
  RailEnd end_condition = RailEnd::kFree;
};

// The force-compression law of a support element (track/support_law.h; docs/theory.md,
// "Nonlinear supports"). Linear is the paper's spring; the others are local nonlinearities.
enum class SupportLawKind {
  kLinear,       // F = k s + c ds/dt, pulls as well as pushes
  kTensionless,  // the same in compression, no force in tension (lift-off)
  kBilinear,     // k up to the knee, the second stiffness beyond it (a stiffening pad)
  kTable,        // piecewise linear through (0, 0) and the table's points
};

// Values of one rail seat's support column: pad, sleeper, ballast layers (paper Table 1).
struct SupportParams {
  double pad_stiffness = 140e6;                                          // N/m, k_pad
  double pad_damping = 45e3;                                             // N s/m, C_pad
  double sleeper_mass = 265.0;                                           // kg, m_sl
  std::vector<double> ballast_mass = {500.0, 300.0, 200.0};              // kg, m_s1..m_sL
  std::vector<double> ballast_stiffness = {180e6, 170e6, 160e6, 150e6};  // N/m, k_s01..k_sL(L+1)
  std::vector<double> ballast_damping = {90e3, 70e3, 60e3, 50e3};        // N s/m, C_s01..
  std::vector<double> shear_stiffness = {15e6, 16e6, 17e6};              // N/m, k_s11..k_sLL
  std::vector<double> shear_damping = {10e3, 13e3, 15e3};                // N s/m, C_s11..
  // Nonlinear elements: a gap > 0 (a void: no force until the compression exceeds it) makes an
  // element one-sided whatever its law. Empty ballast lists: every ballast spring linear.
  double pad_gap = 0.0;                              // m
  SupportLawKind pad_law = SupportLawKind::kLinear;  // of the pad
  double pad_knee = 0.0;                             // m, compression at the knee (bilinear)
  double pad_stiffness_beyond_knee = 0.0;            // N/m (bilinear)
  std::vector<double> pad_table_compression;         // m, increasing (table)
  std::vector<double> pad_table_force;               // N, increasing (table)
  std::vector<double> ballast_gap;                   // m, L+1 values like ballast_stiffness
  std::vector<SupportLawKind> ballast_law;           // L+1: linear or tensionless
};

// Replaces some values of SupportParams at the listed sleepers (1-based).
struct SupportOverride {
  std::vector<int> sleepers;
  std::optional<double> pad_stiffness, pad_damping, sleeper_mass;
  std::optional<std::vector<double>> ballast_mass, ballast_stiffness, ballast_damping;
  std::optional<std::vector<double>> shear_stiffness, shear_damping;  // to the next sleeper
  std::optional<double> pad_gap, pad_knee, pad_stiffness_beyond_knee;
  std::optional<SupportLawKind> pad_law;
  std::optional<std::vector<double>> pad_table_compression, pad_table_force, ballast_gap;
  std::optional<std::vector<SupportLawKind>> ballast_law;
};

struct TrackParams {
  int sleepers = 31;
  double sleeper_spacing = 0.5435;  // m, L_p
  int elements_per_bay = 10;
  bool discrete_supports = true;  // false: rail on its continuous foundation only
  bool self_weight = false;       // include gravity on the track masses
  SupportParams support;
  std::vector<SupportOverride> overrides;
};

}  // namespace wt
