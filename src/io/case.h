// The case: every input of a simulation, as plain structs in SI units. The declarations in
// io/case_schema.cc give each field its key, default, range and doc string; loading, saving
// and docs/config-reference.md all come from there.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wheel/rail_irregularity.h"
#include "wheel/wheel_profile.h"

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
};

// Replaces some values of SupportParams at the listed sleepers (1-based).
struct SupportOverride {
  std::vector<int> sleepers;
  std::optional<double> pad_stiffness, pad_damping, sleeper_mass;
  std::optional<std::vector<double>> ballast_mass, ballast_stiffness, ballast_damping;
  std::optional<std::vector<double>> shear_stiffness, shear_damping;  // to the next sleeper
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

enum class ContactDamperMode { kContact, kNone };

struct VehicleParams {
  std::vector<std::string> names = {"contact_mass", "wheelset", "bogie", "car_body"};
  std::vector<double> masses = {110.0, 640.0, 700.0, 8743.0};  // kg, m_bg1..m_bg4 (bottom up)
  std::vector<double> stiffness = {56e6, 6.5e6, 2.55e6};       // N/m, k_bg12, k_bg23, k_bg34
  std::vector<double> damping = {50e3, 100e3, 10e3};           // N s/m, C_bg2, C_bg3, C_bg4
  double contact_damping = 44.2e3;                             // N s/m, C_bg1
  ContactDamperMode contact_damper = ContactDamperMode::kContact;
  double speed_kmh = 60.0;         // km/h, V
  double start_position = 1.6305;  // m, wheel centre x at t = 0 (node 31)
};

struct WheelParams {
  double radius = 0.495;                        // m, R_W0
  double youngs_modulus = 210e9;                // Pa, E_W
  double poisson_ratio = 0.30;                  // -, nu_W
  int harmonics = 201;                          // NH of eq. (6)
  ProfileKind profile = ProfileKind::kFourier;  // geometry used in the contact
  WheelDefect defect;
  double defect_angle = 4.7138;  // rad, defect centre ahead of the contact point at t = 0
};

enum class ContactModel { kPoint, kDistributed, kMinimumGap };
enum class HertzConstantMode { kFromRadius, kFixed };

struct ContactParams {
  ContactModel model = ContactModel::kDistributed;
  double exponent = 1.5;               // n of eq. (8)
  double restitution = 0.65;           // e of eq. (8)
  double max_penetration_rate = 10.0;  // m/s, delta_dot_max of eq. (8)
  HertzConstantMode hertz_constant_mode = HertzConstantMode::kFromRadius;
  double hertz_constant = 1.0e11;   // N/m^n, used when hertz_constant_mode = fixed
  double zone_half_width = 0.08;    // m, potential contact zone, each side of the wheel centre
  int points = 161;                 // NP, points across the zone (distributed, minimum_gap)
  double newton_tolerance = 1e-13;  // m, on the local displacements
  int max_iterations = 50;
};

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

struct SimulationParams {
  double duration = 0.4;    // s
  double time_step = 5e-6;  // s
  double gravity = 9.81;    // m/s^2
};

struct OutputParams {
  std::vector<int> rail_nodes = {31, 41, 51, 61, 71};  // 1-based node numbers
  std::vector<double> rail_positions;                  // m, extra rail points
  std::vector<int> sleepers = {4, 5, 6, 7, 8};         // 1-based, sleeper + ballast outputs
  int every = 1;                                       // write every n-th step
  double rail_accel_lowpass_hz = 5000;                 // Hz, 0 = off
  int load_distribution_every = 40;                    // steps between q(x) snapshots
};

struct Case {
  int format_version = 1;
  std::string name = "case";
  RailParams rail;
  TrackParams track;
  VehicleParams vehicle;
  WheelParams wheel;
  IrregularityParams irregularity;
  ContactParams contact;
  IntegrationParams integration;
  SimulationParams simulation;
  OutputParams output;
};

}  // namespace wt
