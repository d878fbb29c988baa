// Fuzzes the WLANDFLT.TXT parser and validator: any bytes; accepted
// settings render to a file that parses back to the same settings (keys
// in canonical order); every
// problem is one line naming the file.
// fuzz-deps: hakobu_ms
// fuzz-seeds: tools/fuzz/seeds/wlan
#include <cstddef>
#include <cstdint>
#include <string>

#include "tools/ms/wlan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hakobu::ms;
  const std::string text(reinterpret_cast<const char*>(data), size);
  WlanSettings s;
  Diags d;
  const bool ok = parseWlan(text, "WLANDFLT.TXT", &s, &d);
  if (ok != !hasErrors(d)) __builtin_trap();
  for (const Diag& x : d) {
    const std::string line = x.str();
    if (line.rfind("WLANDFLT.TXT", 0) != 0 || line.find('\n') != std::string::npos) __builtin_trap();
  }
  if (ok) {
    WlanSettings again;
    Diags d2;
    if (!parseWlan(renderWlan(s), "again", &again, &d2)) __builtin_trap();
    // The file is written in canonical key order: same settings, any order.
    if (again.values.size() != s.values.size()) __builtin_trap();
    for (const auto& kv : s.values) {
      const std::string* v = again.find(kv.first);
      if (!v || *v != kv.second) __builtin_trap();
    }
  }
  return 0;
}
