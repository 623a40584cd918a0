// A declaration of every input field, written once (deal.II style): key, kind, unit, default
// (the value in a default-constructed owner), range and doc string. It serves decoding a TOML
// table, encoding it back (case.resolved.toml) and the generated configuration reference.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace wt {

// Closed or open numeric range of a field (or of each element of a list field).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  static Range Any() { return {}; }
  static Range Positive() { return {0.0, Range{}.max, true, false}; }
  static Range NonNegative() { return {0.0, Range{}.max, false, false}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range AtLeast(double lo) { return {lo, Range{}.max, false, false}; }
  bool Contains(double v) const;
  std::string Describe() const;  // e.g. "> 0", "[0, 1]"
};

// Where a value came from, for error messages: "paper.toml:12" or "--set".
std::string SourceOf(const std::string& file, const toml::node& node);

template <class Owner>
class Schema {
 public:
  struct Field {
    std::string key;   // dotted, relative to the owner
    std::string kind;  // "real", "integer", "bool", "choice", "real list", ...
    std::string unit;
    std::string doc;
    std::string range;  // human-readable
    bool optional = false;
    // Decodes `node` into `owner`; throws InputError naming `where` on a wrong type or range.
    std::function<void(const toml::node& node, Owner& owner, const std::string& file,
                       const std::string& where)>
        decode;
    // Writes the owner's value (nothing for an unset optional) into `table` under its key.
    std::function<void(const Owner& owner, toml::table& table)> encode;
    // The owner's value as text (for the reference listing).
    std::function<std::string(const Owner& owner)> to_text;
  };

  // An array of tables, each decoded by a sub-schema (e.g. [[track.sleeper_override]]).
  struct TableArray {
    std::string key;
    std::string doc;
    std::function<void(const toml::array&, Owner&, const std::string& file)> decode;
    std::function<void(const Owner&, toml::table&)> encode;
    std::function<std::string()> reference;  // sub-schema listing
  };

  void Real(std::string key, std::string unit, Range range, std::string doc,
            std::function<double&(Owner&)> ref);
  void OptionalReal(std::string key, std::string unit, Range range, std::string doc,
                    std::function<std::optional<double>&(Owner&)> ref);
  void Integer(std::string key, Range range, std::string doc, std::function<int&(Owner&)> ref);
  void Bool(std::string key, std::string doc, std::function<bool&(Owner&)> ref);
  void Text(std::string key, std::string doc, std::function<std::string&(Owner&)> ref);
  template <class Enum>
  void Choice(std::string key, std::vector<std::pair<std::string, Enum>> choices, std::string doc,
              std::function<Enum&(Owner&)> ref);
  void RealList(std::string key, std::string unit, Range range, std::string doc,
                std::function<std::vector<double>&(Owner&)> ref);
  void OptionalRealList(std::string key, std::string unit, Range range, std::string doc,
                        std::function<std::optional<std::vector<double>>&(Owner&)> ref);
  void IntegerList(std::string key, Range range, std::string doc,
                   std::function<std::vector<int>&(Owner&)> ref);
  void TextList(std::string key, std::string doc,
                std::function<std::vector<std::string>&(Owner&)> ref);
  template <class Element>
  void Tables(std::string key, std::string doc, std::shared_ptr<const Schema<Element>> element,
              std::function<std::vector<Element>&(Owner&)> ref);

  const std::vector<Field>& fields() const { return fields_; }
  const std::vector<TableArray>& table_arrays() const { return table_arrays_; }
  const Field* Find(const std::string& key) const;
  bool IsTableArray(const std::string& key) const;

  // Decodes every leaf of `doc` into `owner`. Unknown keys, wrong types and out-of-range values
  // throw InputError with the file, line and key. `required` keys must be present.
  void Decode(const toml::table& doc, Owner& owner, const std::string& file,
              const std::vector<std::string>& required = {},
              const std::string& where_prefix = "") const;
  toml::table Encode(const Owner& owner) const;
  // Markdown table: key | kind | unit | default | range | meaning. With `by_section`, one table
  // per top-level section ("## `[rail]`"), each followed by its arrays of tables.
  std::string Reference(const Owner& defaults, bool by_section = false) const;

 private:
  // A field with its descriptive members set; the caller adds decode, encode and to_text.
  static Field DescribedField(std::string key, std::string kind, std::string unit, std::string doc,
                              std::string range, bool optional = false);

  std::vector<Field> fields_;
  std::vector<TableArray> table_arrays_;
};

// Sets `path` (dotted, with [i] indices, e.g. "track.support.ballast_stiffness[1]") in `doc` to
// `value_text`, parsed as a TOML value; an unparsable value is taken as a string. Creates
// intermediate tables. Throws InputError (source "--set") for a malformed path.
void SetByPath(toml::table& doc, const std::string& path, const std::string& value_text,
               const std::string& source = "--set");

// Closest key by edit distance, for "did you mean" hints ("" when none is close).
std::string ClosestKey(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace wt

#include "base/schema_impl.h"
