// hakobu eval: the Pilot's closed-loop evaluation suites.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "tools/cli/command.h"
#include "tools/eval/compare.h"
#include "tools/eval/eval.h"
#include "tools/simdemo/sim_eval.h"

namespace {

void usage(FILE* f) {
  std::fprintf(f,
               "usage: hakobu eval --suite goto|push|pushto|faults [--trials N] [--seed S] [--world sim|plan]\n"
               "                   [--jobs N] [--report DIR] [--json] [--shadows] [--legged]\n"
               "       hakobu eval --suite S --seed S --trial I [--log FILE.hlog] [--world sim|plan]\n"
               "       hakobu eval --compare A B\n"
               "Randomised closed-loop trials of the Pilot: prints a results table (or, with --json, one\n"
               "JSON object) and with --report writes DIR/report.md, trials.csv, trajectories.png, errors.png.\n"
               "  --world sim   (default) the MuJoCo simulator in kinematic mode, closed loop through\n"
               "                Vision, Cognition (the Pilot) and Locomotion; judged from its ground truth\n"
               "  --world plan  the plan-level 2-D world (tools/eval/plan_world.h): fast planner tests\n"
               "  --jobs N      run trials in N worker processes (default 1)\n"
               "  --trial I     run only trial I of the suite (the same trial as in a full run with this\n"
               "                seed) and print what it was and how it ended; --log records it for\n"
               "                `hakobu replay` (sim world only)\n"
               "  --trace       with --trial, sim: a line per Pilot change and per second on stderr\n"
               "  --landmarks floor|none  sim: a grid of orange tape lines on the floor, given to the robot\n"
               "                  as its landmark map (LANDMARK.CFG), or none (default none)\n"
               "  --walk-noise X  sim: scale the simulator's walk error (default 1; 0: exact odometry, to\n"
               "                tell planner failures from odometry drift)\n"
               "  --shadows     sim: the sun casts shadows (twice the render cost; off by default)\n"
               "  --legged      the simulator's legged mode (the walk engine drives the legs physically; a fall fails the trial)\n"
               "  --compare A B  two runs of one suite and seed (report directories or their trials.csv):\n"
               "                their success rates with 95 %% intervals, the trials that went the other\n"
               "                way, whether that split is chance (McNemar's exact test), the final errors\n"
               "                trial by trial (sign test) and both runs' belief split\n"
               "Defaults: --trials 200 --seed 1 --world sim --jobs 1.\n");
}

bool parseInt(const char* s, long lo, long hi, long* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!s[0] || *end || v < lo || v > hi) return false;
  *out = v;
  return true;
}

void printTrial(const hakobu::eval::TrialSpec& spec, const hakobu::eval::TrialResult& r) {
  const hakobu::msg::PilotRequest& q = spec.request;
  std::printf("trial %d of suite %s, seed %llu%s%s\n", spec.index, hakobu::eval::suiteName(spec.suite),
              static_cast<unsigned long long>(spec.suite_seed), spec.fault.empty() ? "" : ", fault ",
              spec.fault.c_str());
  std::printf("box: %.0f mm long (object y) x %.0f mm deep (object x) x %.0f mm high at (%.0f, %.0f) mm, heading %.1f deg\n",
              spec.world.box.size_y_mm, spec.world.box.size_x_mm, spec.sim.box_height_mm, spec.world.box.pose.x,
              spec.world.box.pose.y, spec.world.box.pose.theta * 57.29577951308232);
  std::printf("robot starts at (%.0f, %.0f) mm, heading %.1f deg\n", spec.world.robot.x, spec.world.robot.y,
              spec.world.robot.theta * 57.29577951308232);
  std::printf("request: kind %u, goal (%.0f, %.0f) object-centric, push angle %.1f deg, distance %.0f mm, rotation %.1f"
              " deg, pose goal (%.0f, %.0f, %.1f deg) world\n",
              q.kind, q.goal_x_mm, q.goal_y_mm, q.push_angle_rad * 57.29577951308232, q.push_distance_mm,
              q.push_rotation_rad * 57.29577951308232, q.world_x_mm, q.world_y_mm,
              q.world_theta_rad * 57.29577951308232);
  std::printf("result: %s%s%s; Pilot said %s \"%s\"; error %.1f mm, %.2f deg; %d approach contact%s; %.1f s simulated,"
              " %.1f s wall, %.1f s CPU\n",
              r.success ? "SUCCESS" : "FAILURE", r.success ? "" : " ", r.failure.c_str(),
              r.hung ? "nothing (hung)" : r.pilot_success ? "success" : "failure", r.text.c_str(), r.error_mm,
              r.error_deg, r.approach_contacts, r.approach_contacts == 1 ? "" : "s", r.time_s, r.wall_s, r.cpu_s);
  if (r.claim_wrong) std::printf("the Pilot's claim disagrees with the truth\n");
  if (r.strokes >= 0)
    std::printf("the believed push's error (belief - truth): %+.0f mm, %+.1f deg added by %d stroke%s; %+.0f mm, %+.1f deg"
                " by updates while the box stood\n",
                r.stroke_err_mm, r.stroke_err_deg, r.strokes, r.strokes == 1 ? "" : "s", r.stand_err_mm, r.stand_err_deg);
}

int runCompare(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "hakobu eval: --compare takes two runs (report directories or trials.csv files) and nothing else\n");
    return 2;
  }
  hakobu::eval::TrialsFile a, b;
  std::string error, text;
  if (!hakobu::eval::readTrials(argv[2], &a, &error) || !hakobu::eval::readTrials(argv[3], &b, &error) ||
      !hakobu::eval::compareTrials(a, b, &text, &error)) {
    std::fprintf(stderr, "hakobu eval --compare: %s\n", error.c_str());
    return 1;
  }
  std::printf("%s", text.c_str());
  return 0;
}

int runEval(int argc, char** argv) {
  if (hakobu::cli::wantsHelp(argc, argv)) {
    usage(stdout);
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "--compare") == 0) return runCompare(argc, argv);
  hakobu::eval::SuiteOptions o;
  hakobu::simdemo::SimEvalOptions so;
  bool have_suite = false, json = false;
  std::string report, world = "sim";
  long trial = -1;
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
    } else if (a == "--trials" || a == "--jobs" || a == "--trial") {
      const char* v = value(a.c_str());
      long n = 0;
      if (!v) return 2;
      if (!parseInt(v, a == "--trial" ? 0 : 1, a == "--jobs" ? 64 : 100000, &n)) {
        std::fprintf(stderr, "hakobu eval: %s %s: expected an integer %s\n", a.c_str(), v,
                     a == "--jobs" ? "1..64" : a == "--trial" ? "0..100000" : "1..100000");
        return 2;
      }
      if (a == "--trials") o.trials = static_cast<int>(n);
      else if (a == "--jobs") o.jobs = static_cast<int>(n);
      else trial = n;
    } else if (a == "--seed") {
      const char* v = value("--seed");
      long n = 0;
      if (!v) return 2;
      if (!parseInt(v, 0, 2147483647L, &n)) {
        std::fprintf(stderr, "hakobu eval: --seed %s: expected a non-negative integer\n", v);
        return 2;
      }
      o.seed = static_cast<std::uint64_t>(n);
    } else if (a == "--world") {
      const char* v = value("--world");
      if (!v) return 2;
      world = v;
      if (world != "sim" && world != "plan") {
        std::fprintf(stderr, "hakobu eval: --world %s: expected sim or plan\n", v);
        return 2;
      }
    } else if (a == "--log") {
      const char* v = value("--log");
      if (!v) return 2;
      so.log_path = v;
    } else if (a == "--legged") {
      o.legged = true;
    } else if (a == "--landmarks") {
      const char* v = value("--landmarks");
      if (!v) return 2;
      const std::string l = v;
      if (l != "floor" && l != "none") {
        std::fprintf(stderr, "hakobu eval: --landmarks %s: expected floor or none\n", v);
        return 2;
      }
      so.landmarks = l == "floor";
    } else if (a == "--walk-noise") {
      const char* v = value("--walk-noise");
      if (!v) return 2;
      char* end = nullptr;
      so.walk_noise = std::strtod(v, &end);
      if (end == v || *end || !(so.walk_noise >= 0.0 && so.walk_noise <= 10.0)) {
        std::fprintf(stderr, "hakobu eval: --walk-noise %s: expected a number 0..10\n", v);
        return 2;
      }
    } else if (a == "--trace") {
      so.trace = stderr;
    } else if (a == "--shadows") {
      so.shadows = true;
    } else if (a == "--report") {
      const char* v = value("--report");
      if (!v) return 2;
      report = v;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--compare") {
      std::fprintf(stderr, "hakobu eval: --compare stands alone: hakobu eval --compare A B\n");
      return 2;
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
  const bool sim = world == "sim";
  if (o.legged) {
    std::string why;
    if (!sim) {
      std::fprintf(stderr, "hakobu eval: --legged needs --world sim (the plan-level world has no legs)\n");
      return 2;
    }
    if (!hakobu::simdemo::simHasLeggedMode(&why)) {
      std::fprintf(stderr, "hakobu eval: --legged: %s\n", why.c_str());
      return 2;
    }
    so.legged = true;
  }
  if (!so.log_path.empty() && (trial < 0 || !sim)) {
    std::fprintf(stderr, "hakobu eval: --log records one trial in the simulator: give --trial I (and --world sim)\n");
    return 2;
  }
  o.kind = sim ? hakobu::eval::WorldKind::kSim : hakobu::eval::WorldKind::kPlan;
  if (sim) {
    o.world_name = hakobu::simdemo::simWorldName(so);
    o.runner = hakobu::simdemo::simTrialRunner(so);
  }
  std::string cmd = "hakobu eval";
  for (int i = 1; i < argc; ++i) cmd += std::string(" ") + argv[i];
  o.command = cmd;
  try {
    if (trial >= 0) {
      const hakobu::eval::TrialSpec spec = hakobu::eval::makeTrial(o.suite, static_cast<int>(trial), o.seed, o.kind);
      o.first = static_cast<int>(trial);
      o.trials = 1;
      o.jobs = 1;
      o.record_paths = true;
      const hakobu::eval::SuiteResult r = hakobu::eval::runSuite(o, nullptr);
      if (json) {
        std::printf("%s\n", hakobu::eval::resultsJson(r).c_str());
      } else {
        std::printf("world: %s\n", r.world.c_str());
        printTrial(spec, r.results.front());
        if (!so.log_path.empty()) std::printf("log: %s (`hakobu replay %s --truth`)\n", so.log_path.c_str(), so.log_path.c_str());
      }
      if (!report.empty()) {
        std::string error;
        if (!hakobu::eval::writeReport(r, o, report, &error)) {
          std::fprintf(stderr, "hakobu eval: %s\n", error.c_str());
          return 1;
        }
      }
      return 0;
    }
    const bool tty = ::isatty(2);
    if (!json)
      std::printf("hakobu eval: suite %s, %d trials, seed %llu, %d job%s, world: %s\n",
                  hakobu::eval::suiteName(o.suite), o.trials, static_cast<unsigned long long>(o.seed), o.jobs,
                  o.jobs == 1 ? "" : "s", sim ? o.world_name.c_str() : hakobu::eval::kPlanWorldName);
    std::fflush(stdout);
    const auto progress = [&](int i, int n) {
      if (!tty && i != n) return;
      const int width = 40, filled = width * i / n;
      std::fprintf(stderr, "\r[%.*s%*s] %d/%d", filled, "########################################", width - filled,
                   "", i, n);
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hakobu eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

HAKOBU_COMMAND(eval, "closed-loop evaluation of the Pilot (goto, push, pushto, faults; MuJoCo or plan world)", runEval);
