// Fuzzes the stub.cfg parser: any bytes, no out-of-bounds access; an
// accepted stub is consistent (counts match, services belong to the object).
// fuzz-deps: hakobu_config
// fuzz-seeds: tools/fuzz/seeds/stub_cfg
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/config/stub_cfg.h"

static hakobu::config::StubCfg g_cfg;
static hakobu::config::Errors g_errors;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hakobu::config;
  g_errors.clear();
  bool ok = parseStubCfg(reinterpret_cast<const char*>(data), size, "stub.cfg", &g_cfg, &g_errors);
  if (ok != g_errors.empty() || g_cfg.count > StubCfg::kMaxServices) __builtin_trap();
  if (ok) {
    std::uint32_t subjects = 0, observers = 0;
    for (std::size_t i = 0; i < g_cfg.count; ++i) {
      const Service& s = g_cfg.services[i];
      if (std::strcmp(s.port.object, g_cfg.object_name) != 0) __builtin_trap();
      (s.port.direction == PortRef::kSubject ? subjects : observers)++;
      if (s.port.direction == PortRef::kObserver && s.handler_fn[0] == '\0') __builtin_trap();
    }
    if (subjects != g_cfg.num_subjects || observers != g_cfg.num_observers) __builtin_trap();
  }
  return 0;
}
