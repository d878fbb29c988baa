// Subcommands of the `hakobu` host command register themselves: each
// tools/cli/cmd_*.cpp file defines one with HAKOBU_COMMAND, so no central list
// needs editing when a command is added.
//
//   static int runLog(int argc, char** argv);   // argv[0] is the command name
//   HAKOBU_COMMAND(log, "read, check and convert logs", runLog);
//
// A command prints its own --help, writes errors to stderr naming the file or
// argument at fault, and returns the process exit status (0 success).
#pragma once

namespace hakobu::cli {

using CommandFn = int (*)(int argc, char** argv);

struct Command {
  const char* name;
  const char* summary;   // one line for `hakobu --help`
  CommandFn run;
  Command* next;
};

// Registers a command (called from static initialisers).
bool registerCommand(Command* c);

// True when argv holds -h or --help.
bool wantsHelp(int argc, char** argv);

}  // namespace hakobu::cli

#define HAKOBU_COMMAND(NAME, SUMMARY, FN)                                        \
  namespace {                                                                    \
  ::hakobu::cli::Command hakobu_command_##NAME = {#NAME, SUMMARY, FN, nullptr};  \
  const bool hakobu_command_registered_##NAME =                                  \
      ::hakobu::cli::registerCommand(&hakobu_command_##NAME);                    \
  }
