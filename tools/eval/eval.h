// The Pilot's evaluation suite (`hakobu eval`): randomised closed-loop
// trials of GotoTarget, PushTarget, PushToPose and fault recovery, their
// statistics, the results table, JSON and the Markdown/PNG report.
// Host only.  Trials run in the MuJoCo simulator when a trial runner for it
// is given (tools/simdemo/sim_eval.h; `hakobu eval` does by default), else
// in the plan-level world (tools/eval/plan_world.h); every table and report
// names its world.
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

// Where the trials run: the randomisation differs (the simulator's box sizes
// and noise levels, the plan world's own ranges).
enum class WorldKind { kPlan, kSim };

// What only the MuJoCo world uses (drawn for every trial, ignored by the plan world).
struct SimParams {
  double box_height_mm = 90.0;
  double box_mass_kg = 0.4, box_friction = 0.5;
  double camera_noise_y = 2.5, camera_noise_c = 2.0, vignetting = 0.35;
  double odometry_noise_scale = 1.0;
  double sun = 0.65, ambient = 0.35;
  std::uint64_t seed = 1;   // the simulator's own noise
};

struct TrialSpec {
  Suite suite = Suite::kGoto;
  int index = 0;
  std::uint64_t suite_seed = 1;   // makeTrial(suite, index, suite_seed) made it
  WorldKind kind = WorldKind::kPlan;
  WorldConfig world;
  SimParams sim;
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
  bool within = false;        // the truth met the suite's base criterion (whatever the Pilot said)
  bool claim_wrong = false;   // the Pilot's success/failure disagrees with the truth
  std::string failure;        // reason when !success ("TARGET_LOST", "OUT_OF_TOLERANCE", ...)
  std::string text;           // the PilotEvent text
  std::string fault;
  double error_mm = 0.0, error_deg = 0.0;
  double time_s = 0.0;         // simulated time from the request to its event
  double wall_s = 0.0;         // wall time the trial took
  double cpu_s = 0.0;          // CPU time of the process running it (renderer threads included)
  int cycles = 0;
  int approach_contacts = 0;  // separate contacts while approaching
  double odo_err_mm = -1.0, odo_err_deg = -1.0;   // the robot's odometry against the truth at the end (<0: unknown)
  // The Pilot's belief of the box (its drift-corrected world) against the
  // true box at the end (<0: unknown); the heading modulo a half turn.
  double belief_err_mm = -1.0, belief_err_deg = -1.0;
  // Where the belief of the push went wrong (BeliefAttribution; strokes < 0:
  // no push began): the error of the believed push (distance mm, turn deg)
  // the strokes added, and what the updates while the box stood added.
  int strokes = -1;
  double stroke_err_mm = 0.0, stroke_err_deg = 0.0, stand_err_mm = 0.0, stand_err_deg = 0.0;
  Pose goal;                  // goto: robot goal; push/pushto: box goal (true world)
  Box box_start, box_end;
  std::vector<Sample> path;   // every 0.5 s (when recorded)
  std::vector<Pose> believed_path;   // the robot's own (odometry) path in the world, drawn purple when given
};

// Where the belief of a push goes wrong.  At each of the Pilot's decisions
// the push as believed (the box's distance from where it stood when the
// push began, and its turn since) is compared with the push in truth; the
// change of that error since the previous decision is a stroke's when the
// chest touched the box in between, else an update's while the box stood
// (a re-model, a re-measure from nearer, a drift correction).  The sums are
// signed: they add up to the belief's error of the push at the last one.
class BeliefAttribution {
 public:
  // The push begins: the box as believed and as it truly stands (world).
  void start(const Pose& believed, const Pose& truth);
  bool started() const { return started_; }
  void decision(bool touched_since, const Pose& believed, const Pose& truth);
  // A trial's runner calls this each step: the push begins with the first
  // step pushing (the Pilot's push phase, with a box); then each change of
  // the Pilot's cycle count is a decision, a stroke's when the robot touched
  // the box since the one before.
  void step(bool pushing, int cycles, bool touching, const Pose& believed, const Pose& truth);
  // At the trial's end: the last decision, and the split into r (r->strokes
  // stays -1 when no push began).
  void finish(const Pose& believed, const Pose& truth, TrialResult* r);
  int strokes() const { return strokes_; }
  double strokeMm() const { return stroke_mm_; }
  double strokeRad() const { return stroke_rad_; }
  double standMm() const { return stand_mm_; }
  double standRad() const { return stand_rad_; }

 private:
  bool started_ = false;
  Pose believed0_, truth0_;
  double last_mm_ = 0.0, last_rad_ = 0.0;
  int cycles_ = -1;              // the Pilot's cycle count at the last decision (step)
  bool touched_since_ = false;   // ... and whether the robot touched the box since
  int strokes_ = 0;
  double stroke_mm_ = 0.0, stroke_rad_ = 0.0, stand_mm_ = 0.0, stand_rad_ = 0.0;
};

// Runs one trial in some world; judge() scores it.
using TrialRunner = std::function<TrialResult(const TrialSpec&, bool record_path)>;

struct SuiteOptions {
  Suite suite = Suite::kGoto;
  int trials = 200;
  std::uint64_t seed = 1;
  bool legged = false;
  bool record_paths = false;
  int first = 0;              // trial indices first .. first+trials-1
  int jobs = 1;               // worker processes (each runs whole trials)
  WorldKind kind = WorldKind::kPlan;
  TrialRunner runner;         // empty: the plan-level world (runTrial)
  std::string world_name;     // empty: kPlanWorldName
  std::string command;        // the command line, for the report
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
  int claims_wrong = 0;          // Pilot said success, truth says not (or the reverse)
  int claimed_success_wrongly = 0;
  double wall_median_s = 0.0, wall_total_s = 0.0;   // per trial; the whole suite
  double cpu_median_s = 0.0, cpu_total_s = 0.0;     // per trial; all trials
  double odo_err_mm_median = -1.0, odo_err_deg_median = -1.0;   // odometry vs truth at the end (<0: unknown)
  // The Pilot's box belief vs the true box at the end, median and 90th percentile (<0: unknown).
  double belief_err_mm_median = -1.0, belief_err_deg_median = -1.0;
  double belief_err_mm_p90 = -1.0, belief_err_deg_p90 = -1.0;
  // The push belief's error split (RMS over the trials that pushed; <0: none did).
  double stroke_err_mm_rms = -1.0, stroke_err_deg_rms = -1.0, stand_err_mm_rms = -1.0, stand_err_deg_rms = -1.0;
  int jobs = 1;
  std::map<std::string, int> failures;
  std::vector<TrialResult> results;
};

TrialSpec makeTrial(Suite suite, int index, std::uint64_t seed, WorldKind kind = WorldKind::kPlan);
// The plan-level world's runner.
TrialResult runTrial(const TrialSpec& spec, bool record_path);

// The truth at the end of a trial, in the world frame, as any runner sees it.
struct TrialOutcome {
  bool ended = false;            // a PilotEvent arrived (else: hung)
  msg::PilotEvent event{};
  Box box_start, box_end;        // push: box_start is where the box stood when pushing began
  Pose robot_end;
  int approach_contacts = 0;
};
// Scores a trial against its spec from the truth: success, within,
// claim_wrong, failure, error_mm/deg, goal.  Fills res (keeps index, path, times).
void judge(const TrialSpec& spec, const TrialOutcome& out, TrialResult* res);
// One line of text per result (worker processes hand results back this way).
std::string serializeResult(const TrialResult& r);
bool parseResult(const std::string& line, TrialResult* r);
// progress(i, n) after each trial.
SuiteResult runSuite(const SuiteOptions& o, const std::function<void(int, int)>& progress);

std::string resultsTable(const SuiteResult& r);
std::string resultsJson(const SuiteResult& r);
// Writes report.md, trajectories.png, errors.png, result.json (the --json object) into dir;
// false + message on error.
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
