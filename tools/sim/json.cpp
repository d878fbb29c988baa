#include "tools/sim/json.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hakobu::sim {

class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  Json parseDocument() {
    Json v = parseValue("");
    skipSpace();
    if (i_ != s_.size()) error("trailing characters after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    int line = 1, col = 1;
    for (std::size_t k = 0; k < i_ && k < s_.size(); ++k) {
      if (s_[k] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw JsonError(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
  }
  void skipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  Json make(Json::Type t, const std::string& path) {
    Json v;
    v.type_ = t;
    v.path_ = path;
    v.source_ = source_;
    return v;
  }
  Json parseValue(const std::string& path) {
    skipSpace();
    if (i_ >= s_.size()) error("unexpected end of input");
    char c = s_[i_];
    if (c == '{') return parseObject(path);
    if (c == '[') return parseArray(path);
    if (c == '"') {
      Json v = make(Json::Type::kString, path);
      v.str_ = parseString();
      return v;
    }
    if (s_.compare(i_, 4, "true") == 0) { i_ += 4; Json v = make(Json::Type::kBool, path); v.bool_ = true; return v; }
    if (s_.compare(i_, 5, "false") == 0) { i_ += 5; Json v = make(Json::Type::kBool, path); return v; }
    if (s_.compare(i_, 4, "null") == 0) { i_ += 4; return make(Json::Type::kNull, path); }
    if (c == '-' || (c >= '0' && c <= '9')) {
      const char* begin = s_.c_str() + i_;
      char* end = nullptr;
      double d = std::strtod(begin, &end);
      if (end == begin) error("bad number");
      i_ += static_cast<std::size_t>(end - begin);
      Json v = make(Json::Type::kNumber, path);
      v.num_ = d;
      return v;
    }
    error(std::string("unexpected character '") + c + "'");
  }
  std::string parseString() {
    ++i_;  // opening quote
    std::string out;
    while (true) {
      if (i_ >= s_.size()) error("unterminated string");
      char c = s_[i_++];
      if (c == '"') break;
      if (c == '\\') {
        if (i_ >= s_.size()) error("unterminated escape");
        char e = s_[i_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (i_ + 4 > s_.size()) error("short \\u escape");
            unsigned code = static_cast<unsigned>(std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16));
            i_ += 4;
            if (code < 0x80) {
              out += static_cast<char>(code);
            } else if (code < 0x800) {
              out += static_cast<char>(0xC0 | (code >> 6));
              out += static_cast<char>(0x80 | (code & 0x3F));
            } else {
              out += static_cast<char>(0xE0 | (code >> 12));
              out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
              out += static_cast<char>(0x80 | (code & 0x3F));
            }
            break;
          }
          default: error(std::string("bad escape \\") + e);
        }
      } else {
        out += c;
      }
    }
    return out;
  }
  Json parseArray(const std::string& path) {
    ++i_;
    Json v = make(Json::Type::kArray, path);
    skipSpace();
    if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
    while (true) {
      v.arr_.push_back(parseValue(path + "[" + std::to_string(v.arr_.size()) + "]"));
      skipSpace();
      if (i_ >= s_.size()) error("unterminated array");
      if (s_[i_] == ',') { ++i_; continue; }
      if (s_[i_] == ']') { ++i_; return v; }
      error("expected ',' or ']' in array");
    }
  }
  Json parseObject(const std::string& path) {
    ++i_;
    Json v = make(Json::Type::kObject, path);
    skipSpace();
    if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
    while (true) {
      skipSpace();
      if (i_ >= s_.size() || s_[i_] != '"') error("expected a quoted key");
      std::string key = parseString();
      skipSpace();
      if (i_ >= s_.size() || s_[i_] != ':') error("expected ':' after key \"" + key + "\"");
      ++i_;
      if (v.obj_.count(key)) error("duplicate key \"" + key + "\"");
      v.obj_[key] = parseValue(path.empty() ? key : path + "." + key);
      skipSpace();
      if (i_ >= s_.size()) error("unterminated object");
      if (s_[i_] == ',') { ++i_; continue; }
      if (s_[i_] == '}') { ++i_; return v; }
      error("expected ',' or '}' in object");
    }
  }

  const std::string& s_;
  std::string source_;
  std::size_t i_ = 0;
};

Json Json::parse(const std::string& text, const std::string& source) {
  return JsonParser(text, source).parseDocument();
}

Json Json::parseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JsonError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

void Json::fail(const std::string& what) const {
  throw JsonError(source_ + ": field '" + (path_.empty() ? std::string("<top>") : path_) + "': " + what);
}

double Json::number() const {
  if (type_ != Type::kNumber) fail("expected a number");
  return num_;
}
bool Json::boolean() const {
  if (type_ != Type::kBool) fail("expected true or false");
  return bool_;
}
const std::string& Json::string() const {
  if (type_ != Type::kString) fail("expected a string");
  return str_;
}
const std::vector<Json>& Json::array() const {
  if (type_ != Type::kArray) fail("expected an array");
  return arr_;
}
const std::map<std::string, Json>& Json::object() const {
  if (type_ != Type::kObject) fail("expected an object");
  return obj_;
}
bool Json::has(const std::string& key) const { return type_ == Type::kObject && obj_.count(key) != 0; }
const Json& Json::operator[](const std::string& key) const {
  auto it = object().find(key);
  if (it == obj_.end()) fail("missing member \"" + key + "\"");
  return it->second;
}
double Json::get(const std::string& key, double dflt) const { return has(key) ? (*this)[key].number() : dflt; }
bool Json::getBool(const std::string& key, bool dflt) const { return has(key) ? (*this)[key].boolean() : dflt; }
std::string Json::getString(const std::string& key, const std::string& dflt) const {
  return has(key) ? (*this)[key].string() : dflt;
}
void Json::checkKeys(const std::vector<std::string>& allowed) const {
  for (const auto& kv : object()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == kv.first;
    if (!ok) kv.second.fail("unknown member (allowed: " + [&] {
      std::string s;
      for (const auto& a : allowed) s += (s.empty() ? "" : ", ") + a;
      return s;
    }() + ")");
  }
}

}  // namespace hakobu::sim
