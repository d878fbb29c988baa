// One problem found on a Memory Stick tree: `FILE:LINE: message`,
// `FILE: message`, or the same with "warning: " before the message.
#pragma once

#include <string>
#include <vector>

namespace hakobu::ms {

struct Diag {
  std::string file;      // path as shown to the user (relative to the tree)
  unsigned line = 0;     // 1-based, 0 for the file as a whole
  bool warning = false;  // warnings do not fail a check on their own
  std::string message;
  std::string str() const;
};

using Diags = std::vector<Diag>;

inline bool hasErrors(const Diags& d) {
  for (const Diag& x : d)
    if (!x.warning) return true;
  return false;
}

}  // namespace hakobu::ms
