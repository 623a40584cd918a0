// A declaration of every input field, written once (deal.II style): key, kind, unit, default
// (the value in a default-constructed owner), range and doc string, and the cross-field rules
// next to the fields they read. It serves decoding a TOML table, encoding it back
// (case.resolved.toml), the generated configuration reference, typed edits of real values
// (calibration) and the validation of only the rules an edit concerns. A section's schema
// (e.g. Schema<RailParams>) is mounted into its aggregate's (Schema<Case>) under a prefix.
#pragma once

#include <toml++/toml.h>

#include <atomic>
#include <cstddef>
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

// Counts of TOML work, so that a test can show that a hot path does none: Schema::Decode and
// Encode calls (nested sub-schemas included), TOML texts parsed (SetByPath's value, a file).
struct SchemaStats {
  std::atomic<long> decodes{0};
  std::atomic<long> encodes{0};
  std::atomic<long> parses{0};
};
SchemaStats& schema_stats();

// Throws InputError(source, key, ...) unless `values` has `size` entries; `why` says why
// ("one per layer").
template <class T>
void RequireListSize(const std::vector<T>& values, size_t size, const std::string& source,
                     const std::string& key, const std::string& why);

// Names end up as CSV column names, JSON keys and (the case name) a folder name: letters,
// digits, '_', '-' (and with `allow_dots_and_spaces`, '.' and ' ', not leading).
void RequirePlainName(const std::string& name, const std::string& source, const std::string& key,
                      bool allow_dots_and_spaces);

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
    // Real and real-list fields only: the value (no index) or the list element `index`;
    // nullptr when there is no such value (an index on a real, none on a list, past the end,
    // an unset optional).
    std::function<double*(Owner& owner, std::optional<size_t> index)> real_ref;
    Range value_range;  // of the value or of each element (real kinds)
  };

  // One real value addressed by a path: a real key or an element of a real list
  // ("track.support.ballast_stiffness[1]"). Typed edits without TOML text (calibration).
  struct RealSlot {
    std::string path;
    const Field* field = nullptr;
    std::optional<size_t> index;
    // The value in `owner`, nullptr when it has none (see Field::real_ref).
    double* In(Owner& owner) const { return field->real_ref(owner, index); }
    // Sets the value after the field's range check: throws InputError(source, path, reason)
    // with the wording of a decoded value ("must be > 0, got -1"). WT_CHECKs that In() != 0.
    void Set(Owner& owner, double value, const std::string& source) const;
  };

  // A named cross-field check, declared with the fields it reads. `keys` are those fields'
  // keys (a key covers its list elements and sub-keys: "track.support" covers
  // "track.support.ballast_mass[0]"). The check throws InputError naming the key to change.
  struct Rule {
    std::string name;
    std::vector<std::string> keys;
    std::function<void(const Owner& owner, const std::string& source)> check;
  };

  // An array of tables, each decoded by a sub-schema (e.g. [[track.sleeper_override]]).
  struct TableArray {
    std::string key;
    std::string doc;
    // `where` is the array's key as errors name it (with the prefix of a mounted section).
    std::function<void(const toml::array&, Owner&, const std::string& file,
                       const std::string& where)>
        decode;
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
  // An unset optional choice inherits (sleeper overrides); a choice list holds one choice per
  // element (e.g. per ballast layer).
  template <class Enum>
  void OptionalChoice(std::string key, std::vector<std::pair<std::string, Enum>> choices,
                      std::string doc, std::function<std::optional<Enum>&(Owner&)> ref);
  template <class Enum>
  void ChoiceList(std::string key, std::vector<std::pair<std::string, Enum>> choices,
                  std::string doc, std::function<std::vector<Enum>&(Owner&)> ref);
  template <class Enum>
  void OptionalChoiceList(std::string key, std::vector<std::pair<std::string, Enum>> choices,
                          std::string doc,
                          std::function<std::optional<std::vector<Enum>>&(Owner&)> ref);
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

  // Adds a section's fields, arrays of tables and rules under `prefix` (e.g. "rail."): the
  // section's value is access(owner). Errors of decoding and of the rules name the full key.
  template <class Section>
  void Mount(const std::string& prefix, const Schema<Section>& section,
             std::function<Section&(Owner&)> access);
  void AddRule(std::string name, std::vector<std::string> keys,
               std::function<void(const Owner&, const std::string& source)> check);

  const std::vector<Field>& fields() const { return fields_; }
  const std::vector<Rule>& rules() const { return rules_; }
  const std::vector<TableArray>& table_arrays() const { return table_arrays_; }
  const Field* Find(const std::string& key) const;
  bool IsTableArray(const std::string& key) const;
  // The real value at `path` ("key" or "key[i]"); nullopt when `path` names no real field.
  std::optional<RealSlot> FindReal(const std::string& path) const;

  // Every rule in declaration order; the first that fails throws.
  void CheckRules(const Owner& owner, const std::string& source) const;
  // Only the rules that read one of `changed_paths` (keys or "key[i]"), in declaration order.
  void CheckRulesFor(const Owner& owner, const std::vector<std::string>& changed_paths,
                     const std::string& source) const;
  // Only the rules that read keys of the `sections` alone ("rail", "track": a rule that also
  // reads "output.rail_nodes" is skipped), in declaration order.
  void CheckRulesWithin(const Owner& owner, const std::vector<std::string>& sections,
                        const std::string& source) const;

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
  std::vector<Rule> rules_;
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
// After schema_impl.h, whose ThrowAt, TypeName and InsertDotted it uses (not sorted with it).
#include "base/schema_choice_impl.h"
