// The Pilot's evaluation suite (`hakobu eval`): randomised closed-loop
// trials of GotoTarget, PushTarget, PushToPose and fault recovery, their
// statistics, the results table, JSON and the Markdown/PNG report.
// Host only.  Trials run in the plan-level world (tools/eval/plan_world.h)
// unless a simulator backend is given; every output names its world.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "control/pilot.h"
#include "tools/eval/plan_world.h"

namespace hakobu::eval {

enum class Suite { kGoto, kPush, kPushTo, kFaults };
bool parseSuite(const std::string& s, Suite* out);
const char* suiteName(Suite s);

// Plan-level world label, printed with every result.
constexpr const char* kPlanWorldName = "plan-level 2-D world (tools/eval/plan_world), not the MuJoCo simulator";

struct TrialSpec {
  Suite suite = Suite::kGoto;
  int index = 0;
  WorldConfig world;
  msg::PilotRequest request{};
  // PushTarget runs after an approach? (always: PushTarget approaches itself)
  std::string fault;          // faults suite: which fault was injected
  bool expect_failure = false;   // faults whose correct outcome is a clean failure
};

struct Sample {
  double t_s;
  Pose robot, box;
  std::uint8_t phase;   // control::Pilot::Phase
};

struct TrialResult {
  int index = 0;
  bool success = false;       // met the suite's criterion (true world)
  bool clean = false;         // faults: recovered, or failed cleanly with a reason
  bool hung = false;          // no event within the time budget
  bool pilot_success = false;
  std::string failure;        // reason when !success ("TARGET_LOST", "OUT_OF_TOLERANCE", ...)
  std::string text;           // the PilotEvent text
  std::string fault;
  double error_mm = 0.0, error_deg = 0.0;
  double time_s = 0.0;
  int cycles = 0;
  int approach_contacts = 0;  // separate contacts while approaching
  Pose goal;                  // goto: robot goal; push/pushto: box goal (true world)
  Box box_start, box_end;
  std::vector<Sample> path;   // every 0.5 s (when recorded)
  std::vector<Pose> believed_path;   // the robot's own (odometry) path in the world, drawn purple when given
};

struct SuiteOptions {
  Suite suite = Suite::kGoto;
  int trials = 200;
  std::uint64_t seed = 1;
  bool legged = false;
  bool record_paths = false;
};

struct SuiteResult {
  Suite suite;
  std::string world;
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;
  double err_mm_median = 0.0, err_mm_p95 = 0.0, err_deg_median = 0.0, err_deg_p95 = 0.0;
  double time_median_s = 0.0, time_p95_s = 0.0;
  double cycles_median = 0.0;
  int contacts_during_approach = 0;
  int hung = 0;
  std::map<std::string, int> failures;
  std::vector<TrialResult> results;
};

TrialSpec makeTrial(Suite suite, int index, std::uint64_t seed);
TrialResult runTrial(const TrialSpec& spec, bool record_path);
// progress(i, n) after each trial.
SuiteResult runSuite(const SuiteOptions& o, const std::function<void(int, int)>& progress);

std::string resultsTable(const SuiteResult& r);
std::string resultsJson(const SuiteResult& r);
// Writes report.md, trajectories.png, errors.png into dir; false + message on error.
bool writeReport(const SuiteResult& r, const SuiteOptions& o, const std::string& dir, std::string* error);

// Draws a top-down picture of one trial (box outlines, goal, robot path).
// Used by the report and the demo; returns false if OpenCV cannot write.
bool drawTrial(const TrialResult& t, const std::string& png_path, int size_px, const std::string& title);

// A frame of a run in progress: the trial so far, the Pilot's box model
// (already in world coordinates, purple) and lines of annotation.
bool drawSnapshot(const TrialResult& partial, const Box* model_world, const std::vector<std::string>& lines,
                  const std::string& png_path, int size_px);
// mkdir -p; false + message on error.
bool makeDirs(const std::string& dir, std::string* error);

double percentile(std::vector<double> v, double p);

}  // namespace hakobu::eval
