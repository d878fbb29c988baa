#include "tools/eval/demo.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "control/pilot.h"
#include "firmware/log/writer.h"
#include "tools/eval/eval.h"
#include "tools/eval/plan_world.h"

namespace hakobu::eval {

using control::angleDiff;
using control::Pilot;

namespace {

constexpr double kDt = 0.032;
constexpr double kDeg = 57.29577951308232;

const char* phaseName(Pilot::Phase p) {
  switch (p) {
    case Pilot::Phase::kModel: return "modelling";
    case Pilot::Phase::kApproach: return "approaching";
    case Pilot::Phase::kPush: return "pushing";
    default: return "idle";
  }
}

msg::GroundTruth truth(const PlanWorld& w, std::uint64_t now, double height) {
  msg::GroundTruth g{};
  g.timestamp_us = now;
  g.robot_x_mm = static_cast<float>(w.trueRobot().x);
  g.robot_y_mm = static_cast<float>(w.trueRobot().y);
  g.robot_theta_rad = static_cast<float>(w.trueRobot().theta);
  g.box_x_mm = static_cast<float>(w.trueBox().pose.x);
  g.box_y_mm = static_cast<float>(w.trueBox().pose.y);
  g.box_theta_rad = static_cast<float>(w.trueBox().pose.theta);
  g.box_length_mm = static_cast<float>(w.trueBox().size_x_mm);
  g.box_width_mm = static_cast<float>(w.trueBox().size_y_mm);
  g.box_height_mm = static_cast<float>(height);
  g.flags = msg::GroundTruth::kBoxVisible | (w.touching() ? msg::GroundTruth::kBoxTouched : 0u);
  return g;
}

}  // namespace

bool runDemo(const std::string& out_dir, DemoResult* result, std::string* error) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!makeDirs(out_dir + "/frames", error)) return false;
  const std::string log_path = out_dir + "/demo.hlog";
  std::FILE* logf = std::fopen(log_path.c_str(), "wb");
  if (!logf) {
    *error = log_path + ": cannot open for writing";
    return false;
  }
  log::FileSink sink(logf);
  log::LogWriter logw(sink);
  logw.begin();

  // The scene: a 300 x 200 x 100 mm box 80 cm ahead, its front toward the
  // robot, so that reaching its back means walking round it.  Locomotion
  // and observation errors at the evaluation's typical levels.
  WorldConfig c;
  c.box.pose = Pose(800.0, 150.0, 2.9);
  c.box.size_x_mm = 200.0;   // front to back
  c.box.size_y_mm = 300.0;   // left to right (the length-wise lines)
  c.box_height_mm = 100.0;
  c.robot = Pose(0.0, 0.0, 0.15);
  c.odo_scale_error = 0.04;
  c.odo_turn_error = -0.04;
  c.odo_drift_rad_per_mm = 0.00005;
  c.obs_size_bias_mm = 3.0;
  c.push_c_scale = 1.1;
  c.push_rot_bias_rad_per_mm = 0.00005;
  c.push_slip = 0.04;
  c.seed = 2007;
  PlanWorld w(c);
  Pilot pilot;

  TrialResult track;
  track.box_start = w.trueBox();
  track.goal = w.trueBox().pose * Pose(control::backGoalX(200.0f, 60.0f), 0.0, 0.0);
  track.success = true;
  msg::PilotRequest go = control::makePilotRequest(msg::PilotRequest::kGotoTarget, 1);
  msg::PilotRequest push = control::makePilotRequest(msg::PilotRequest::kPushTarget, 2);
  push.push_angle_rad = 0.0f;       // forward, along the box's own +x
  push.push_distance_mm = 400.0f;
  push.time_limit_s = 300.0f;
  go.time_limit_s = 300.0f;

  std::uint64_t now = 0;
  int stage = 0;   // 0 goto, 1 push, 2 done
  Box push_start_truth;
  double next_frame = 0.0, next_sample = 0.0, next_odo = 0.0;
  int frame = 0;
  bool prev_touch = false;
  std::uint8_t last_status = 255;
  std::vector<std::string> events;
  const int max_steps = static_cast<int>(700.0 / kDt);
  for (int i = 0; i < max_steps && stage < 2; ++i) {
    now += static_cast<std::uint64_t>(kDt * 1e6);
    w.step(now, kDt);
    const msg::Odometry odo = w.odometry();
    pilot.onOdometry(odo);
    const msg::WaypointStatus st = w.status();
    pilot.onWaypointStatus(st);
    if (st.state != last_status) {
      logw.write(now, st);
      last_status = st.state;
    }
    msg::TargetModel m;
    if (w.view(&m)) {
      pilot.onTarget(m);
      logw.write(now, m);
    }
    if (w.time_s() >= next_odo) {
      next_odo += 0.1;
      logw.write(now, odo);
      logw.write(now, truth(w, now, c.box_height_mm));
    }
    if (i == 0) {
      pilot.request(go, now);
      logw.write(now, go);
      logw.writeText(now, "demo: GotoTarget to the back of the box");
    }
    pilot.tick(now);
    msg::WaypointQueue q;
    while (pilot.popWaypoints(&q)) {
      w.command(q);
      logw.write(now, q);
    }
    msg::HeadCommand h;
    while (pilot.popHead(&h)) logw.write(now, h);
    const bool touch = w.touching();
    if (stage == 0 && touch && !prev_touch) ++result->contacts_during_approach;
    prev_touch = touch;
    if (w.time_s() >= next_sample) {
      next_sample += 0.25;
      track.path.push_back({w.time_s(), w.trueRobot(), w.trueBox().pose, static_cast<std::uint8_t>(pilot.phase())});
    }
    if (w.time_s() >= next_frame) {
      next_frame += 2.0;
      // The Pilot's box model, mapped into the world through the true odometry error.
      const Box& mb = pilot.box();
      Box model_world = mb;
      model_world.pose = w.trueRobot() * w.odomRobot().inverse() * mb.pose;
      track.box_end = w.trueBox();
      char l0[96], l1[96], l2[96];
      std::snprintf(l0, sizeof l0, "hakobu demo  t = %.1f s  (plan-level world)", w.time_s());
      std::snprintf(l1, sizeof l1, "%s: %s, cycle %d", stage == 0 ? "GotoTarget back" : "PushTarget 400 mm",
                    phaseName(pilot.phase()), pilot.cycles());
      std::snprintf(l2, sizeof l2, "purple: Pilot's box model  blue: true box  green: goal");
      char path[64];
      std::snprintf(path, sizeof path, "/frames/frame_%03d.png", frame++);
      drawSnapshot(track, pilot.box().size_x_mm > 0.0 ? &model_world : nullptr, {l0, l1, l2}, out_dir + path, 480);
    }
    msg::PilotEvent e;
    while (pilot.popEvent(&e)) {
      logw.write(now, e);
      char line[160];
      std::snprintf(line, sizeof line, "t=%6.1f s  request %u: %s %s: %s", w.time_s(), e.request_id,
                    e.result == msg::PilotEvent::kSuccess ? "success" : "failure",
                    control::pilotReasonName(e.reason), e.text);
      events.push_back(line);
      logw.writeText(now, line);
      if (stage == 0) {
        const Pose& r = w.trueRobot();
        const Pose g = w.trueBox().pose * Pose(control::backGoalX(200.0f, 60.0f), 0.0, 0.0);
        result->goto_ok = e.result == msg::PilotEvent::kSuccess;
        result->goto_error_mm = std::hypot(r.x - g.x, r.y - g.y);
        result->goto_error_deg = std::fabs(angleDiff(w.trueBox().pose.theta, r.theta)) * kDeg;
        if (!result->goto_ok) { stage = 2; break; }
        stage = 1;
        push_start_truth = w.trueBox();
        pilot.request(push, now);
        logw.write(now, push);
        logw.writeText(now, "demo: PushTarget 400 mm forward");
      } else {
        result->push_ok = e.result == msg::PilotEvent::kSuccess;
        stage = 2;
      }
    }
  }
  result->sim_s = w.time_s();
  track.box_end = w.trueBox();
  track.path.push_back({w.time_s(), w.trueRobot(), w.trueBox().pose, 0});
  if (stage >= 1) {
    const Box& b1 = w.trueBox();
    result->pushed_mm = std::hypot(b1.pose.x - push_start_truth.pose.x, b1.pose.y - push_start_truth.pose.y);
    result->push_heading_deg = angleDiff(b1.pose.theta, push_start_truth.pose.theta) * kDeg;
    track.goal = push_start_truth.pose * Pose(400.0, 0.0, 0.0);
  }
  track.error_mm = std::fabs(result->pushed_mm - 400.0);
  track.error_deg = std::fabs(result->push_heading_deg);
  track.time_s = w.time_s();
  track.success = result->goto_ok && result->push_ok;
  if (!track.success) track.failure = result->goto_ok ? "PUSH FAILED" : "GOTO FAILED";
  drawTrial(track, out_dir + "/trajectory.png", 720, "hakobu demo: approach the back, push 40 cm forward");
  std::fclose(logf);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::string s;
  char line[256];
  s += "hakobu demo: approach the back of a box and push it 40 cm forward\n";
  s += std::string("world: ") + kPlanWorldName + "\n";
  s += "box: 300 mm long (left-right) x 200 mm deep x 100 mm, its front toward the robot; robot 80 cm away\n";
  for (const std::string& e : events) s += "  " + e + "\n";
  std::snprintf(line, sizeof line, "approach: %s, %.0f mm and %.1f deg from the goal (true), %d contacts with the box\n",
                result->goto_ok ? "reached" : "FAILED", result->goto_error_mm, result->goto_error_deg,
                result->contacts_during_approach);
  s += line;
  std::snprintf(line, sizeof line, "push: %s, box moved %.0f mm (asked 400), heading changed %.1f deg (true)\n",
                result->push_ok ? "done" : "FAILED", result->pushed_mm, result->push_heading_deg);
  s += line;
  std::snprintf(line, sizeof line, "time: %.1f s simulated, %.2f s wall\n", result->sim_s, wall);
  s += line;
  s += "files: " + out_dir + "/summary.txt, trajectory.png (top-down: red robot, orange while pushing, blue box,\n"
       "       grey box at the start, green goal), frames/frame_NNN.png (every 2 s, purple: the Pilot's box\n"
       "       model), demo.hlog (hakobu log: messages, ground truth, notes; `hakobu log` reads it)\n";
  result->summary = s;
  const std::string sp = out_dir + "/summary.txt";
  std::FILE* f = std::fopen(sp.c_str(), "w");
  if (!f || std::fputs(s.c_str(), f) < 0) {
    if (f) std::fclose(f);
    *error = sp + ": cannot write";
    return false;
  }
  std::fclose(f);
  return true;
}

}  // namespace hakobu::eval
