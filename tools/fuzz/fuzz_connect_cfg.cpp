// Fuzzes the CONNECT.CFG parser: any bytes, no out-of-bounds access, and
// what it accepts is well formed.
// fuzz-deps: hakobu_config
// fuzz-seeds: MS/OPEN-R/MW/CONF
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/config/connect_cfg.h"

static hakobu::config::ConnectCfg g_cfg;
static hakobu::config::Errors g_errors;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hakobu::config;
  g_errors.clear();
  bool ok = parseConnectCfg(reinterpret_cast<const char*>(data), size, "fuzz.cfg", &g_cfg, &g_errors);
  if (ok != g_errors.empty() || g_cfg.count > ConnectCfg::kMaxConnections) __builtin_trap();
  for (std::size_t i = 0; i < g_cfg.count; ++i) {
    const Connection& c = g_cfg.connections[i];
    if (std::strcmp(c.subject.data, c.observer.data) != 0) __builtin_trap();
    if (c.subject.direction != PortRef::kSubject || c.observer.direction != PortRef::kObserver) __builtin_trap();
    if (c.line == 0) __builtin_trap();
  }
  char buf[512];
  for (std::size_t i = 0; i < g_errors.count(); ++i) g_errors.format(i, buf, sizeof buf);
  return 0;
}
