#include "base/json.h"

namespace wt {

const Json& JsonMember(const Json& object, std::string_view key) {
  static const Json null;
  if (!object.is_object()) return null;
  const auto found = object.find(key);
  return found == object.end() ? null : *found;
}

const Json& JsonItems(const Json& array) {
  static const Json empty = Json::array();
  return array.is_array() ? array : empty;
}

double JsonNumberOr(const Json& value, double fallback) {
  return value.is_number() ? value.get<double>() : fallback;
}

std::string JsonStringOr(const Json& value, const std::string& fallback) {
  return value.is_string() ? value.get<std::string>() : fallback;
}

std::string DumpScriptSafe(const Json& value) {
  // The library escapes '"', '\\' and the control characters; the characters below appear in
  // its compact text only inside strings, so a pass over the whole text escapes exactly those.
  const std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    switch (ch) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      case '/':
        out += "\\/";
        break;
      default:
        // U+2028 and U+2029 are E2 80 A8 and E2 80 A9 in UTF-8.
        if (static_cast<unsigned char>(ch) == 0xE2 && i + 2 < text.size() &&
            static_cast<unsigned char>(text[i + 1]) == 0x80 &&
            (static_cast<unsigned char>(text[i + 2]) == 0xA8 ||
             static_cast<unsigned char>(text[i + 2]) == 0xA9)) {
          out += static_cast<unsigned char>(text[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
          i += 2;
        } else {
          out += ch;
        }
    }
  }
  return out;
}

Json TomlToJson(const toml::node& node) {
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_integer()) return v->get();
  if (const auto* v = node.as_boolean()) return v->get();
  if (const auto* v = node.as_string()) return v->get();
  if (const auto* a = node.as_array()) {
    Json array = Json::array();
    for (const toml::node& item : *a) array.push_back(TomlToJson(item));
    return array;
  }
  if (const auto* t = node.as_table()) {
    Json object = Json::object();
    for (const auto& [key, value] : *t) object[std::string(key.str())] = TomlToJson(value);
    return object;
  }
  return nullptr;
}

}  // namespace wt
