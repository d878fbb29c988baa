// A small JSON reader for scenario and target-spec files (host only).
// Errors name the file, line and column, or the field path at fault.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hakobu::sim {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Json() = default;
  static Json parse(const std::string& text, const std::string& source = "<json>");
  static Json parseFile(const std::string& path);

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::kNull; }
  bool isObject() const { return type_ == Type::kObject; }
  bool isArray() const { return type_ == Type::kArray; }
  bool isNumber() const { return type_ == Type::kNumber; }
  bool isString() const { return type_ == Type::kString; }
  bool isBool() const { return type_ == Type::kBool; }

  // Typed access; throws JsonError naming the field path (e.g. "box.size_mm[1]").
  double number() const;
  bool boolean() const;
  const std::string& string() const;
  const std::vector<Json>& array() const;
  const std::map<std::string, Json>& object() const;

  bool has(const std::string& key) const;
  const Json& operator[](const std::string& key) const;   // throws when missing
  // Optional members with defaults.
  double get(const std::string& key, double dflt) const;
  bool getBool(const std::string& key, bool dflt) const;
  std::string getString(const std::string& key, const std::string& dflt) const;
  // Throws when the object has a key outside `allowed` (catches typos).
  void checkKeys(const std::vector<std::string>& allowed) const;

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  friend class JsonParser;
  Type type_ = Type::kNull;
  double num_ = 0.0;
  bool bool_ = false;
  std::string str_;
  std::vector<Json> arr_;
  std::map<std::string, Json> obj_;
  std::string path_;     // where this value sits, for errors
  std::string source_;   // file name
};

}  // namespace hakobu::sim
