// A small JSON value for the report: parsing the run folder's JSON files (summary.json,
// sweep.json, calibration.json) and writing the report's data blob. Objects keep their
// insertion order. Written text is safe inside an HTML <script> element: '<', '>' and '&' are
// escaped as \u003c, \u003e, \u0026, and '/' as \/ (so no "</script" and no "://" can appear).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wt::report {

class Json {
 public:
  // kNumbers: a packed array of numbers written with `digits` significant digits (decimated
  // traces); it reads back as an array.
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject, kNumbers };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool value) : kind_(Kind::kBool), boolean_(value) {}
  Json(double value) : kind_(Kind::kNumber), number_(value) {}
  Json(int value) : Json(static_cast<double>(value)) {}
  Json(int64_t value) : Json(static_cast<double>(value)) {}
  Json(size_t value) : Json(static_cast<double>(value)) {}
  Json(std::string value) : kind_(Kind::kString), string_(std::move(value)) {}
  Json(const char* value) : Json(std::string(value)) {}
  Json(std::string_view value) : Json(std::string(value)) {}

  static Json Array() { return Json(Kind::kArray); }
  static Json Object() { return Json(Kind::kObject); }
  // A packed number array; non-finite values are written as null; digits <= 0: the shortest
  // text that reads back exactly.
  static Json Numbers(std::vector<double> values, int digits = 6);

  // Throws std::runtime_error("offset N: reason") on malformed text.
  static Json Parse(std::string_view text);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_number() const { return kind_ == Kind::kNumber; }
  bool is_string() const { return kind_ == Kind::kString; }
  bool is_bool() const { return kind_ == Kind::kBool; }
  bool is_array() const { return kind_ == Kind::kArray || kind_ == Kind::kNumbers; }
  bool is_object() const { return kind_ == Kind::kObject; }

  double number() const { return number_; }
  bool boolean() const { return boolean_; }
  const std::string& string() const { return string_; }
  // The number, or `fallback` when this is not a number.
  double NumberOr(double fallback) const { return is_number() ? number_ : fallback; }
  const std::string& StringOr(const std::string& fallback) const {
    return is_string() ? string_ : fallback;
  }

  // Arrays (kArray only; kNumbers exposes numbers()).
  const std::vector<Json>& items() const { return items_; }
  void push_back(Json value);
  size_t size() const;
  const std::vector<double>& numbers() const { return numbers_; }
  int digits() const { return digits_; }

  // Objects.
  const std::vector<std::pair<std::string, Json>>& members() const { return members_; }
  // The member `key`, or nullptr (also when this is not an object).
  const Json* Find(std::string_view key) const;
  // The member `key`, or a shared null value.
  const Json& operator[](std::string_view key) const;
  // Sets (replaces or appends) the member `key`; turns a null value into an object.
  Json& Set(std::string key, Json value);

  // Compact text (no spaces), HTML-script safe.
  std::string Dump() const;
  void DumpTo(std::string* out) const;

 private:
  explicit Json(Kind kind) : kind_(kind) {}
  Kind kind_ = Kind::kNull;
  bool boolean_ = false;
  double number_ = 0.0;
  int digits_ = 6;
  std::string string_;
  std::vector<Json> items_;
  std::vector<double> numbers_;
  std::vector<std::pair<std::string, Json>> members_;
};

// Appends `value` with `digits` significant digits (shortest round-trip text when digits <= 0);
// "null" for a non-finite value.
void AppendJsonNumber(std::string* out, double value, int digits = 0);
// Appends `text` as a quoted, HTML-script-safe JSON string.
void AppendJsonString(std::string* out, std::string_view text);

}  // namespace wt::report
