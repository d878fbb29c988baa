// Fuzzes the OBJECT.CFG parser: any bytes, no out-of-bounds access; every
// accepted entry is a /MS/ path to NAME.BIN.
// fuzz-deps: hakobu_config
// fuzz-seeds: MS/OPEN-R/MW/CONF
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/config/object_cfg.h"

static hakobu::config::ObjectCfg g_cfg;
static hakobu::config::Errors g_errors;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hakobu::config;
  g_errors.clear();
  bool ok = parseObjectCfg(reinterpret_cast<const char*>(data), size, "fuzz.cfg", &g_cfg, &g_errors);
  if (ok != g_errors.empty() || g_cfg.count > ObjectCfg::kMaxObjects) __builtin_trap();
  for (std::size_t i = 0; i < g_cfg.count; ++i) {
    const ObjectEntry& e = g_cfg.objects[i];
    std::size_t n = std::strlen(e.path);
    if (std::strncmp(e.path, "/MS/", 4) != 0 || n < 9 || std::strcmp(e.path + n - 4, ".BIN") != 0) __builtin_trap();
    if (e.base[0] == '\0') __builtin_trap();
  }
  return 0;
}
