// `hakobu demo` in the MuJoCo simulator (the default, `--world sim`): the
// scenario "demo" (tools/sim/scenarios/demo.json) closed loop through
// Vision, Cognition (the Pilot) and Locomotion on the simulated
// OVirtualRobotComm.  One PushTarget request: the Pilot models the box,
// approaches its back and pushes it 400 mm forward.  Writes into out_dir:
//
//   demo.hlog       the log (messages, ground truth, every Nth camera frame)
//   summary.txt     box model vs truth, approach and push vs the request, times
//   trajectory.png  top-down, from the log's ground truth (and odometry)
//   frames/*.png    camera frames replayed from the log with their segments
//
// Everything scored comes from the log's GroundTruth records, so the same
// summary and plot can be made from any simulator log (demoFromLog).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "firmware/log/GroundTruth.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/TargetModel.h"

namespace hakobu::simdemo {

struct SimDemoOptions {
  std::string out_dir = "out/demo";
  std::string scenario = "demo";
  double duration_s = -1;     // <= 0: the scenario's
  int log_frames_every = 10;  // camera frames kept in the log (every Nth)
  int max_frames = 36;        // annotated frames written (at most)
  bool shadows = true;
  bool render = true;         // false: no camera frames (vision sees nothing; for quick checks)
  std::uint64_t seed = 1;
};

// What the log holds, in time order.
struct DemoLog {
  std::vector<msg::GroundTruth> truth;
  std::vector<msg::Odometry> odometry;
  std::vector<msg::PilotEvent> events;
  bool has_request = false;
  msg::PilotRequest request{};
  bool has_target = false;
  msg::TargetModel target{};   // the last model the cognition object sent
  std::vector<msg::TargetModel> targets;   // every model sent (present ones)
  std::uint32_t camera_frames = 0, damaged_records = 0;
};

// Facts only the live run knows (empty/zero when made from a log alone).
struct RunFacts {
  std::vector<std::pair<double, std::uint8_t>> phases;   // (t s, control::Pilot::Phase) at each change
  double sim_s = 0, wall_s = 0, cpu_s = 0, render_wall_s = 0;
  std::uint64_t camera_rendered = 0, motion_frames = 0, contact_frames = 0;
  std::string world;   // which world ran
};

struct DemoScore {
  bool has_model = false;
  double model_length_err_mm = 0, model_width_err_mm = 0, model_orient_err_deg = 0, model_pos_err_mm = 0;
  bool has_push_model = false;  // the model when the first push stroke began
  msg::TargetModel push_model{};
  double push_model_length_err_mm = 0, push_model_width_err_mm = 0, push_model_orient_err_deg = 0,
         push_model_pos_err_mm = 0;
  bool approach_done = false;   // a push stroke began
  double approach_t_s = 0, approach_err_mm = 0, approach_err_deg = 0;
  int approach_contacts = 0;    // separate touches before the first stroke (truth flags)
  bool has_event = false;
  msg::PilotEvent event{};
  double pushed_mm = 0, push_along_mm = 0, push_rot_deg = 0;
  bool push_met = false;        // within 15 % of the distance and 10 deg
};

// Reads a hakobu log; false + *error when it has no ground truth.
bool readDemoLog(const std::vector<std::uint8_t>& bytes, DemoLog* out, std::string* error);
DemoScore scoreDemo(const DemoLog& log, const RunFacts& facts);
std::string demoSummary(const DemoLog& log, const RunFacts& facts, const DemoScore& score);
bool drawDemoTrajectory(const DemoLog& log, const RunFacts& facts, const DemoScore& score,
                        const std::string& png_path, std::string* error);
// Replays the log and writes at most max_frames annotated frames into dir.
// Returns the number written, -1 on error.
int writeDemoFrames(const std::vector<std::uint8_t>& bytes, const DemoLog& log, const RunFacts& facts,
                    int max_frames, const std::string& dir, std::string* error);

struct SimDemoResult {
  DemoScore score;
  RunFacts facts;
  std::string summary;
  int frames_written = 0;
};
// Runs the scenario and writes the outputs.  False + *error on a real
// error (scenario, configuration, output); a push that falls short is not one.
bool runSimDemo(const SimDemoOptions& o, SimDemoResult* result, std::string* error);

}  // namespace hakobu::simdemo
