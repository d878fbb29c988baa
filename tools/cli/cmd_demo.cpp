// hakobu demo: model the box, approach its back and push it 40 cm (make demo).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tools/cli/command.h"
#include "tools/eval/demo.h"
#include "tools/simdemo/sim_demo.h"

namespace {

void usage() {
  std::printf(
      "usage: hakobu demo [--out DIR] [--world sim|plan] [--duration S] [--seed S]\n"
      "                   [--log-frames-every N] [--frames N] [--no-shadows]\n\n"
      "The robot models a box, approaches its back and pushes it 40 cm forward, headless.\n"
      "  --world sim   (default) the MuJoCo scenario 'demo' (tools/sim/scenarios/demo.json),\n"
      "                closed loop: simulated camera -> Vision -> Cognition (the Pilot) ->\n"
      "                Locomotion -> simulated OVirtualRobotComm; one PushTarget request\n"
      "  --world plan  the Pilot alone in the plan-level 2-D world (tools/eval/plan_world)\n"
      "Writes DIR (default out/demo): summary.txt (printed), trajectory.png (top-down, ground\n"
      "truth), frames/frame_NNNNN.png (annotated frames), demo.hlog (the log).\n"
      "  --duration S         sim: simulated seconds at most (default: the scenario's)\n"
      "  --seed S             sim: noise seed (default 1)\n"
      "  --log-frames-every N sim: camera frames kept in the log (default 10)\n"
      "  --frames N           sim: annotated frames written, at most (default 36)\n"
      "  --no-shadows         sim: the sun casts no shadows (faster rendering)\n"
      "Exit status: sim: 0 when the run completed (the summary says whether the push met the\n"
      "request within 15 %% and 10 deg), 1 on an error; plan: 0 when approach and push succeeded.\n");
}

int runDemoCommand(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    usage();
    return 0;
  }
  std::string out = "out/demo", world = "sim";
  hakobu::simdemo::SimDemoOptions so;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hakobu demo: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&](double lo) {
      const char* v = value();
      char* end = nullptr;
      const double x = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(x >= lo)) {
        std::fprintf(stderr, "hakobu demo: %s: bad value '%s'\n", a.c_str(), v);
        std::exit(2);
      }
      return x;
    };
    if (a == "--out") out = value();
    else if (a == "--world") world = value();
    else if (a == "--duration") so.duration_s = number(0.1);
    else if (a == "--seed") so.seed = static_cast<std::uint64_t>(number(0));
    else if (a == "--log-frames-every") so.log_frames_every = static_cast<int>(number(1));
    else if (a == "--frames") so.max_frames = static_cast<int>(number(0));
    else if (a == "--no-shadows") so.shadows = false;
    else {
      std::fprintf(stderr, "hakobu demo: unknown argument '%s' (try --help)\n", a.c_str());
      return 2;
    }
  }
  std::string error;
  if (world == "plan") {
    hakobu::eval::DemoResult r;
    if (!hakobu::eval::runDemo(out, &r, &error)) {
      std::fprintf(stderr, "hakobu demo: %s\n", error.c_str());
      return 1;
    }
    std::fputs(r.summary.c_str(), stdout);
    return r.goto_ok && r.push_ok ? 0 : 1;
  }
  if (world != "sim") {
    std::fprintf(stderr, "hakobu demo: --world: 'sim' or 'plan', not '%s'\n", world.c_str());
    return 2;
  }
  so.out_dir = out;
  hakobu::simdemo::SimDemoResult r;
  if (!hakobu::simdemo::runSimDemo(so, &r, &error)) {
    std::fprintf(stderr, "hakobu demo: %s\n", error.c_str());
    return 1;
  }
  std::fputs(r.summary.c_str(), stdout);
  if (!r.score.has_event) {
    std::fprintf(stderr, "hakobu demo: the Pilot sent no event for the request within the run\n");
    return so.duration_s > 0 ? 0 : 1;   // a shortened run may end before the Pilot does
  }
  return 0;
}

}  // namespace

HAKOBU_COMMAND(demo, "model a box, approach its back and push it 40 cm in the MuJoCo simulator (writes out/demo)",
               runDemoCommand);
