// The optional and list kinds of Schema's choice fields (schema.h): OptionalChoice, ChoiceList,
// OptionalChoiceList. Included by schema.h after schema_impl.h.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/schema_impl.h"

namespace wt {

namespace schema_detail {

template <class Enum>
std::string ChoiceNames(const std::vector<std::pair<std::string, Enum>>& choices) {
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : ", ") + name;
  return names;
}

template <class Enum>
Enum DecodeChoice(const toml::node& n, const std::vector<std::pair<std::string, Enum>>& choices,
                  const std::string& names, const std::string& file, const std::string& where) {
  if (!n.is_string()) ThrowAt(file, n, where, "expected one of " + names + ", got " + TypeName(n));
  const std::string text = n.as_string()->get();
  for (const auto& [name, value] : choices)
    if (name == text) return value;
  ThrowAt(file, n, where, "'" + text + "' is not one of " + names);
}

template <class Enum>
std::vector<Enum> DecodeChoiceList(const toml::node& n,
                                   const std::vector<std::pair<std::string, Enum>>& choices,
                                   const std::string& names, const std::string& file,
                                   const std::string& where) {
  const toml::array* array = n.as_array();
  if (!array) ThrowAt(file, n, where, "expected a list of strings, got " + TypeName(n));
  std::vector<Enum> values;
  for (size_t i = 0; i < array->size(); ++i)
    values.push_back(
        DecodeChoice((*array)[i], choices, names, file, where + "[" + std::to_string(i) + "]"));
  return values;
}

template <class Enum>
std::string ChoiceName(Enum value, const std::vector<std::pair<std::string, Enum>>& choices) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return "?";
}

template <class Enum>
toml::array ChoiceArray(const std::vector<Enum>& values,
                        const std::vector<std::pair<std::string, Enum>>& choices) {
  toml::array a;
  for (Enum v : values) a.push_back(ChoiceName(v, choices));
  return a;
}

template <class Enum>
std::string FormatChoiceList(const std::vector<Enum>& values,
                             const std::vector<std::pair<std::string, Enum>>& choices) {
  std::string s = "[";
  for (Enum v : values) {
    if (s.size() > 1) s += ", ";
    s += "\"";
    s += ChoiceName(v, choices);
    s += "\"";
  }
  return s + "]";
}

}  // namespace schema_detail

template <class Owner>
template <class Enum>
void Schema<Owner>::OptionalChoice(std::string key,
                                   std::vector<std::pair<std::string, Enum>> choices,
                                   std::string doc,
                                   std::function<std::optional<Enum>&(Owner&)> ref) {
  const std::string names = schema_detail::ChoiceNames(choices);
  Field f = DescribedField(key, "choice", "", doc, names, true);
  f.decode = [ref, choices, names](const toml::node& n, Owner& o, const std::string& file,
                                   const std::string& where) {
    ref(o) = schema_detail::DecodeChoice(n, choices, names, file, where);
  };
  f.encode = [ref, choices, key](const Owner& o, toml::table& t) {
    const auto& v = ref(const_cast<Owner&>(o));
    if (v)
      schema_detail::InsertDotted(t, key,
                                  toml::value<std::string>(schema_detail::ChoiceName(*v, choices)));
  };
  f.to_text = [ref, choices](const Owner& o) {
    const auto& v = ref(const_cast<Owner&>(o));
    if (!v) return std::string("(inherited)");
    std::string text = "\"";
    text += schema_detail::ChoiceName(*v, choices);
    return text + "\"";
  };
  fields_.push_back(std::move(f));
}

template <class Owner>
template <class Enum>
void Schema<Owner>::ChoiceList(std::string key, std::vector<std::pair<std::string, Enum>> choices,
                               std::string doc, std::function<std::vector<Enum>&(Owner&)> ref) {
  const std::string names = schema_detail::ChoiceNames(choices);
  Field f = DescribedField(key, "choice list", "", doc, "each " + names);
  f.decode = [ref, choices, names](const toml::node& n, Owner& o, const std::string& file,
                                   const std::string& where) {
    ref(o) = schema_detail::DecodeChoiceList(n, choices, names, file, where);
  };
  f.encode = [ref, choices, key](const Owner& o, toml::table& t) {
    schema_detail::InsertDotted(t, key,
                                schema_detail::ChoiceArray(ref(const_cast<Owner&>(o)), choices));
  };
  f.to_text = [ref, choices](const Owner& o) {
    return schema_detail::FormatChoiceList(ref(const_cast<Owner&>(o)), choices);
  };
  fields_.push_back(std::move(f));
}

template <class Owner>
template <class Enum>
void Schema<Owner>::OptionalChoiceList(
    std::string key, std::vector<std::pair<std::string, Enum>> choices, std::string doc,
    std::function<std::optional<std::vector<Enum>>&(Owner&)> ref) {
  const std::string names = schema_detail::ChoiceNames(choices);
  Field f = DescribedField(key, "choice list", "", doc, "each " + names, true);
  f.decode = [ref, choices, names](const toml::node& n, Owner& o, const std::string& file,
                                   const std::string& where) {
    ref(o) = schema_detail::DecodeChoiceList(n, choices, names, file, where);
  };
  f.encode = [ref, choices, key](const Owner& o, toml::table& t) {
    const auto& v = ref(const_cast<Owner&>(o));
    if (v) schema_detail::InsertDotted(t, key, schema_detail::ChoiceArray(*v, choices));
  };
  f.to_text = [ref, choices](const Owner& o) {
    const auto& v = ref(const_cast<Owner&>(o));
    return v ? schema_detail::FormatChoiceList(*v, choices) : std::string("(inherited)");
  };
  fields_.push_back(std::move(f));
}

}  // namespace wt
