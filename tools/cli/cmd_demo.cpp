// hakobu demo: approach the back of a box and push it 40 cm (make demo).
#include <cstdio>
#include <string>

#include "tools/cli/command.h"
#include "tools/eval/demo.h"

namespace {

int runDemoCommand(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    std::printf("usage: hakobu demo [--out DIR]\n"
                "The robot models a box, walks round it to its back without touching it and pushes it\n"
                "40 cm forward, headless.  Writes DIR (default out/demo): summary.txt, trajectory.png,\n"
                "frames/frame_NNN.png, demo.hlog; prints the summary.  Exit status 0 when both the\n"
                "approach and the push succeeded.\n");
    return 0;
  }
  std::string out = "out/demo";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "hakobu demo: unknown argument '%s' (try --help)\n", a.c_str());
      return 2;
    }
  }
  hakobu::eval::DemoResult r;
  std::string error;
  if (!hakobu::eval::runDemo(out, &r, &error)) {
    std::fprintf(stderr, "hakobu demo: %s\n", error.c_str());
    return 1;
  }
  std::fputs(r.summary.c_str(), stdout);
  return r.goto_ok && r.push_ok ? 0 : 1;
}

}  // namespace

HAKOBU_COMMAND(demo, "approach the back of a box and push it 40 cm (writes out/demo)", runDemoCommand);
