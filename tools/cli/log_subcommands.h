// Subcommands of `hakobu log`: each registers itself from its own
// tools/cli/cmd_*.cpp, like the top-level commands (command.h).
//
//   static int runImport(int argc, char** argv);   // argv[0] is "import"
//   HAKOBU_LOG_SUBCOMMAND(import, "convert a recording into a hakobu log", runImport);
//
// `hakobu log SUB ARGS` calls SUB's function; `hakobu log --help` lists them.
// cmd_log.cpp defines `info`.
#pragma once

#include "tools/cli/command.h"

namespace hakobu::cli {

struct LogSubcommand {
  const char* name;
  const char* summary;   // one line for `hakobu log --help`
  CommandFn run;
  LogSubcommand* next;
};

// Registers a subcommand (called from static initialisers).
bool registerLogSubcommand(LogSubcommand* s);

}  // namespace hakobu::cli

#define HAKOBU_LOG_SUBCOMMAND(NAME, SUMMARY, FN)                                          \
  namespace {                                                                             \
  ::hakobu::cli::LogSubcommand hakobu_log_subcommand_##NAME = {#NAME, SUMMARY, FN, nullptr}; \
  const bool hakobu_log_subcommand_registered_##NAME =                                    \
      ::hakobu::cli::registerLogSubcommand(&hakobu_log_subcommand_##NAME);                \
  }
