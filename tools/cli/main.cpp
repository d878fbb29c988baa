// hakobu: the host command.  `hakobu COMMAND [ARGS]`, like git.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tools/cli/command.h"

namespace hakobu::cli {

static Command* g_commands = nullptr;

bool registerCommand(Command* c) {
  // Keep the list sorted by name so --help reads well.
  Command** at = &g_commands;
  while (*at && std::strcmp((*at)->name, c->name) < 0) at = &(*at)->next;
  c->next = *at;
  *at = c;
  return true;
}

bool wantsHelp(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) return true;
  return false;
}

bool parseOptions(const char* command, int argc, char** argv, const Option* opts, std::size_t n,
                  std::vector<const char*>* positional) {
  for (int i = 1; i < argc; ++i) {
    const Option* o = nullptr;
    for (std::size_t k = 0; k < n && !o; ++k)
      if (std::strcmp(argv[i], opts[k].name) == 0) o = &opts[k];
    if (!o && positional && (argv[i][0] != '-' || argv[i][1] == '\0')) {
      positional->push_back(argv[i]);
      continue;
    }
    if (!o) {
      std::fprintf(stderr, "hakobu %s: unknown %s '%s'\n", command, argv[i][0] == '-' ? "option" : "argument",
                   argv[i]);
      return false;
    }
    if (o->flag) {
      *o->flag = true;
    } else if (i + 1 < argc) {
      if (o->list)
        o->list->push_back(argv[++i]);
      else
        *o->value = argv[++i];
    } else {
      std::fprintf(stderr, "hakobu %s: %s needs a value\n", command, argv[i]);
      return false;
    }
  }
  return true;
}

bool parseInteger(const char* command, const char* option, const char* text, long long lo, long long hi,
                  long long* out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text, &end, 10);
  if (*text == '\0' || *end != '\0' || errno != 0 || v < lo || v > hi) {
    std::fprintf(stderr, "hakobu %s: %s needs a whole number from %lld to %lld, not '%s'\n", command, option, lo,
                 hi, text);
    return false;
  }
  *out = v;
  return true;
}

static void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: hakobu COMMAND [ARGS]\n"
               "\n"
               "hakobu: firmware and host tooling for the Sony AIBO ERS-7.\n"
               "`hakobu COMMAND --help` describes each command.\n\ncommands:\n");
  for (Command* c = g_commands; c; c = c->next) std::fprintf(out, "  %-10s %s\n", c->name, c->summary);
}

}  // namespace hakobu::cli

int main(int argc, char** argv) {
  using namespace hakobu::cli;
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return 0;
  }
  for (Command* c = g_commands; c; c = c->next)
    if (std::strcmp(c->name, argv[1]) == 0) return c->run(argc - 1, argv + 1);
  std::fprintf(stderr, "hakobu: '%s' is not a command; see 'hakobu --help'\n", argv[1]);
  return 2;
}
