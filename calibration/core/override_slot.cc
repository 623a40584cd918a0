#include "core/override_slot.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "base/errors.h"
#include "base/format.h"
#include "model/case_io.h"

namespace wt::calib {
namespace {

constexpr std::string_view kPrefix = "track.sleeper_override[";

struct OverrideKey {
  size_t entry = 0;
  std::string field;            // e.g. "pad_stiffness", "ballast_stiffness"
  std::optional<size_t> index;  // [j] of a list field
};

std::optional<size_t> Index(std::string_view text) {
  size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<OverrideKey> Parse(const std::string& key) {
  if (key.compare(0, kPrefix.size(), kPrefix) != 0) return std::nullopt;
  const size_t close = key.find(']', kPrefix.size());
  if (close == std::string::npos || close + 1 >= key.size() || key[close + 1] != '.')
    return std::nullopt;
  OverrideKey k;
  const auto entry = Index(std::string_view(key).substr(kPrefix.size(), close - kPrefix.size()));
  if (!entry) return std::nullopt;
  k.entry = *entry;
  std::string rest = key.substr(close + 2);
  if (const size_t open = rest.find('['); open != std::string::npos) {
    if (rest.back() != ']') return std::nullopt;
    k.index = Index(std::string_view(rest).substr(open + 1, rest.size() - open - 2));
    if (!k.index) return std::nullopt;
    rest.resize(open);
  }
  k.field = rest;
  return k;
}

// The value of `k` in override `o`, nullptr when it has none.
double* ValueIn(SupportOverride& o, const OverrideKey& k) {
  auto scalar = [&](std::optional<double>& v) -> double* { return !k.index && v ? &*v : nullptr; };
  auto list = [&](std::optional<std::vector<double>>& v) -> double* {
    return k.index && v && *k.index < v->size() ? &(*v)[*k.index] : nullptr;
  };
  if (k.field == "pad_stiffness") return scalar(o.pad_stiffness);
  if (k.field == "pad_damping") return scalar(o.pad_damping);
  if (k.field == "sleeper_mass") return scalar(o.sleeper_mass);
  if (k.field == "pad_gap") return scalar(o.pad_gap);
  if (k.field == "ballast_gap") return list(o.ballast_gap);
  if (k.field == "ballast_mass") return list(o.ballast_mass);
  if (k.field == "ballast_stiffness") return list(o.ballast_stiffness);
  if (k.field == "ballast_damping") return list(o.ballast_damping);
  if (k.field == "shear_stiffness") return list(o.shear_stiffness);
  if (k.field == "shear_damping") return list(o.shear_damping);
  return nullptr;
}

}  // namespace

bool IsSleeperOverrideKey(const std::string& key) { return Parse(key).has_value(); }

std::optional<ParameterSlot> SleeperOverrideSlot(const std::string& key, const Case& c) {
  const std::optional<OverrideKey> k = Parse(key);
  if (!k || k->entry >= c.track.overrides.size()) return std::nullopt;
  Case probe = c;
  if (!ValueIn(probe.track.overrides[k->entry], *k)) return std::nullopt;
  std::string support_key = "track.support.";
  support_key += k->field;
  if (k->index) {  // appended piecewise: GCC 12 warns (-Wrestrict) on the temporary concatenation
    support_key += '[';
    support_key += std::to_string(*k->index);
    support_key += ']';
  }
  const auto support = CaseSchema().FindReal(support_key);
  if (!support) return std::nullopt;
  const Range range = support->field->value_range;
  const OverrideKey parsed = *k;
  return ParameterSlot([parsed, range, key](Case& target, double value, const std::string& source) {
    double* slot = ValueIn(target.track.overrides[parsed.entry], parsed);
    WT_CHECK(slot != nullptr, "a sleeper override without its free value");
    if (!std::isfinite(value) || !range.Contains(value))
      throw InputError(source, key,
                       "must be " + range.Describe() + ", got " + FormatWholeOrShortest(value));
    *slot = value;
  });
}

}  // namespace wt::calib
