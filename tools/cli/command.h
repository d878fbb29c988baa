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

#include <cstddef>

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

// One command-line option: "--name VALUE" (value set) or a "--name" flag
// (flag set).
struct Option {
  const char* name;
  const char** value;
  bool* flag;
};

// Parses argv[1..] against opts.  An unknown argument or an option missing
// its value is reported on stderr as "hakobu COMMAND: ..." and gives false.
bool parseOptions(const char* command, int argc, char** argv, const Option* opts, std::size_t n);
template <std::size_t N>
bool parseOptions(const char* command, int argc, char** argv, const Option (&opts)[N]) {
  return parseOptions(command, argc, argv, opts, N);
}

}  // namespace hakobu::cli

#define HAKOBU_COMMAND(NAME, SUMMARY, FN)                                        \
  namespace {                                                                    \
  ::hakobu::cli::Command hakobu_command_##NAME = {#NAME, SUMMARY, FN, nullptr};  \
  const bool hakobu_command_registered_##NAME =                                  \
      ::hakobu::cli::registerCommand(&hakobu_command_##NAME);                    \
  }
