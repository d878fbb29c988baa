// hakobu cogeval: score the box model over a seeded spread of simulator
// scenes (box sizes, ranges, viewing angles all around the box, push
// positions), or over a directory of logs with ground truth.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tools/cli/command.h"
#include "tools/replay/cogeval.h"
#include "tools/sim/spread.h"

namespace {

void usage() {
  std::printf(
      "usage: hakobu cogeval [--scenes N] [--push N] [--seed S] [--frames-per-look N] [--dir DIR]\n"
      "                      [--json FILE] [--list]\n"
      "       hakobu cogeval --logs DIR [--json FILE]\n\n"
      "Renders a seeded spread of MuJoCo scenes (tools/sim/spread.h: box length 150-350 mm,\n"
      "width 80-200 mm, height 50-120 mm, range 300-1000 mm, seen from all around, and --push\n"
      "scenes close behind the box's back), each a standing robot looking at the box's centre\n"
      "and then at each end, logs each scene to DIR/scene_NNN.hlog, replays every log through\n"
      "Vision and Cognition as `hakobu replay` does, and prints the single-view and merged\n"
      "errors against the ground truth, overall and per bin (range, viewing angle, size).\n\n"
      "  --scenes N          ordinary scenes (default 60)\n"
      "  --push N            scenes from push positions, 140-260 mm behind the box (default 20)\n"
      "  --seed S            the spread's seed (default 1): same seed, same scenes, same figures\n"
      "  --frames-per-look N camera frames per head pose (default 4)\n"
      "  --dir DIR           where the logs go (default build/cogeval)\n"
      "  --logs DIR          score the .hlog files in DIR instead (any simulator logs)\n"
      "  --json FILE         also write the overall figures as JSON\n"
      "  --list              print the scenes and stop\n"
      "  --csv FILE          every single view and merged model's errors as CSV\n"
      "  --outliers          also list every view and model more than 20 mm or 5 deg off\n");
}

}  // namespace

static int runCogeval(int argc, char** argv) {
  using namespace hakobu;
  if (cli::wantsHelp(argc, argv)) {
    usage();
    return 0;
  }
  const char *scenes = nullptr, *push = nullptr, *seed = nullptr, *fpl = nullptr, *dir = nullptr, *logs = nullptr,
             *json = nullptr, *csv = nullptr;
  bool list = false, outliers = false;
  const cli::Option opts[] = {{"--scenes", &scenes, nullptr}, {"--push", &push, nullptr},
                              {"--seed", &seed, nullptr},     {"--frames-per-look", &fpl, nullptr},
                              {"--dir", &dir, nullptr},       {"--logs", &logs, nullptr},
                              {"--json", &json, nullptr},     {"--list", nullptr, &list},
                              {"--outliers", nullptr, &outliers}, {"--csv", &csv, nullptr}};
  if (!cli::parseOptions("cogeval", argc, argv, opts)) return 2;
  auto count = [](const char* name, const char* v, long dflt, long lo, long hi, long* out) {
    if (!v) {
      *out = dflt;
      return true;
    }
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (!*v || *end || n < lo || n > hi) {
      std::fprintf(stderr, "hakobu cogeval: %s '%s': expected a whole number %ld..%ld\n", name, v, lo, hi);
      return false;
    }
    *out = n;
    return true;
  };
  long n_scenes, n_push, n_seed, n_fpl;
  if (!count("--scenes", scenes, 60, 0, 10000, &n_scenes) || !count("--push", push, 20, 0, 10000, &n_push) ||
      !count("--seed", seed, 1, 0, 2000000000, &n_seed) || !count("--frames-per-look", fpl, 4, 1, 100, &n_fpl))
    return 2;
  replay::CogEval eval;
  try {
    if (logs) {
      const std::vector<std::string> files = replay::logsIn(logs);
      if (files.empty()) {
        std::fprintf(stderr, "hakobu cogeval: %s: no .hlog files\n", logs);
        return 1;
      }
      for (const std::string& f : files) eval.addLogFile(f);
    } else {
      sim::SpreadOptions so;
      so.scenes = static_cast<int>(n_scenes);
      so.push_scenes = static_cast<int>(n_push);
      so.seed = static_cast<std::uint64_t>(n_seed);
      so.frames_per_look = static_cast<int>(n_fpl);
      const std::vector<sim::SpreadScene> spread = sim::makeSpread(so);
      if (list) {
        for (const sim::SpreadScene& s : spread) std::printf("%s\n", s.describe().c_str());
        return 0;
      }
      const std::string out = dir ? dir : "build/cogeval";
      const std::string mk = "mkdir -p '" + out + "'";
      if (std::system(mk.c_str()) != 0) {
        std::fprintf(stderr, "hakobu cogeval: %s: cannot create\n", out.c_str());
        return 1;
      }
      for (const sim::SpreadScene& s : spread) {
        char name[32];
        std::snprintf(name, sizeof name, "/scene_%03d.hlog", s.index);
        sim::recordScene(s, out + name, so.frames_per_look, so.seed);
        eval.addLogFile(out + name);
      }
      std::printf("spread: seed %ld, %ld scenes + %ld push positions, %ld frames per look, logs in %s\n", n_seed,
                  n_scenes, n_push, n_fpl, out.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hakobu cogeval: %s\n", e.what());
    return 1;
  }
  std::fputs(eval.report().c_str(), stdout);
  if (outliers) std::fputs(eval.outliers().c_str(), stdout);
  if (csv) {
    std::ofstream f(csv);
    f << eval.csv();
    if (!f) {
      std::fprintf(stderr, "hakobu cogeval: %s: cannot write\n", csv);
      return 1;
    }
  }
  if (json) {
    std::ofstream f(json);
    f << eval.json() << "\n";
    if (!f) {
      std::fprintf(stderr, "hakobu cogeval: %s: cannot write\n", json);
      return 1;
    }
  }
  return 0;
}

HAKOBU_COMMAND(cogeval, "score the box model over a spread of simulator scenes (or logs with truth)", runCogeval);
