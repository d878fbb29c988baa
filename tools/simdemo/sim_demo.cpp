#include "tools/simdemo/sim_demo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "control/pilot.h"
#include "firmware/log/reader.h"
#include "firmware/msg/CameraFrame.h"
#include "tools/eval/eval.h"
#include "tools/replay/image_sequence.h"
#include "tools/replay/replay.h"
#include "tools/sim/simulation.h"
#include "tools/sim/stack.h"

namespace hakobu::simdemo {

namespace {

using control::pilot::Box;
using control::pilot::Pose;
constexpr double kDeg = 57.29577951308232;
constexpr double kPi = 3.14159265358979323846;
constexpr double kPushTolFraction = 0.15, kPushTolDeg = 10.0;

double wrap(double a) { return std::remainder(a, 2 * kPi); }
double tS(std::uint64_t us) { return us * 1e-6; }

const char* phaseName(std::uint8_t p) {
  switch (static_cast<control::Pilot::Phase>(p)) {
    case control::Pilot::Phase::kModel: return "modelling";
    case control::Pilot::Phase::kApproach: return "approaching";
    case control::Pilot::Phase::kPush: return "pushing";
    default: return "idle";
  }
}

std::uint8_t phaseAt(const RunFacts& f, double t) {
  std::uint8_t p = 0;
  for (const auto& m : f.phases) {
    if (m.first > t) break;
    p = m.second;
  }
  return p;
}

// The first time a push stroke began, or -1.
double firstPushS(const RunFacts& f) {
  for (const auto& m : f.phases)
    if (m.second == static_cast<std::uint8_t>(control::Pilot::Phase::kPush)) return m.first;
  return -1;
}

const msg::GroundTruth& truthAt(const DemoLog& log, double t) {
  std::size_t i = 0;
  while (i + 1 < log.truth.size() && tS(log.truth[i + 1].timestamp_us) <= t) ++i;
  return log.truth[i];
}

Box trueBox(const msg::GroundTruth& g) {
  Box b;
  b.pose = Pose(g.box_x_mm, g.box_y_mm, g.box_theta_rad);
  b.size_x_mm = g.box_length_mm;   // GroundTruth length: along the heading (front-back)
  b.size_y_mm = g.box_width_mm;
  return b;
}

Pose robotOf(const msg::GroundTruth& g) { return Pose(g.robot_x_mm, g.robot_y_mm, g.robot_theta_rad); }

// World from odometry frame, anchored at the first odometry record (the
// robot's start): later drift shows as the believed path leaving the true one.
bool worldFromOdom(const DemoLog& log, Pose* out) {
  if (log.odometry.empty() || log.truth.empty()) return false;
  const msg::Odometry& o = log.odometry.front();
  const msg::GroundTruth& g = truthAt(log, tS(o.timestamp_us));
  *out = robotOf(g) * Pose(o.x_mm, o.y_mm, o.theta_rad).inverse();
  return true;
}

struct ModelError {
  double length_mm = 0, width_mm = 0, orient_deg = 0, pos_mm = 0;
};

// A model against the truth at time t, in the body frame (model through the
// odometry, truth through the true pose), as `hakobu replay --truth` does.
ModelError modelError(const DemoLog& log, const msg::TargetModel& m, double t) {
  ModelError e;
  std::size_t i = 0;
  while (i + 1 < log.odometry.size() && tS(log.odometry[i + 1].timestamp_us) <= t) ++i;
  const msg::Odometry& o = log.odometry[i];
  const msg::GroundTruth& g = truthAt(log, t);
  const Pose mb = Pose(o.x_mm, o.y_mm, o.theta_rad).inverse() * Pose(m.x_mm, m.y_mm, m.orientation_rad);
  const Pose tb = robotOf(g).inverse() * Pose(g.box_x_mm, g.box_y_mm, g.box_theta_rad);
  e.pos_mm = std::hypot(mb.x - tb.x, mb.y - tb.y);
  double da = wrap(mb.theta - tb.theta);
  if (!m.resolved) da = std::remainder(da, kPi);
  e.orient_deg = std::fabs(da) * kDeg;
  // TargetModel length runs along the box's own y: GroundTruth's width.
  e.length_mm = m.length_mm - g.box_width_mm;
  e.width_mm = m.width_mm - g.box_length_mm;
  return e;
}

}  // namespace

bool readDemoLog(const std::vector<std::uint8_t>& bytes, DemoLog* out, std::string* error) {
  *out = DemoLog();
  log::LogReader r(bytes.data(), bytes.size());
  log::Record rec;
  log::LogError err;
  for (;;) {
    const auto n = r.next(&rec, &err);
    if (n == log::LogReader::Next::kEnd) break;
    if (n == log::LogReader::Next::kError) {
      ++out->damaged_records;
      continue;
    }
    msg::GroundTruth g;
    msg::Odometry o;
    msg::PilotEvent e;
    msg::PilotRequest q;
    msg::TargetModel t;
    if (log::decode(rec, &g)) out->truth.push_back(g);
    else if (log::decode(rec, &o)) out->odometry.push_back(o);
    else if (log::decode(rec, &e)) out->events.push_back(e);
    else if (log::decode(rec, &q)) {
      if (!out->has_request) out->request = q;
      out->has_request = true;
    } else if (log::decode(rec, &t)) {
      if (t.present) {
        out->target = t;
        out->has_target = true;
        out->targets.push_back(t);
      }
    } else if (rec.type == msg::RecordId<msg::CameraFrame>::kValue) {
      ++out->camera_frames;
    }
  }
  if (out->truth.empty()) {
    *error = "the log has no GroundTruth records (not a simulator log)";
    return false;
  }
  return true;
}

DemoScore scoreDemo(const DemoLog& log, const RunFacts& facts) {
  DemoScore s;
  const msg::GroundTruth& g1 = log.truth.back();
  if (log.has_target && !log.odometry.empty()) {
    const ModelError e = modelError(log, log.target, tS(g1.timestamp_us));
    s.has_model = true;
    s.model_pos_err_mm = e.pos_mm;
    s.model_orient_err_deg = e.orient_deg;
    s.model_length_err_mm = e.length_mm;
    s.model_width_err_mm = e.width_mm;
  }
  const double t_push = firstPushS(facts);
  const double t_end = tS(g1.timestamp_us);
  const double t_approach_end = t_push >= 0 ? t_push : t_end;
  // Touches during the approach: separate onsets of kBoxTouched.
  bool prev = false;
  for (const msg::GroundTruth& g : log.truth) {
    if (tS(g.timestamp_us) > t_approach_end) break;
    const bool touch = g.flags & msg::GroundTruth::kBoxTouched;
    if (touch && !prev) ++s.approach_contacts;
    prev = touch;
  }
  if (t_push >= 0 && !log.odometry.empty()) {
    for (const msg::TargetModel& m : log.targets)
      if (tS(m.timestamp_us) <= t_push) {
        s.has_push_model = true;
        s.push_model = m;
      }
    if (s.has_push_model) {
      const ModelError e = modelError(log, s.push_model, tS(s.push_model.timestamp_us));
      s.push_model_pos_err_mm = e.pos_mm;
      s.push_model_orient_err_deg = e.orient_deg;
      s.push_model_length_err_mm = e.length_mm;
      s.push_model_width_err_mm = e.width_mm;
    }
  }
  if (t_push >= 0) {
    s.approach_done = true;
    s.approach_t_s = t_push;
    const msg::GroundTruth& ga = truthAt(log, t_push);
    const double alpha = log.has_request ? log.request.push_angle_rad : 0.0;
    const double gx = log.has_request ? log.request.goal_x_mm : -350.0;
    const double gy = log.has_request ? log.request.goal_y_mm : 0.0;
    const Pose goal = trueBox(ga).pose * Pose(gx, gy, alpha);
    const Pose r = robotOf(ga);
    s.approach_err_mm = std::hypot(r.x - goal.x, r.y - goal.y);
    s.approach_err_deg = std::fabs(wrap(r.theta - goal.theta)) * kDeg;
    // The push, from the first stroke to the end (true box).
    const Pose b0 = trueBox(ga).pose, b1 = trueBox(g1).pose;
    s.pushed_mm = std::hypot(b1.x - b0.x, b1.y - b0.y);
    const double dir = b0.theta + alpha;
    s.push_along_mm = std::cos(dir) * (b1.x - b0.x) + std::sin(dir) * (b1.y - b0.y);
    s.push_rot_deg = wrap(b1.theta - b0.theta) * kDeg;
    const double want = log.has_request && log.request.push_distance_mm > 0 ? log.request.push_distance_mm : 400.0;
    const double want_rot = log.has_request ? log.request.push_rotation_rad * kDeg : 0.0;
    s.push_met = std::fabs(s.pushed_mm - want) <= kPushTolFraction * want &&
                 std::fabs(s.push_rot_deg - want_rot) <= kPushTolDeg;
  }
  for (const msg::PilotEvent& e : log.events)
    if (!log.has_request || e.request_id == log.request.request_id) {
      s.has_event = true;
      s.event = e;
    }
  return s;
}

std::string demoSummary(const DemoLog& log, const RunFacts& facts, const DemoScore& s) {
  std::string o;
  char b[320];
  const msg::GroundTruth& g0 = log.truth.front();
  const msg::GroundTruth& g1 = log.truth.back();
  const double want = log.has_request && log.request.push_distance_mm > 0 ? log.request.push_distance_mm : 400.0;
  o += "hakobu demo: model the box, approach its back, push it 40 cm forward\n";
  o += "world: " + (facts.world.empty() ? std::string("a simulator log") : facts.world) + "\n";
  std::snprintf(b, sizeof b,
                "box (truth): %.0f mm left-right x %.0f mm front-back x %.0f mm at (%.0f, %.0f) mm, heading %.1f deg;"
                " robot starts at (%.0f, %.0f), heading %.1f deg\n",
                g0.box_width_mm, g0.box_length_mm, g0.box_height_mm, g0.box_x_mm, g0.box_y_mm,
                g0.box_theta_rad * kDeg, g0.robot_x_mm, g0.robot_y_mm, g0.robot_theta_rad * kDeg);
  o += b;
  if (s.has_push_model) {
    std::snprintf(b, sizeof b,
                  "box model when the push began (t = %.1f s, %u views, %s): length %.0f mm (error %+.0f), width"
                  " %.0f mm (error %+.0f), orientation error %.1f deg, centre %.0f mm off (body frame)\n",
                  tS(s.push_model.timestamp_us), s.push_model.views,
                  s.push_model.resolved ? "orientation resolved" : "orientation ambiguous by 180 deg",
                  s.push_model.length_mm, s.push_model_length_err_mm, s.push_model.width_mm, s.push_model_width_err_mm,
                  s.push_model_orient_err_deg, s.push_model_pos_err_mm);
    o += b;
  }
  if (s.has_model) {
    std::snprintf(b, sizeof b,
                  "box model at the end (%u views, %s): length %.0f mm (error %+.0f), width %.0f mm (error %+.0f),"
                  " orientation error %.1f deg, centre %.0f mm off (body frame)\n",
                  log.target.views, log.target.resolved ? "orientation resolved" : "orientation ambiguous by 180 deg",
                  log.target.length_mm, s.model_length_err_mm, log.target.width_mm, s.model_width_err_mm,
                  s.model_orient_err_deg, s.model_pos_err_mm);
    o += b;
  } else {
    o += "box model at the end: none (no TargetModel with odometry in the log)\n";
  }
  if (s.approach_done) {
    std::snprintf(b, sizeof b,
                  "approach: first push stroke at t = %.1f s, robot %.0f mm and %.1f deg from the goal"
                  " (%.0f, %.0f) mm behind the box (truth); %d contact%s with the box during the approach\n",
                  s.approach_t_s, s.approach_err_mm, s.approach_err_deg,
                  log.has_request ? log.request.goal_x_mm : -350.0, log.has_request ? log.request.goal_y_mm : 0.0,
                  s.approach_contacts, s.approach_contacts == 1 ? "" : "s");
    o += b;
    std::snprintf(b, sizeof b,
                  "push (truth, first stroke to the end): box moved %.0f mm (%.0f mm along the push) and turned"
                  " %+.1f deg; requested %.0f mm, 0 deg\n",
                  s.pushed_mm, s.push_along_mm, s.push_rot_deg, want);
    o += b;
    std::snprintf(b, sizeof b, "push vs request (within 15 %% and 10 deg): %s\n",
                  s.push_met ? "MET" : "NOT MET");
    o += b;
  } else {
    std::snprintf(b, sizeof b, "approach: %s; %d contact%s with the box\n",
                  facts.phases.empty() ? "not known (no Pilot phase record: scored from a log alone)"
                                       : "did not reach a push stroke",
                  s.approach_contacts, s.approach_contacts == 1 ? "" : "s");
    o += b;
    o += "push: none\n";
  }
  if (s.has_event) {
    const char* res = s.event.result == msg::PilotEvent::kSuccess   ? "success"
                      : s.event.result == msg::PilotEvent::kFailure ? "failure"
                                                                    : "aborted";
    std::snprintf(b, sizeof b, "Pilot event: request %u %s, reason %s, \"%.48s\" at t = %.1f s (%u cycles)\n",
                  s.event.request_id, res, control::pilotReasonName(s.event.reason), s.event.text,
                  tS(s.event.timestamp_us), s.event.cycles);
    o += b;
  } else {
    o += "Pilot event: none (the request did not end in the run)\n";
  }
  // The verdict in one place: the truth against the goal, and the Pilot's claim against the truth.
  {
    const double want_rot = log.has_request ? log.request.push_rotation_rad * kDeg : 0.0;
    const bool approach_met = s.approach_done && s.approach_err_mm <= 40.0 && s.approach_err_deg <= 10.0 &&
                              s.approach_contacts == 0;
    if (s.approach_done) {
      std::snprintf(b, sizeof b,
                    "truth vs goal: approach %.0f mm / %.1f deg from its goal with %d contact%s (40 mm, 10 deg, none:"
                    " %s); push %.0f mm for %.0f requested (%+.0f mm, %+.0f %%) and %+.1f deg for %+.1f (15 %%, 10"
                    " deg: %s)\n",
                    s.approach_err_mm, s.approach_err_deg, s.approach_contacts, s.approach_contacts == 1 ? "" : "s",
                    approach_met ? "met" : "NOT MET", s.pushed_mm, want, s.pushed_mm - want,
                    100.0 * (s.pushed_mm - want) / want, s.push_rot_deg, want_rot, s.push_met ? "met" : "NOT MET");
    } else {
      std::snprintf(b, sizeof b, "truth vs goal: no push stroke began; %d contact%s with the box: NOT MET\n",
                    s.approach_contacts, s.approach_contacts == 1 ? "" : "s");
    }
    o += b;
    if (s.has_event) {
      const bool claimed = s.event.result == msg::PilotEvent::kSuccess;
      const bool met = s.approach_done && s.push_met;
      std::snprintf(b, sizeof b, "the Pilot claimed %s; the truth says %s: %s\n", claimed ? "success" : "failure",
                    met ? "success" : "failure", claimed == met ? "the claim agrees" : "the claim is WRONG");
      o += b;
    }
  }
  std::snprintf(b, sizeof b, "robot at the end (truth): (%.0f, %.0f) mm, heading %.1f deg; box at (%.0f, %.0f) mm, heading %.1f deg\n",
                g1.robot_x_mm, g1.robot_y_mm, g1.robot_theta_rad * kDeg, g1.box_x_mm, g1.box_y_mm,
                g1.box_theta_rad * kDeg);
  o += b;
  Pose wfo;
  if (worldFromOdom(log, &wfo)) {
    const msg::Odometry& od = log.odometry.back();
    const Pose believed = wfo * Pose(od.x_mm, od.y_mm, od.theta_rad);
    const msg::GroundTruth& gt = truthAt(log, tS(od.timestamp_us));
    std::snprintf(b, sizeof b,
                  "odometry at the end: %.0f mm and %+.1f deg off the true pose after %.0f mm walked"
                  " (the Pilot's own push figures are in this frame)\n",
                  std::hypot(believed.x - gt.robot_x_mm, believed.y - gt.robot_y_mm),
                  wrap(believed.theta - gt.robot_theta_rad) * kDeg, od.distance_mm);
    o += b;
  }
  if (facts.wall_s > 0) {
    std::snprintf(b, sizeof b,
                  "time: %.1f s simulated, %.1f s wall (%.1f s CPU in this process; %.1f s wall rendering %llu camera"
                  " frames), contact in %llu of %llu motion frames\n",
                  facts.sim_s, facts.wall_s, facts.cpu_s, facts.render_wall_s,
                  static_cast<unsigned long long>(facts.camera_rendered),
                  static_cast<unsigned long long>(facts.contact_frames),
                  static_cast<unsigned long long>(facts.motion_frames));
  } else {
    std::snprintf(b, sizeof b, "time: %.1f s in the log\n", tS(g1.timestamp_us));
  }
  o += b;
  return o;
}

bool drawDemoTrajectory(const DemoLog& log, const RunFacts& facts, const DemoScore& s, const std::string& png_path,
                        std::string* error) {
  eval::TrialResult t;
  t.box_start = trueBox(log.truth.front());
  t.box_end = trueBox(log.truth.back());
  const double want = log.has_request && log.request.push_distance_mm > 0 ? log.request.push_distance_mm : 400.0;
  if (s.approach_done) {
    const Box b0 = trueBox(truthAt(log, s.approach_t_s));
    t.goal = b0.pose * Pose(want, 0.0, 0.0);   // where the box should end
  } else {
    t.goal = t.box_start.pose * Pose(log.has_request ? log.request.goal_x_mm : -350.0, 0.0, 0.0);
  }
  double next = -1;
  for (const msg::GroundTruth& g : log.truth) {
    const double ts = tS(g.timestamp_us);
    if (ts < next) continue;
    next = ts + 0.2;
    t.path.push_back({ts, robotOf(g), trueBox(g).pose, phaseAt(facts, ts)});
  }
  Pose wfo;
  if (worldFromOdom(log, &wfo))
    for (const msg::Odometry& o : log.odometry) t.believed_path.push_back(wfo * Pose(o.x_mm, o.y_mm, o.theta_rad));
  t.success = s.push_met && s.has_event;
  t.failure = !s.approach_done ? "NO PUSH" : s.push_met ? "" : "PUSH NOT MET";
  t.error_mm = s.approach_done ? std::fabs(s.pushed_mm - want) : 0.0;
  t.error_deg = std::fabs(s.push_rot_deg);
  t.time_s = tS(log.truth.back().timestamp_us);
  if (!eval::drawTrial(t, png_path, 720,
                       "hakobu demo (MuJoCo, truth): red robot, orange pushing, purple odometry, blue box")) {
    *error = png_path + ": cannot write";
    return false;
  }
  return true;
}

int writeDemoFrames(const std::vector<std::uint8_t>& bytes, const DemoLog& log, const RunFacts& facts,
                    int max_frames, const std::string& dir, std::string* error) {
  if (!eval::makeDirs(dir, error)) return -1;
  if (log.camera_frames == 0 || max_frames <= 0) return 0;
  const std::uint32_t every = std::max<std::uint32_t>(1, (log.camera_frames + max_frames - 1) / max_frames);
  int written = 0;
  bool failed = false;
  try {
    replay::Replayer rp(bytes, replay::ReplayOptions());
    rp.run([&](const replay::FrameResult& r) {
      if (failed || r.index % every != 0) return;
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%05u.png", r.index);
      const std::string path = dir + name;
      std::string e;
      if (!replay::writeAnnotatedFrame(r, rp, path, &e)) {
        *error = e;
        failed = true;
        return;
      }
      // Enlarge and caption: time, the Pilot's phase, the truth.
      cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
      if (img.empty()) {
        *error = path + ": cannot read back";
        failed = true;
        return;
      }
      cv::Mat big;
      cv::resize(img, big, cv::Size(img.cols * 2, img.rows * 2), 0, 0, cv::INTER_NEAREST);
      cv::Mat out(big.rows + 44, big.cols, CV_8UC3, cv::Scalar(255, 255, 255));
      big.copyTo(out(cv::Rect(0, 0, big.cols, big.rows)));
      const double ts = tS(r.t_us);
      char l0[160], l1[160];
      std::snprintf(l0, sizeof l0, "t %.1f s  log frame %u  Pilot: %s  segments %u  model %s", ts, r.index,
                    facts.phases.empty() ? "?" : phaseName(phaseAt(facts, ts)), r.lines.num_segments,
                    r.has_target ? "yes" : "no");
      if (r.has_truth) {
        const double d = std::hypot(r.truth.box_x_mm - r.truth.robot_x_mm, r.truth.box_y_mm - r.truth.robot_y_mm);
        std::snprintf(l1, sizeof l1, "truth: box centre %.0f mm away%s%s", d,
                      (r.truth.flags & msg::GroundTruth::kBoxVisible) ? ", in view" : ", not in view",
                      (r.truth.flags & msg::GroundTruth::kBoxTouched) ? ", touching" : "");
      } else {
        std::snprintf(l1, sizeof l1, "no truth");
      }
      cv::putText(out, l0, {4, big.rows + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
      cv::putText(out, l1, {4, big.rows + 36}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
      if (!cv::imwrite(path, out)) {
        *error = path + ": cannot write";
        failed = true;
        return;
      }
      ++written;
    });
  } catch (const std::exception& e) {
    *error = std::string("replaying the log: ") + e.what();
    return -1;
  }
  return failed ? -1 : written;
}

bool runSimDemo(const SimDemoOptions& o, SimDemoResult* result, std::string* error) {
  *result = SimDemoResult();
  if (!eval::makeDirs(o.out_dir + "/frames", error)) return false;
  const std::string log_path = o.out_dir + "/demo.hlog";
  RunFacts& f = result->facts;
  auto cpu = [] {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
  };
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu();
  try {
    sim::Scenario scenario = sim::loadScenario(o.scenario);
    if (o.duration_s > 0) scenario.duration_s = o.duration_s;
    if (!o.shadows) scenario.world.light.shadows = false;
    if (!scenario.has_request) {
      *error = scenario.source + ": the scenario has no request for the Pilot";
      return false;
    }
    sim::SimOptions so;
    so.seed = o.seed;
    so.render = o.render;
    so.log_path = log_path;
    so.log_frames_every = std::max(1, o.log_frames_every);
    // The objects first: the simulation's runtime unbinds their ports when
    // it is destroyed, so they must outlive it.
    sim::StackOptions sto;
    sto.target_spec_json = scenario.target_spec_json;
    sto.floor_tapes = scenario.world.floor_tapes;
    sto.robot_start = scenario.robot_start;
    sim::Stack stack(sto);
    // Our own scripted console, for the same reason (the simulation's own
    // one is destroyed before its runtime unbinds it).
    sim::ScriptedConsole console;
    so.scripted_console = false;
    sim::Simulation s(scenario, so);
    stack.addTo(s);
    s.add(console);
    s.wire(std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG");
    s.start();
    bool requested = false;
    std::uint8_t last_phase = 255;
    while (s.timeS() < scenario.duration_s) {
      s.advance(0.032);
      if (!requested && s.timeS() >= 0.5) {
        requested = true;
        if (!console.send(scenario.request)) {
          *error = "nobody took the PilotRequest (no Cognition object wired)";
          return false;
        }
      }
      const std::uint8_t p = static_cast<std::uint8_t>(stack.pilot.pilot().phase());
      if (p != last_phase) {
        f.phases.emplace_back(s.timeS(), p);
        last_phase = p;
      }
      bool done = false;
      for (const msg::PilotEvent& e : console.events()) done = done || e.request_id == scenario.request.request_id;
      if (done) break;
    }
    s.finish();
    f.sim_s = s.timeS();
    f.render_wall_s = s.stats().render_wall_s;
    f.camera_rendered = s.stats().camera_frames;
    f.motion_frames = s.stats().motion_frames;
    f.contact_frames = s.stats().contact_frames;
    f.world = "MuJoCo simulator, scenario " + scenario.name + " (" + scenario.source + "), seed " +
              std::to_string(o.seed) + ", closed loop Vision -> Cognition (Pilot) -> Locomotion";
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  std::vector<std::uint8_t> bytes;
  DemoLog log;
  if (!replay::readFile(log_path, &bytes, error) || !readDemoLog(bytes, &log, error)) {
    *error = log_path + ": " + *error;
    return false;
  }
  result->score = scoreDemo(log, f);
  if (!drawDemoTrajectory(log, f, result->score, o.out_dir + "/trajectory.png", error)) return false;
  result->frames_written = writeDemoFrames(bytes, log, f, o.max_frames, o.out_dir + "/frames", error);
  if (result->frames_written < 0) return false;
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  f.cpu_s = cpu() - cpu0;
  result->summary = demoSummary(log, f, result->score);
  char b[256];
  std::snprintf(b, sizeof b,
                "files: %s/summary.txt, trajectory.png, frames/ (%d annotated camera frames), demo.hlog (%u camera"
                " frames, every %d; `hakobu replay %s/demo.hlog --truth`)\n",
                o.out_dir.c_str(), result->frames_written, log.camera_frames, std::max(1, o.log_frames_every),
                o.out_dir.c_str());
  result->summary += b;
  const std::string sp = o.out_dir + "/summary.txt";
  std::FILE* fp = std::fopen(sp.c_str(), "w");
  if (!fp || std::fputs(result->summary.c_str(), fp) < 0) {
    if (fp) std::fclose(fp);
    *error = sp + ": cannot write";
    return false;
  }
  std::fclose(fp);
  return true;
}

}  // namespace hakobu::simdemo
