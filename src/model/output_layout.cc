#include "model/output_layout.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "base/errors.h"
#include "base/format.h"

namespace wt {

namespace {

using Q = ChannelQuantity;

// Where a quantity is measured, i.e. what its id's location names.
enum class Location { kNone, kRailPoint, kSleeper, kBallast, kMass, kSupportElement };

struct QuantityRow {
  const char* name;  // the id's first part
  ChannelQuantity quantity;
  const char* unit;
  const char* file;
  Location location;
  const char* label_suffix;  // after the location's label part ("node71", "sleeper8", mass)
};

// The channels of a run folder (docs/user-guide.md, "The run folder").
constexpr QuantityRow kQuantities[] = {
    {"rail_displacement", Q::kRailDisplacement, "m", "rail.csv", Location::kRailPoint,
     "_displacement"},
    {"rail_velocity", Q::kRailVelocity, "m/s", "rail.csv", Location::kRailPoint, "_velocity"},
    {"rail_accel", Q::kRailAccel, "m/s^2", "rail.csv", Location::kRailPoint, "_accel"},
    {"sleeper_displacement", Q::kSleeperDisplacement, "m", "track.csv", Location::kSleeper,
     "_displacement"},
    {"ballast_displacement", Q::kBallastDisplacement, "m", "track.csv", Location::kBallast,
     "_displacement"},
    {"sleeper_accel", Q::kSleeperAccel, "m/s^2", "track.csv", Location::kSleeper, "_accel"},
    {"wheel_position", Q::kWheelPosition, "m", "vehicle.csv", Location::kNone, ""},
    {"mass_displacement", Q::kMassDisplacement, "m", "vehicle.csv", Location::kMass,
     "_displacement"},
    {"mass_accel", Q::kMassAccel, "m/s^2", "vehicle.csv", Location::kMass, "_accel"},
    {"contact_force", Q::kContactForce, "N", "contact.csv", Location::kNone, ""},
    {"penetration", Q::kPenetration, "m", "contact.csv", Location::kNone, ""},
    {"penetration_rate", Q::kPenetrationRate, "m/s", "contact.csv", Location::kNone, ""},
    {"penetration_accel", Q::kPenetrationAccel, "m/s^2", "contact.csv", Location::kNone, ""},
    {"contact_length", Q::kContactLength, "m", "contact.csv", Location::kNone, ""},
    {"contact_position", Q::kContactPosition, "m", "contact.csv", Location::kNone, ""},
    {"support_force", Q::kSupportForce, "N", "track.csv", Location::kSupportElement,
     "_support_force"},
    {"support_compression", Q::kSupportCompression, "m", "track.csv", Location::kSupportElement,
     "_support_compression"},
    {"support_opening", Q::kSupportOpening, "m", "track.csv", Location::kSupportElement,
     "_support_opening"},
    {"support_contact", Q::kSupportContact, "1", "track.csv", Location::kSupportElement,
     "_support_contact"},
};

bool IsSupportElementQuantity(Q q) { return q >= Q::kSupportForce && q <= Q::kSupportContact; }

const QuantityRow& RowOf(ChannelQuantity quantity) {
  for (const QuantityRow& row : kQuantities)
    if (row.quantity == quantity) return row;
  WT_CHECK(false, "a channel quantity without its row");
}

// Labels: the stream's default 6 significant digits, as the run folders have always had them.
std::string LabelNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Ids: the shortest text that reads back to the same double.
std::string IdNumber(double x) { return FormatShortest(x); }

std::vector<std::string_view> Split(std::string_view id) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t colon = id.find(':', start);
    parts.push_back(id.substr(start, colon - start));
    if (colon == std::string_view::npos) return parts;
    start = colon + 1;
  }
}

// One "key=value" location part; returns false if `part` has another key.
template <typename T>
bool ReadPart(std::string_view part, std::string_view key, std::string_view id, T* value) {
  if (part.size() <= key.size() || part.substr(0, key.size()) != key || part[key.size()] != '=')
    return false;
  const std::string_view text = part.substr(key.size() + 1);
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  if (ec != std::errc() || end != text.data() + text.size() ||
      (std::is_floating_point_v<T> && !std::isfinite(static_cast<double>(*value))))
    throw InputError("channel", std::string(id), "cannot read '" + std::string(part) + "'");
  return true;
}

[[noreturn]] void Fail(std::string_view id, const std::string& reason) {
  throw InputError("channel", std::string(id), reason);
}

// The parsers fill the location, the canonical id and the label; CheckInModel the rest.
void ParseRailPoint(std::span<const std::string_view> parts, std::string_view id, ChannelInfo* c) {
  bool at_node = false, at_position = false;
  for (const std::string_view part : parts) {
    if (ReadPart(part, "node", id, &c->node)) {
      at_node = true;
    } else if (ReadPart(part, "x", id, &c->position)) {
      at_position = true;
    } else if (c->quantity == Q::kRailAccel && ReadPart(part, "lowpass_hz", id, &c->lowpass_hz)) {
      if (!(c->lowpass_hz > 0)) Fail(id, "lowpass_hz must be > 0");
    } else {
      Fail(id, "unexpected '" + std::string(part) + "' (a rail channel takes node=N or x=METRES" +
                   (c->quantity == Q::kRailAccel ? ", and lowpass_hz=HZ)" : ")"));
    }
  }
  if (at_node == at_position) Fail(id, "a rail channel needs one of node=N and x=METRES");
  if (at_node && c->node < 1) Fail(id, "node " + std::to_string(c->node) + " does not exist");
  c->id = RailChannelId(c->quantity, c->node, c->position, c->lowpass_hz);
  std::string label =
      at_node ? "node" + std::to_string(c->node) : "x" + LabelNumber(c->position) + "m";
  label += RowOf(c->quantity).label_suffix;
  if (c->lowpass_hz > 0) label += "_lp" + LabelNumber(c->lowpass_hz) + "Hz";
  c->label = std::move(label);
}

void ParseSupport(std::span<const std::string_view> parts, std::string_view id, ChannelInfo* c) {
  const bool ballast = c->quantity == Q::kBallastDisplacement;
  if (parts.size() != (ballast ? 2u : 1u) || !ReadPart(parts[0], "sleeper", id, &c->sleeper) ||
      (ballast && !ReadPart(parts[1], "layer", id, &c->layer)))
    Fail(id, ballast ? "a ballast channel needs sleeper=N:layer=L"
                     : "a sleeper channel needs sleeper=N");
  c->id = std::string(RowOf(c->quantity).name) + ":sleeper=" + std::to_string(c->sleeper);
  c->label = "sleeper" + std::to_string(c->sleeper);
  if (ballast) {
    c->id += ":layer=" + std::to_string(c->layer);
    c->label += "_ballast" + std::to_string(c->layer);
  }
  c->label += RowOf(c->quantity).label_suffix;
}

// sleeper=S:element=E; the element name is checked against the model (CheckSupportElement).
void ParseSupportElement(std::span<const std::string_view> parts, std::string_view id,
                         ChannelInfo* c) {
  constexpr std::string_view kElement = "element=";
  if (parts.size() != 2 || !ReadPart(parts[0], "sleeper", id, &c->sleeper) ||
      parts[1].substr(0, kElement.size()) != kElement || parts[1].size() == kElement.size())
    Fail(id, "a support channel needs sleeper=N:element=E (E: pad, ballast1.., subgrade)");
  c->element = parts[1].substr(kElement.size());
  c->id = std::string(RowOf(c->quantity).name) + ":sleeper=" + std::to_string(c->sleeper) +
          ":element=" + c->element;
  c->label =
      "sleeper" + std::to_string(c->sleeper) + "_" + c->element + RowOf(c->quantity).label_suffix;
}

// The element is one of the track's (pad, ballast1..ballastL, subgrade) and nonlinear.
void CheckSupportElement(std::string_view id, const OutputDimensions& d, ChannelInfo* c) {
  bool exists = c->element == "pad" || c->element == "subgrade";
  for (int layer = 1; layer <= d.ballast_layers; ++layer)
    exists = exists || c->element == "ballast" + std::to_string(layer);
  if (!exists)
    Fail(id, "no support element '" + c->element + "' (one of pad, " +
                 (d.ballast_layers > 0
                      ? "ballast1.." + ("ballast" + std::to_string(d.ballast_layers)) + ", "
                      : "") +
                 "subgrade)");
  for (size_t i = 0; i < d.nonlinear_supports.size(); ++i) {
    const SupportElementKey& key = d.nonlinear_supports[i];
    if (key.sleeper == c->sleeper && key.element == c->element) {
      c->support_index = static_cast<int>(i);
      return;
    }
  }
  std::string nonlinear;
  for (const SupportElementKey& key : d.nonlinear_supports)
    (nonlinear += nonlinear.empty() ? "" : ", ") +=
        "sleeper=" + std::to_string(key.sleeper) + ":element=" + key.element;
  Fail(id, "the " + c->element + " of sleeper " + std::to_string(c->sleeper) +
               " is linear; support channels are for nonlinear elements (" +
               (nonlinear.empty() ? "the track has none" : nonlinear) + ")");
}

void ParseMass(std::span<const std::string_view> parts, std::string_view id, ChannelInfo* c) {
  if (parts.size() != 1 || parts[0].empty()) Fail(id, "needs the mass name (vehicle.names)");
  c->mass = parts[0];
  c->id = std::string(RowOf(c->quantity).name) + ":" + c->mass;
  c->label = c->mass + RowOf(c->quantity).label_suffix;
}

void CheckInModel(std::string_view id, const OutputDimensions& d, ChannelInfo* c) {
  if (c->is_rail() && c->node > 0 && c->node > d.rail_nodes)
    Fail(id, "node " + std::to_string(c->node) + " does not exist (the rail has " +
                 std::to_string(d.rail_nodes) + " nodes)");
  if (c->is_rail() && c->node == 0 && !(c->position >= 0 && c->position <= d.rail_length))
    Fail(id, "x = " + LabelNumber(c->position) + " m is outside the rail (0 to " +
                 LabelNumber(d.rail_length) + " m)");
  const bool at_sleeper = c->quantity == Q::kSleeperDisplacement ||
                          c->quantity == Q::kBallastDisplacement ||
                          c->quantity == Q::kSleeperAccel || IsSupportElementQuantity(c->quantity);
  if (at_sleeper && (c->sleeper < 1 || c->sleeper > d.sleepers))
    Fail(id, "sleeper " + std::to_string(c->sleeper) + " does not exist " +
                 (d.discrete_supports ? "(the track has " + std::to_string(d.sleepers) + ")"
                                      : "(no discrete supports)"));
  if (c->quantity == Q::kBallastDisplacement && (c->layer < 1 || c->layer > d.ballast_layers))
    Fail(id, "layer " + std::to_string(c->layer) + " does not exist (the track has " +
                 std::to_string(d.ballast_layers) + " ballast layers)");
  if (IsSupportElementQuantity(c->quantity)) CheckSupportElement(id, d, c);
  if (!c->mass.empty()) {
    const auto it = std::find(d.masses.begin(), d.masses.end(), c->mass);
    if (it == d.masses.end()) Fail(id, "no vehicle mass named '" + c->mass + "'");
    c->mass_index = static_cast<int>(it - d.masses.begin());
  }
}

}  // namespace

std::string RailChannelId(ChannelQuantity quantity, int node, double x, double lowpass_hz) {
  std::string id = RowOf(quantity).name;
  id += node > 0 ? ":node=" + std::to_string(node) : ":x=" + IdNumber(x);
  if (lowpass_hz > 0) id += ":lowpass_hz=" + IdNumber(lowpass_hz);
  return id;
}

ChannelInfo ParseChannelId(std::string_view id) {
  const std::vector<std::string_view> parts = Split(id);
  const QuantityRow* row = nullptr;
  for (const QuantityRow& r : kQuantities)
    if (parts[0] == r.name) row = &r;
  if (!row) {
    std::string known;
    for (const QuantityRow& r : kQuantities) (known += known.empty() ? "" : ", ") += r.name;
    Fail(id, "unknown channel '" + std::string(parts[0]) + "' (one of " + known + ")");
  }
  ChannelInfo c;
  c.quantity = row->quantity;
  c.unit = row->unit;
  c.file = row->file;
  const std::span<const std::string_view> location(parts.begin() + 1, parts.end());
  switch (row->location) {
    case Location::kNone:
      if (!location.empty()) Fail(id, "takes no location");
      c.id = c.label = row->name;
      break;
    case Location::kRailPoint:
      ParseRailPoint(location, id, &c);
      break;
    case Location::kSleeper:
    case Location::kBallast:
      ParseSupport(location, id, &c);
      break;
    case Location::kMass:
      ParseMass(location, id, &c);
      break;
    case Location::kSupportElement:
      ParseSupportElement(location, id, &c);
      break;
  }
  return c;
}

ChannelInfo ResolveChannel(std::string_view id, const OutputDimensions& dimensions) {
  ChannelInfo c = ParseChannelId(id);
  CheckInModel(id, dimensions, &c);
  return c;
}

OutputLayout::OutputLayout(std::span<const std::string> ids, const OutputDimensions& dimensions,
                           std::span<const std::string> files)
    : files_(files.begin(), files.end()) {
  channels_.reserve(ids.size());
  std::vector<int> columns(files_.size(), 0);
  for (const std::string& id : ids) {
    ChannelInfo c = ResolveChannel(id, dimensions);
    const auto file = std::find(files_.begin(), files_.end(), c.file);
    c.group = static_cast<int>(file - files_.begin());
    if (file == files_.end()) {
      files_.push_back(c.file);
      columns.push_back(0);
    }
    c.column = columns[c.group]++;
    channels_.push_back(std::move(c));
  }
}

const ChannelInfo* OutputLayout::TryFind(std::string_view id) const {
  for (const ChannelInfo& c : channels_)
    if (c.id == id) return &c;
  return nullptr;
}

const ChannelInfo& OutputLayout::Find(std::string_view id) const {
  if (const ChannelInfo* c = TryFind(id)) return *c;
  // Not in its canonical spelling ("x=3.80", "lowpass_hz=5e3")?
  if (const ChannelInfo* c = TryFind(ParseChannelId(id).id)) return *c;
  Fail(id, "not among this run's outputs");
}

bool OutputRequest::IsValid(std::string* error) const {
  if (every < 1) {
    *error = "every must be >= 1";
    return false;
  }
  if (load_distribution_every < 0) {
    *error = "load_distribution_every must be >= 0";
    return false;
  }
  return true;
}

OutputRequest CaseOutputRequest(const Case& c, const OutputDimensions& dimensions) {
  OutputRequest request;
  request.every = c.output.every;
  request.load_distribution_every = c.output.load_distribution_every;
  request.files = {"rail.csv"};
  std::vector<std::string>& ids = request.channels;
  struct RailPoint {
    int node;
    double x;
  };
  std::vector<RailPoint> points;
  for (int node : c.output.rail_nodes) points.push_back({node, 0.0});
  for (double x : c.output.rail_positions) points.push_back({0, x});
  for (const RailPoint& p : points)
    for (Q q : {Q::kRailDisplacement, Q::kRailVelocity, Q::kRailAccel})
      ids.push_back(RailChannelId(q, p.node, p.x));
  // Low-passed at the full rate and decimated afterwards: decimated first, the undamped
  // Nyquist-rate oscillation of the highest beam modes would alias.
  const long steps = std::lround(c.simulation.duration / c.simulation.time_step);
  const double cutoff = c.output.rail_accel_lowpass_hz;
  if (cutoff > 0.0 && steps / c.output.every + 1 > 16)
    for (const RailPoint& p : points)
      ids.push_back(RailChannelId(Q::kRailAccel, p.node, p.x, cutoff));
  for (int sleeper : c.output.sleepers) {
    ids.push_back("sleeper_displacement:sleeper=" + std::to_string(sleeper));
    for (int layer = 1; layer <= dimensions.ballast_layers; ++layer)
      ids.push_back("ballast_displacement:sleeper=" + std::to_string(sleeper) +
                    ":layer=" + std::to_string(layer));
  }
  for (const SupportElementKey& key : dimensions.nonlinear_supports)
    for (const char* quantity :
         {"support_force", "support_compression", "support_opening", "support_contact"})
      ids.push_back(std::string(quantity) + ":sleeper=" + std::to_string(key.sleeper) +
                    ":element=" + key.element);
  ids.push_back("wheel_position");
  for (const std::string& mass : dimensions.masses) {
    ids.push_back("mass_displacement:" + mass);
    ids.push_back("mass_accel:" + mass);
  }
  for (const char* contact : {"contact_force", "penetration", "penetration_rate",
                              "penetration_accel", "contact_length", "contact_position"})
    ids.push_back(contact);
  return request;
}

}  // namespace wt
