// A console with recording output and a request sink, for the console tests.
#pragma once

#include <string>
#include <vector>

#include "firmware/console/console.h"

namespace hakobu::console::testing {

struct RecordingOutput : Output {
  std::vector<std::string> text;   // per session
  std::vector<int> hung_up;
  bool write(int s, const char* t, std::size_t n) override {
    if (s < 0) return false;
    if (text.size() <= static_cast<std::size_t>(s)) text.resize(static_cast<std::size_t>(s) + 1);
    text[static_cast<std::size_t>(s)].append(t, n);
    return true;
  }
  void hangUp(int s) override { hung_up.push_back(s); }
  // Takes the session's text so far, split into lines (CR LF removed).
  std::vector<std::string> take(int s) {
    std::vector<std::string> lines;
    if (text.size() <= static_cast<std::size_t>(s)) return lines;
    std::string& t = text[static_cast<std::size_t>(s)];
    std::size_t start = 0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      if (t[i] == '\r' && t[i + 1] == '\n') {
        lines.push_back(t.substr(start, i - start));
        start = i + 2;
        ++i;
      }
    }
    t.erase(0, start);
    return lines;
  }
};

struct RecordingSink : RequestSink {
  std::vector<msg::PilotRequest> sent;
  bool refuse = false;
  bool send(const msg::PilotRequest& r) override {
    if (refuse) return false;
    sent.push_back(r);
    return true;
  }
};

}  // namespace hakobu::console::testing
