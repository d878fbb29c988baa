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
#include <vector>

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

// One command-line option: "--name VALUE" (value set), a "--name" flag
// (flag set), or a repeatable "--name VALUE" (list set: every value is
// appended, in order).
struct Option {
  const char* name;
  const char** value;
  bool* flag;
  std::vector<const char*>* list = nullptr;
};

// Parses argv[1..] against opts.  An unknown argument or an option missing
// its value is reported on stderr as "hakobu COMMAND: ..." and gives false.
// With `positional`, arguments that are not options ("-" included) are
// collected there instead of refused.
bool parseOptions(const char* command, int argc, char** argv, const Option* opts, std::size_t n,
                  std::vector<const char*>* positional = nullptr);
template <std::size_t N>
bool parseOptions(const char* command, int argc, char** argv, const Option (&opts)[N],
                  std::vector<const char*>* positional = nullptr) {
  return parseOptions(command, argc, argv, opts, N, positional);
}

// A whole decimal number in [lo, hi] given to `option`; otherwise "hakobu
// COMMAND: OPTION needs a whole number from LO to HI, not 'TEXT'" on stderr
// and false.
bool parseInteger(const char* command, const char* option, const char* text, long long lo, long long hi,
                  long long* out);

}  // namespace hakobu::cli

#define HAKOBU_COMMAND(NAME, SUMMARY, FN)                                        \
  namespace {                                                                    \
  ::hakobu::cli::Command hakobu_command_##NAME = {#NAME, SUMMARY, FN, nullptr};  \
  const bool hakobu_command_registered_##NAME =                                  \
      ::hakobu::cli::registerCommand(&hakobu_command_##NAME);                    \
  }
