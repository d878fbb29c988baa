// hakobu version: what this build is.
#include <cstdio>

#include "firmware/msg/all.h"
#include "tools/cli/command.h"

static int runVersion(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    std::printf("usage: hakobu version\n\nPrints the version and the message table.\n");
    return 0;
  }
  if (!hakobu::cli::parseOptions("version", argc, argv, nullptr, 0)) return 2;   // takes no arguments
  std::printf("hakobu 0.1\nmessages:\n");
  for (const auto& m : hakobu::msg::kMessages)
    std::printf("  %-16s record %2u  v%u  %6u bytes\n", m.name, m.record_id, m.version, m.size);
  return 0;
}
HAKOBU_COMMAND(version, "print the version and the message table", runVersion);
