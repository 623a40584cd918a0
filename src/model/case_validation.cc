// The case's cross-section rules and the whole-case validation.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "contact/hertz_law.h"
#include "model/case_io.h"
#include "model/case_rules.h"
#include "track/track_schema.h"

namespace wt {

double EstimateMemoryBytes(const Case& c) {
  const double nodes = (c.track.sleepers - 1.0) * c.track.elements_per_bay + 1;
  const double layers = static_cast<double>(c.track.support.ballast_mass.size());
  const double dofs = 2 * nodes +
                      (c.track.discrete_supports ? c.track.sleepers * (1 + layers) : 0) +
                      c.vehicle.masses.size();
  const double steps = std::ceil(c.simulation.duration / c.simulation.time_step);
  const double element = c.track.sleeper_spacing / c.track.elements_per_bay;
  const double travel =
      c.vehicle.speed_kmh / 3.6 * c.simulation.duration + 2 * c.contact.zone_half_width;
  const double responses = (2 * (travel / element + 3) + 1) * dofs * 8;  // dense unit responses
  const double matrices = 3 * dofs * 60 * 8;                             // M, C, K, factor
  const double channels = 3.0 * (c.output.rail_nodes.size() + c.output.rail_positions.size() + 1) +
                          c.output.sleepers.size() * (1 + layers) + 2.0 * c.vehicle.masses.size() +
                          12;
  const double records = steps / c.output.every * channels * 8 + steps * 4 * 8;
  const double snapshots = steps / c.output.load_distribution_every * c.contact.points * 8;
  // channels.h5 is built in memory before it is written (io/channels_hdf5.h): at most the
  // uncompressed numbers, and as much again while the file image is copied out.
  const double hdf5_image =
      c.output.format == OutputFormat::kCsv ? 0.0 : 2.0 * (records + snapshots);
  return responses + matrices + records + snapshots + hdf5_image;
}

namespace {

// Physical memory of the machine (bytes), or 0 when unknown.
double PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_size > 0 ? static_cast<double>(pages) * page_size : 0.0;
}

std::string FormatGigabytes(double bytes) {
  std::ostringstream text;
  text.precision(3);
  text << bytes / 1e9 << " GB";
  return text.str();
}

}  // namespace

namespace case_rules {

void CheckName(const Case& c, const std::string& source) {
  RequirePlainName(c.name, source, "name", true);
}

void CheckMemory(const Case& c, const std::string& source) {
  const double steps = c.simulation.duration / c.simulation.time_step;
  if (steps < 1.0)
    throw InputError(source, "simulation.duration",
                     "must be at least one time step (simulation.time_step = " +
                         FormatWholeOrShortest(c.simulation.time_step) + " s)");
  if (steps > 2e8)
    throw InputError(
        source, "simulation.time_step",
        "more than 2e8 steps (" + FormatWholeOrShortest(std::ceil(steps)) + ") is not supported");
  const double memory = EstimateMemoryBytes(c);
  const double physical = PhysicalMemoryBytes();
  const double limit = physical > 0.0 ? std::min(8e9, 0.75 * physical) : 8e9;
  if (memory > limit) {
    const long long nodes = (c.track.sleepers - 1LL) * c.track.elements_per_bay + 1;
    std::ostringstream m;
    m << "the run would need about " << FormatGigabytes(memory) << " of memory (limit "
      << FormatGigabytes(limit) << "): " << nodes << " rail nodes (" << c.track.sleepers
      << " sleepers x " << c.track.elements_per_bay
      << " elements per bay); reduce track.sleepers, track.elements_per_bay, "
         "simulation.duration or the output rate";
    throw InputError(source, c.track.sleepers > 1000 ? "track.sleepers" : "track.elements_per_bay",
                     m.str());
  }
}

void CheckContactZone(const Case& c, const std::string& source) {
  const VehicleParams& v = c.vehicle;
  // Geometry of the run: the contact zone must stay on the modelled rail.
  const double rail_length = (c.track.sleepers - 1) * c.track.sleeper_spacing;
  const double speed = v.speed_kmh / 3.6;
  const double end_position = v.start_position + speed * c.simulation.duration;
  const double zone = c.contact.zone_half_width;
  if (v.start_position - zone < 0.0 || end_position + zone > rail_length) {
    std::ostringstream m;
    m << "the wheel's contact zone would leave the modelled rail (0 to " << rail_length
      << " m): it spans " << v.start_position - zone << " to " << end_position + zone
      << " m during the run; move vehicle.start_position, lower vehicle.speed_kmh, shorten "
         "simulation.duration or add sleepers";
    const bool starts_off = v.start_position - zone < 0.0;
    throw InputError(source, starts_off ? "vehicle.start_position" : "simulation.duration",
                     m.str());
  }
  if (zone >= c.wheel.radius)
    throw InputError(source, "contact.zone_half_width", "must be smaller than the wheel radius");
  if (c.contact.model == ContactModel::kPoint) return;
  if (c.wheel.defect.type != DefectType::kNone && c.wheel.defect.type != DefectType::kTable &&
      zone < 0.5 * c.wheel.defect.length) {
    throw InputError(source, "contact.zone_half_width",
                     "must cover half the flat length (" +
                         FormatWholeOrShortest(0.5 * c.wheel.defect.length) +
                         " m) so that both corners of the flat can touch the rail");
  }
  // The rays of the zone touch at most floor(reach / h) + 2 beam elements (h the element
  // length), each node with 2 unknowns, plus the wheel: all must fit in the local contact solve.
  double largest_radius = c.wheel.radius;
  if (c.wheel.defect.type == DefectType::kTable)
    for (double deviation : c.wheel.defect.table_deviation)
      largest_radius = std::max(largest_radius, c.wheel.radius + deviation);
  const double reach = 2 * zone * largest_radius / c.wheel.radius;
  const double element = c.track.sleeper_spacing / c.track.elements_per_bay;
  const int elements = static_cast<int>(std::floor(reach / element)) + 2;
  const int max_elements = MaxContactElements();
  if (elements > max_elements) {
    const int max_per_bay =
        static_cast<int>(std::floor((max_elements - 1) * c.track.sleeper_spacing / reach - 1e-9));
    std::ostringstream m;
    m << "the contact zone (" << reach << " m) spans up to " << elements << " beam elements of "
      << element << " m, but the contact solve takes at most " << max_elements
      << "; use track.elements_per_bay <= " << std::max(1, max_per_bay)
      << " or a smaller contact.zone_half_width";
    throw InputError(source, "track.elements_per_bay", m.str());
  }
}

void CheckOutputs(const Case& c, const std::string& source) {
  const double rail_length = (c.track.sleepers - 1) * c.track.sleeper_spacing;
  const int nodes = (c.track.sleepers - 1) * c.track.elements_per_bay + 1;
  for (size_t i = 0; i < c.output.rail_nodes.size(); ++i) {
    const int n = c.output.rail_nodes[i];
    if (n > nodes)
      throw InputError(source, "output.rail_nodes[" + std::to_string(i) + "]",
                       "node " + std::to_string(n) + " does not exist (the rail has " +
                           std::to_string(nodes) + " nodes)");
  }
  for (size_t i = 0; i < c.output.rail_positions.size(); ++i) {
    const double x = c.output.rail_positions[i];
    if (x > rail_length)
      throw InputError(source, "output.rail_positions[" + std::to_string(i) + "]",
                       "position " + FormatWholeOrShortest(x) + " m is beyond the rail end at " +
                           FormatWholeOrShortest(rail_length) + " m");
  }
  for (size_t i = 0; i < c.output.sleepers.size(); ++i) {
    const int sl = c.output.sleepers[i];
    const std::string key = "output.sleepers[" + std::to_string(i) + "]";
    if (!c.track.discrete_supports)
      throw InputError(source, key,
                       "there are no sleepers to record with track.discrete_supports = false");
    if (sl > c.track.sleepers)
      throw InputError(source, key,
                       "sleeper " + std::to_string(sl) + " does not exist (the track has " +
                           std::to_string(c.track.sleepers) + ")");
  }
}

// The time step must resolve the wheel bouncing on the contact spring (at 3x the static load)
// with at least 20 steps a period.
void CheckTimeStep(const Case& c, const std::string& source) {
  const double dt = c.simulation.time_step;
  double weight = 0.0;
  for (double m : c.vehicle.masses) weight += m * std::max(c.simulation.gravity, 1.0);
  const double k =
      c.contact.hertz_constant_mode == HertzConstantMode::kFixed
          ? c.contact.hertz_constant
          : HertzConstant(c.rail.youngs_modulus, c.rail.poisson_ratio, c.wheel.youngs_modulus,
                          c.wheel.poisson_ratio, c.wheel.radius);
  const double n = c.contact.exponent;
  const double load = 3 * weight;
  const double tangent = n * k * std::pow(load / k, (n - 1) / n);
  const double period = 2 * std::numbers::pi * std::sqrt(c.vehicle.masses[0] / tangent);
  if (dt > period / 20) {
    std::ostringstream m;
    m << "time step " << dt << " s cannot resolve the contact: the contact mass on the Hertz "
      << "spring has a period of " << period << " s, so dt must be <= " << period / 20 << " s";
    throw InputError(source, "simulation.time_step", m.str());
  }
  const double nyquist = 0.5 / (dt * c.output.every);
  if (c.output.rail_accel_lowpass_hz >= nyquist) {
    std::ostringstream m;
    m << "cut-off must be below the output Nyquist frequency " << nyquist
      << " Hz (1 / (2 simulation.time_step output.every))";
    throw InputError(source, "output.rail_accel_lowpass_hz", m.str());
  }
}

}  // namespace case_rules

void ValidateCase(const Case& c, const std::string& source) { CaseSchema().CheckRules(c, source); }

void ValidateChangedFields(const Case& c, const std::vector<std::string>& changed_paths,
                           const std::string& source) {
  CaseSchema().CheckRulesFor(c, changed_paths, source);
}

}  // namespace wt
