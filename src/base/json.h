// The project's one JSON library: nlohmann::json (Debian nlohmann-json3-dev), with objects in
// insertion order; a few null-safe accessors for reading the run folder's files; and the text
// of a value that is safe inside an HTML <script> element (the report's data blob).
#pragma once

#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace wt {

using Json = nlohmann::ordered_json;

// The member `key` of `object`, or a shared null when `object` is no object or has none (the
// library's const operator[] requires the key to exist).
const Json& JsonMember(const Json& object, std::string_view key);
// The elements of an array, or a shared empty array for any other value.
const Json& JsonItems(const Json& array);
// The number, or `fallback` when `value` is not a number.
double JsonNumberOr(const Json& value, double fallback);
// The string, or `fallback` when `value` is not a string.
std::string JsonStringOr(const Json& value, const std::string& fallback);

// Compact text of `value` that is safe inside an HTML <script> element: '<', '>' and '&' as
// \u003c, \u003e, \u0026 and '/' as \/ (so no "</script", "<!--" or "://" can appear), U+2028
// and U+2029 (line terminators of older JavaScript) as \u2028, \u2029. Non-finite numbers are
// null; invalid UTF-8 becomes U+FFFD.
std::string DumpScriptSafe(const Json& value);

// A TOML value as JSON: integers stay integers, tables become objects (in toml++'s key order).
Json TomlToJson(const toml::node& node);

}  // namespace wt
