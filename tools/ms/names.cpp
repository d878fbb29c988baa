#include "tools/ms/names.h"

namespace hakobu::ms {

namespace {
bool allowed(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-'; }
}

std::string name83Problem(const std::string& name) {
  const std::size_t dot = name.find('.');
  const std::string base = name.substr(0, dot);
  const std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  if (base.empty()) return "has no name before the dot";
  if (base.size() > 8) return "name part longer than 8 characters";
  if (dot != std::string::npos && ext.empty()) return "ends with a dot";
  if (ext.find('.') != std::string::npos) return "has more than one dot";
  if (ext.size() > 3) return "extension longer than 3 characters";
  for (char c : base + ext) {
    if (c >= 'a' && c <= 'z') return "is not upper case";
    if (!allowed(c)) return "holds a character other than A-Z 0-9 _ -";
  }
  return "";
}

bool isName83(const std::string& name) { return name83Problem(name).empty(); }

}  // namespace hakobu::ms
