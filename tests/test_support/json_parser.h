#pragma once
// A strict little JSON parser (RFC 8259 syntax, numbers as double) for checking the reports
// the library writes: Parse() says where the text stops being JSON.

#include <cctype>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace pbvs {
namespace test {

struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;
  std::vector<std::string> keys;  // in file order
  std::map<std::string, JsonValue> members;

  bool Has(const std::string& key) const { return members.count(key) > 0; }
  // The member at `key` (a null value if absent).
  const JsonValue& operator[](const std::string& key) const {
    static const JsonValue kAbsent;
    const auto it = members.find(key);
    return it == members.end() ? kAbsent : it->second;
  }
  bool is_null() const { return type == Type::kNull; }
  bool is_number() const { return type == Type::kNumber; }
  bool is_object() const { return type == Type::kObject; }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : text_(text) {}

  // Parses the whole text as one value; on failure returns false and says where and why.
  bool Parse(JsonValue* value, std::string* error) {
    *value = JsonValue();
    position_ = 0;
    error_.clear();
    bool ok = ParseValue(value, 0);
    if (ok) {
      SkipSpace();
      if (position_ != text_.size()) ok = Fail("trailing text");
    }
    if (!ok && error != nullptr) *error = error_;
    return ok;
  }

 private:
  static constexpr int kMaxDepth = 64;

  bool Fail(const std::string& why) {
    if (error_.empty()) {
      error_ = why + " at offset " + std::to_string(position_) + ": '" +
               text_.substr(position_, 30) + "'";
    }
    return false;
  }
  void SkipSpace() {
    while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\n' ||
                                        text_[position_] == '\r' || text_[position_] == '\t')) {
      ++position_;
    }
  }
  bool Consume(const std::string& word) {
    if (text_.compare(position_, word.size(), word) != 0) return false;
    position_ += word.size();
    return true;
  }

  bool ParseValue(JsonValue* value, int depth) {
    if (depth > kMaxDepth) return Fail("nesting too deep");
    SkipSpace();
    if (position_ >= text_.size()) return Fail("unexpected end");
    const char c = text_[position_];
    if (c == '{') return ParseObject(value, depth);
    if (c == '[') return ParseArray(value, depth);
    if (c == '"') {
      value->type = JsonValue::Type::kString;
      return ParseString(&value->text);
    }
    if (Consume("null")) {
      value->type = JsonValue::Type::kNull;
      return true;
    }
    for (const bool boolean : {true, false}) {
      if (Consume(boolean ? "true" : "false")) {
        value->type = JsonValue::Type::kBool;
        value->boolean = boolean;
        return true;
      }
    }
    return ParseNumber(value);
  }

  bool ParseObject(JsonValue* value, int depth) {
    value->type = JsonValue::Type::kObject;
    ++position_;  // {
    SkipSpace();
    if (Consume("}")) return true;
    while (true) {
      SkipSpace();
      std::string key;
      if (position_ >= text_.size() || text_[position_] != '"') return Fail("expected a key");
      if (!ParseString(&key)) return false;
      if (value->members.count(key) > 0) return Fail("duplicate key '" + key + "'");
      SkipSpace();
      if (!Consume(":")) return Fail("expected ':'");
      JsonValue member;
      if (!ParseValue(&member, depth + 1)) return false;
      value->keys.push_back(key);
      value->members.emplace(key, std::move(member));
      SkipSpace();
      if (Consume("}")) return true;
      if (!Consume(",")) return Fail("expected ',' or '}'");
    }
  }

  bool ParseArray(JsonValue* value, int depth) {
    value->type = JsonValue::Type::kArray;
    ++position_;  // [
    SkipSpace();
    if (Consume("]")) return true;
    while (true) {
      JsonValue item;
      if (!ParseValue(&item, depth + 1)) return false;
      value->items.push_back(std::move(item));
      SkipSpace();
      if (Consume("]")) return true;
      if (!Consume(",")) return Fail("expected ',' or ']'");
    }
  }

  bool ParseString(std::string* out) {
    ++position_;  // "
    while (position_ < text_.size()) {
      const char c = text_[position_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return Fail("control character in a string");
      if (c != '\\') {
        *out += c;
        continue;
      }
      if (position_ >= text_.size()) break;
      const char e = text_[position_++];
      const std::string simple = "\"\\/bfnrt";
      const std::string meaning = "\"\\/\b\f\n\r\t";
      const size_t k = simple.find(e);
      if (k != std::string::npos) {
        *out += meaning[k];
      } else if (e == 'u' && position_ + 4 <= text_.size() &&
                 std::isxdigit(text_[position_]) && std::isxdigit(text_[position_ + 1]) &&
                 std::isxdigit(text_[position_ + 2]) && std::isxdigit(text_[position_ + 3])) {
        const long code = std::strtol(text_.substr(position_, 4).c_str(), nullptr, 16);
        if (code < 0x80) *out += static_cast<char>(code);  // enough for these tests
        position_ += 4;
      } else {
        return Fail("bad escape");
      }
    }
    return Fail("unterminated string");
  }

  // -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
  bool ParseNumber(JsonValue* value) {
    const size_t start = position_;
    auto digits = [&] {
      const size_t from = position_;
      while (position_ < text_.size() && std::isdigit(text_[position_])) ++position_;
      return position_ > from;
    };
    Consume("-");
    if (!Consume("0") && !digits()) {
      position_ = start;
      return Fail("expected a value");
    }
    if (Consume(".") && !digits()) return Fail("expected digits after '.'");
    if (position_ < text_.size() && (text_[position_] == 'e' || text_[position_] == 'E')) {
      ++position_;
      if (!Consume("+")) Consume("-");
      if (!digits()) return Fail("expected exponent digits");
    }
    value->type = JsonValue::Type::kNumber;
    value->number = std::strtod(text_.substr(start, position_ - start).c_str(), nullptr);
    return true;
  }

  const std::string text_;
  size_t position_ = 0;
  std::string error_;
};

}  // namespace test
}  // namespace pbvs
