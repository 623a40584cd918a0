#include "report/json.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace wt::report {

namespace {

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Json Document() {
    Json value = Value(0);
    Space();
    if (at_ != text_.size()) Fail("trailing text after the JSON value");
    return value;
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const {
    throw std::runtime_error("offset " + std::to_string(at_) + ": " + reason);
  }
  void Space() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  bool Take(char ch) {
    Space();
    if (at_ < text_.size() && text_[at_] == ch) {
      ++at_;
      return true;
    }
    return false;
  }
  void Expect(char ch) {
    if (!Take(ch)) Fail(std::string("expected '") + ch + "'");
  }
  static void AppendUtf8(std::string* out, uint32_t code) {
    if (code < 0x80) {
      *out += static_cast<char>(code);
    } else if (code < 0x800) {
      *out += static_cast<char>(0xC0 | (code >> 6));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      *out += static_cast<char>(0xE0 | (code >> 12));
      *out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      *out += static_cast<char>(0xF0 | (code >> 18));
      *out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      *out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }
  uint32_t Hex4() {
    if (at_ + 4 > text_.size()) Fail("truncated \\u escape");
    uint32_t code = 0;
    for (int i = 0; i < 4; ++i) {
      const char ch = text_[at_++];
      code <<= 4;
      if (ch >= '0' && ch <= '9')
        code |= ch - '0';
      else if (ch >= 'a' && ch <= 'f')
        code |= ch - 'a' + 10;
      else if (ch >= 'A' && ch <= 'F')
        code |= ch - 'A' + 10;
      else
        Fail("bad \\u escape");
    }
    return code;
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (true) {
      if (at_ >= text_.size()) Fail("unterminated string");
      const char ch = text_[at_++];
      if (ch == '"') return out;
      if (static_cast<unsigned char>(ch) < 0x20) Fail("control character in a string");
      if (ch != '\\') {
        out += ch;
        continue;
      }
      if (at_ >= text_.size()) Fail("unterminated string");
      const char escaped = text_[at_++];
      switch (escaped) {
        case '"':
        case '\\':
        case '/':
          out += escaped;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          uint32_t code = Hex4();
          if (code >= 0xD800 && code < 0xDC00 && at_ + 6 <= text_.size() && text_[at_] == '\\' &&
              text_[at_ + 1] == 'u') {
            at_ += 2;
            const uint32_t low = Hex4();
            if (low >= 0xDC00 && low < 0xE000)
              code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            else
              Fail("bad surrogate pair");
          }
          AppendUtf8(&out, code);
          break;
        }
        default:
          Fail("bad escape");
      }
    }
  }
  Json Value(int depth) {
    if (depth > 256) Fail("nested too deeply");
    Space();
    if (at_ >= text_.size()) Fail("unexpected end");
    const char ch = text_[at_];
    if (ch == '{') {
      ++at_;
      Json object = Json::Object();
      if (Take('}')) return object;
      do {
        Space();
        std::string key = String();
        Expect(':');
        object.Set(std::move(key), Value(depth + 1));
      } while (Take(','));
      Expect('}');
      return object;
    }
    if (ch == '[') {
      ++at_;
      Json array = Json::Array();
      if (Take(']')) return array;
      do {
        array.push_back(Value(depth + 1));
      } while (Take(','));
      Expect(']');
      return array;
    }
    if (ch == '"') return Json(String());
    for (const auto& [word, value] : {std::pair<std::string_view, Json>{"true", Json(true)},
                                      {"false", Json(false)},
                                      {"null", Json()}}) {
      if (text_.substr(at_, word.size()) == word) {
        at_ += word.size();
        return value;
      }
    }
    size_t end = at_;
    while (end < text_.size() &&
           std::string_view("+-0123456789.eE").find(text_[end]) != std::string_view::npos)
      ++end;
    double number = 0;
    const char* first = text_.data() + at_;
    const char* last = text_.data() + end;
    if (first != last && *first == '+') Fail("bad number");
    auto [ptr, ec] = std::from_chars(first, last, number);
    if (ec != std::errc() || ptr != last || first == last) Fail("bad value");
    at_ = end;
    return Json(number);
  }

  std::string_view text_;
  size_t at_ = 0;
};

const Json& NullJson() {
  static const Json null;
  return null;
}

}  // namespace

void AppendJsonNumber(std::string* out, double value, int digits) {
  if (!std::isfinite(value)) {
    *out += "null";
    return;
  }
  if (value == 0) value = 0;  // no "-0"
  char buffer[40];
  auto [end, ec] = digits > 0 ? std::to_chars(buffer, buffer + sizeof(buffer), value,
                                              std::chars_format::general, digits)
                              : std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, end);
}

void AppendJsonString(std::string* out, std::string_view text) {
  static const char* hex = "0123456789abcdef";
  *out += '"';
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    switch (ch) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '/':
        *out += "\\/";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\r':
        *out += "\\r";
        break;
      case '\t':
        *out += "\\t";
        break;
      case '<':
      case '>':
      case '&':
        *out += "\\u00";
        *out += hex[ch >> 4];
        *out += hex[ch & 15];
        break;
      default:
        if (ch < 0x20) {
          *out += "\\u00";
          *out += hex[ch >> 4];
          *out += hex[ch & 15];
        } else if (ch == 0xE2 && i + 2 < text.size() &&
                   static_cast<unsigned char>(text[i + 1]) == 0x80 &&
                   (static_cast<unsigned char>(text[i + 2]) == 0xA8 ||
                    static_cast<unsigned char>(text[i + 2]) == 0xA9)) {
          // U+2028 and U+2029, line terminators in older JavaScript.
          *out += static_cast<unsigned char>(text[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
          i += 2;
        } else {
          *out += static_cast<char>(ch);
        }
    }
  }
  *out += '"';
}

Json Json::Numbers(std::vector<double> values, int digits) {
  Json json(Kind::kNumbers);
  json.numbers_ = std::move(values);
  json.digits_ = digits;
  return json;
}

Json Json::Parse(std::string_view text) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return Parser(text).Document();
}

void Json::push_back(Json value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kArray;
  if (kind_ == Kind::kNumbers) {
    numbers_.push_back(value.NumberOr(NAN));
    return;
  }
  if (kind_ != Kind::kArray) throw std::logic_error("Json::push_back on a non-array");
  items_.push_back(std::move(value));
}

size_t Json::size() const {
  switch (kind_) {
    case Kind::kArray:
      return items_.size();
    case Kind::kNumbers:
      return numbers_.size();
    case Kind::kObject:
      return members_.size();
    default:
      return 0;
  }
}

const Json* Json::Find(std::string_view key) const {
  if (kind_ != Kind::kObject) return nullptr;
  for (const auto& [name, value] : members_)
    if (name == key) return &value;
  return nullptr;
}

const Json& Json::operator[](std::string_view key) const {
  const Json* found = Find(key);
  return found ? *found : NullJson();
}

Json& Json::Set(std::string key, Json value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kObject;
  if (kind_ != Kind::kObject) throw std::logic_error("Json::Set on a non-object");
  for (auto& [name, existing] : members_) {
    if (name == key) {
      existing = std::move(value);
      return existing;
    }
  }
  members_.emplace_back(std::move(key), std::move(value));
  return members_.back().second;
}

void Json::DumpTo(std::string* out) const {
  switch (kind_) {
    case Kind::kNull:
      *out += "null";
      return;
    case Kind::kBool:
      *out += boolean_ ? "true" : "false";
      return;
    case Kind::kNumber:
      AppendJsonNumber(out, number_);
      return;
    case Kind::kString:
      AppendJsonString(out, string_);
      return;
    case Kind::kArray:
      *out += '[';
      for (size_t i = 0; i < items_.size(); ++i) {
        if (i) *out += ',';
        items_[i].DumpTo(out);
      }
      *out += ']';
      return;
    case Kind::kNumbers:
      *out += '[';
      for (size_t i = 0; i < numbers_.size(); ++i) {
        if (i) *out += ',';
        AppendJsonNumber(out, numbers_[i], digits_);
      }
      *out += ']';
      return;
    case Kind::kObject:
      *out += '{';
      for (size_t i = 0; i < members_.size(); ++i) {
        if (i) *out += ',';
        AppendJsonString(out, members_[i].first);
        *out += ':';
        members_[i].second.DumpTo(out);
      }
      *out += '}';
      return;
  }
}

std::string Json::Dump() const {
  std::string out;
  DumpTo(&out);
  return out;
}

}  // namespace wt::report
