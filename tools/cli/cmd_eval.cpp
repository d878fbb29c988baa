// hakobu eval: the Pilot's closed-loop evaluation suites.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tools/cli/command.h"
#include "tools/eval/eval.h"

namespace {

void usage(FILE* f) {
  std::fprintf(f,
               "usage: hakobu eval --suite goto|push|pushto|faults [--trials N] [--seed S] [--legged]\n"
               "                   [--report DIR] [--json]\n"
               "Randomised closed-loop trials of the Pilot: prints a results table (or, with --json, one\n"
               "JSON object) and with --report writes DIR/report.md, trajectories.png, errors.png.\n"
               "Trials run in the plan-level 2-D world (tools/eval/plan_world.h); --legged needs the\n"
               "MuJoCo simulator backend.  Defaults: --trials 200 --seed 1.\n");
}

bool parseInt(const char* s, long lo, long hi, long* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!s[0] || *end || v < lo || v > hi) return false;
  *out = v;
  return true;
}

int runEval(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    usage(stdout);
    return 0;
  }
  hakobu::eval::SuiteOptions o;
  bool have_suite = false, json = false;
  std::string report;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hakobu eval: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "--suite") {
      const char* v = value("--suite");
      if (!v) return 2;
      if (!hakobu::eval::parseSuite(v, &o.suite)) {
        std::fprintf(stderr, "hakobu eval: --suite %s: expected goto, push, pushto or faults\n", v);
        return 2;
      }
      have_suite = true;
    } else if (a == "--trials") {
      const char* v = value("--trials");
      long n = 0;
      if (!v) return 2;
      if (!parseInt(v, 1, 100000, &n)) {
        std::fprintf(stderr, "hakobu eval: --trials %s: expected an integer 1..100000\n", v);
        return 2;
      }
      o.trials = static_cast<int>(n);
    } else if (a == "--seed") {
      const char* v = value("--seed");
      long n = 0;
      if (!v) return 2;
      if (!parseInt(v, 0, 2147483647L, &n)) {
        std::fprintf(stderr, "hakobu eval: --seed %s: expected a non-negative integer\n", v);
        return 2;
      }
      o.seed = static_cast<std::uint64_t>(n);
    } else if (a == "--legged") {
      o.legged = true;
    } else if (a == "--report") {
      const char* v = value("--report");
      if (!v) return 2;
      report = v;
    } else if (a == "--json") {
      json = true;
    } else {
      std::fprintf(stderr, "hakobu eval: unknown argument '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (!have_suite) {
    std::fprintf(stderr, "hakobu eval: --suite is required\n");
    usage(stderr);
    return 2;
  }
  if (o.legged) {
    std::fprintf(stderr,
                 "hakobu eval: --legged needs the MuJoCo simulator (tools/sim), which this build does not "
                 "provide to the evaluation yet; run without --legged for the plan-level world\n");
    return 2;
  }
  const bool tty = ::isatty(2);
  if (!json) std::printf("hakobu eval: suite %s, %d trials, seed %llu, world: %s\n", hakobu::eval::suiteName(o.suite),
                         o.trials, static_cast<unsigned long long>(o.seed), hakobu::eval::kPlanWorldName);
  const auto progress = [&](int i, int n) {
    if (!tty && i != n) return;
    const int width = 40, filled = width * i / n;
    std::fprintf(stderr, "\r[%.*s%*s] %d/%d", filled, "########################################", width - filled, "",
                 i, n);
    if (i == n) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
  o.record_paths = false;
  const hakobu::eval::SuiteResult r = hakobu::eval::runSuite(o, progress);
  if (json) std::printf("%s\n", hakobu::eval::resultsJson(r).c_str());
  else std::printf("%s", hakobu::eval::resultsTable(r).c_str());
  if (!report.empty()) {
    std::string error;
    if (!hakobu::eval::writeReport(r, o, report, &error)) {
      std::fprintf(stderr, "hakobu eval: %s\n", error.c_str());
      return 1;
    }
    if (!json) std::printf("report: %s/report.md\n", report.c_str());
  }
  return 0;
}

}  // namespace

HAKOBU_COMMAND(eval, "closed-loop evaluation of the Pilot (goto, push, pushto, faults)", runEval);
