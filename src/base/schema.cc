#include "base/schema.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "base/format.h"

namespace wt {

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::Describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (!has_min && !has_max) return "finite";
  if (min == max && !min_open && !max_open) return FormatWholeOrShortest(min);  // "must be 1"
  if (has_min && !has_max) return std::string(min_open ? "> " : ">= ") + FormatWholeOrShortest(min);
  if (!has_min) return std::string(max_open ? "< " : "<= ") + FormatWholeOrShortest(max);
  return std::string(min_open ? "(" : "[") + FormatWholeOrShortest(min) + ", " +
         FormatWholeOrShortest(max) + (max_open ? ")" : "]");
}

std::string SourceOf(const std::string& file, const toml::node& node) {
  const auto& begin = node.source().begin;
  if (begin.line == 0) return file;
  return file + ":" + std::to_string(begin.line);
}

SchemaStats& schema_stats() {
  static SchemaStats stats;
  return stats;
}

namespace {

// The name as a message shows it: control characters (a NUL would end the message) as \xNN.
std::string Printable(const std::string& name) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (const char ch : name) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte < 0x20 || byte == 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace

void RequirePlainName(const std::string& name, const std::string& source, const std::string& key,
                      bool allow_dots_and_spaces) {
  if (name.empty()) throw InputError(source, key, "must not be empty");
  for (const char ch : name) {
    const bool plain = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ||
                       (allow_dots_and_spaces && (ch == '.' || ch == ' '));
    if (!plain)
      throw InputError(source, key,
                       "'" + Printable(name) + "' may only contain letters, digits, " +
                           (allow_dots_and_spaces ? "'_', '-', '.' and spaces" : "'_' and '-'"));
  }
  if (name.front() == '.' || name.front() == ' ')
    throw InputError(source, key, "'" + Printable(name) + "' must not start with '.' or a space");
}

namespace schema_detail {

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a real number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string FormatRealList(const std::vector<double>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i)
    s += (i ? ", " : "") + FormatWholeOrShortest(values[i]);
  return s + "]";
}

void ThrowAt(const std::string& file, const toml::node& node, const std::string& where,
             const std::string& reason) {
  throw InputError(SourceOf(file, node), where, reason);
}

double DecodeReal(const toml::node& node, const Range& range, const std::string& file,
                  const std::string& where) {
  double value;
  if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    ThrowAt(file, node, where, "expected a real number, got " + TypeName(node));
  }
  if (!std::isfinite(value))
    ThrowAt(file, node, where, "must be finite, got " + FormatWholeOrShortest(value));
  if (!range.Contains(value))
    ThrowAt(file, node, where,
            "must be " + range.Describe() + ", got " + FormatWholeOrShortest(value));
  return value;
}

int DecodeInteger(const toml::node& node, const Range& range, const std::string& file,
                  const std::string& where) {
  const auto* i = node.as_integer();
  if (!i) ThrowAt(file, node, where, "expected an integer, got " + TypeName(node));
  const int64_t value = i->get();
  if (value < -2147483647 || value > 2147483647 || !range.Contains(static_cast<double>(value)))
    ThrowAt(file, node, where, "must be " + range.Describe() + ", got " + std::to_string(value));
  return static_cast<int>(value);
}

std::vector<double> DecodeRealList(const toml::node& node, const Range& range,
                                   const std::string& file, const std::string& where) {
  const toml::array* array = node.as_array();
  if (!array) ThrowAt(file, node, where, "expected a list of numbers, got " + TypeName(node));
  std::vector<double> values;
  values.reserve(array->size());
  for (size_t i = 0; i < array->size(); ++i)
    values.push_back(DecodeReal((*array)[i], range, file, where + "[" + std::to_string(i) + "]"));
  return values;
}

void InsertDotted(toml::table& table, const std::string& key, toml::node&& value) {
  toml::table* current = &table;
  size_t start = 0;
  for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    auto [it, inserted] = current->emplace<toml::table>(part);
    current = it->second.as_table();
    start = dot + 1;
  }
  current->insert_or_assign(key.substr(start), std::move(value));
}

toml::array ToArray(const std::vector<double>& values) {
  toml::array a;
  for (double v : values) a.push_back(v);
  return a;
}

}  // namespace schema_detail

namespace {

// One step of a path: a key and an optional array index ("stiffness[1]").
struct PathPart {
  std::string key;
  std::optional<size_t> index;
};

std::vector<PathPart> ParsePath(const std::string& path, const std::string& source) {
  std::vector<PathPart> parts;
  size_t start = 0;
  while (start <= path.size()) {
    size_t dot = path.find('.', start);
    if (dot == std::string::npos) dot = path.size();
    std::string token = path.substr(start, dot - start);
    PathPart part;
    const size_t bracket = token.find('[');
    if (bracket != std::string::npos) {
      if (token.back() != ']') throw InputError(source, path, "malformed index in key");
      const std::string digits = token.substr(bracket + 1, token.size() - bracket - 2);
      size_t index = 0;
      auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec != std::errc() || end != digits.data() + digits.size())
        throw InputError(source, path, "index '" + digits + "' is not a whole number");
      part.index = index;
      token = token.substr(0, bracket);
    }
    if (token.empty()) throw InputError(source, path, "empty key component");
    part.key = token;
    parts.push_back(part);
    start = dot + 1;
  }
  return parts;
}

}  // namespace

void SetByPath(toml::table& doc, const std::string& path, const std::string& value_text,
               const std::string& source) {
  // Parse the value as TOML; fall back to a bare string so that --set contact.model=point works.
  ++schema_stats().parses;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text);
  } catch (const toml::parse_error&) {
    const size_t first = value_text.find_first_not_of(" \t");
    const size_t last = value_text.find_last_not_of(" \t");
    parsed = toml::table{};
    parsed.insert("v", first == std::string::npos ? std::string()
                                                  : value_text.substr(first, last - first + 1));
  }
  toml::node& value = *parsed.get("v");
  const std::vector<PathPart> parts = ParsePath(path, source);
  toml::node* current = &doc;
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    toml::table* table = current->as_table();
    if (!table) throw InputError(source, path, "'" + parts[i].key + "' is inside a value");
    if (!parts[i].index) {
      if (last) {
        value.visit([&](auto&& v) { table->insert_or_assign(parts[i].key, std::move(v)); });
        return;
      }
      auto [it, inserted] = table->emplace<toml::table>(parts[i].key);
      current = &it->second;
      continue;
    }
    toml::array* array = table->get_as<toml::array>(parts[i].key);
    if (!array) {
      throw InputError(source, path,
                       "'" + parts[i].key + "' must be set in the case file before indexing it");
    }
    const size_t index = *parts[i].index;
    if (index >= array->size()) {
      throw InputError(source, path,
                       "index " + std::to_string(index) + " is out of range (the list has " +
                           std::to_string(array->size()) + " entries)");
    }
    if (last) {
      value.visit([&](auto&& v) {
        array->replace(array->begin() + static_cast<ptrdiff_t>(index), std::move(v));
      });
      return;
    }
    current = array->get(index);
  }
}

std::string ClosestKey(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = 4;  // at most 3 edits away
  for (const std::string& c : candidates) {
    // The distance is at least the difference in length: a long or mangled key costs nothing.
    const size_t length_gap = key.size() > c.size() ? key.size() - c.size() : c.size() - key.size();
    if (length_gap >= best_distance) continue;
    const size_t d = EditDistance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Also suggest a key whose last component matches (misplaced section).
  if (best.empty()) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    for (const std::string& c : candidates)
      if (c.size() >= leaf.size() && c.substr(c.rfind('.') + 1) == leaf) return c;
  }
  return best;
}

}  // namespace wt
