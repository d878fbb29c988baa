#include "tools/eval/eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "control/pilot_push_model.h"

namespace hakobu::eval {

using control::angleDiff;
using control::Pilot;
using control::pilot::Footprint;
using control::pilot::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
constexpr double kDt = 0.032;
constexpr double kBudgetS = 900.0;   // no event by then: hung

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t s) : g(s) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  double gauss(double s) { return std::normal_distribution<double>(0.0, s)(g); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(g); }
};

// Box, locomotion, observation and pushing parameters at realistic levels.
void randomWorld(Rng& r, WorldConfig* w) {
  // Length (left-right, the length-wise lines) along the box's y, depth along x.
  w->box.size_y_mm = r.uni(200.0, 450.0);
  w->box.size_x_mm = std::min(w->box.size_y_mm, r.uni(120.0, 260.0));
  w->box.pose = Pose(r.uni(-200.0, 200.0), r.uni(-200.0, 200.0), r.uni(-kPi, kPi));
  w->box_height_mm = 100.0;
  w->odo_scale_error = r.gauss(0.05);
  w->odo_turn_error = r.gauss(0.05);
  w->odo_drift_rad_per_mm = r.gauss(0.0001);
  w->obs_size_bias_mm = r.gauss(5.0);
  w->push_c_scale = r.uni(0.75, 1.3);
  w->push_rot_bias_rad_per_mm = r.gauss(0.00008);
  w->push_slip = r.uni(0.0, 0.1);
  w->seed = r.g();
}

// A robot pose around the box: random bearing, 350..1000 mm from the outline,
// roughly facing the box.
Pose randomStart(Rng& r, const Box& box) {
  const double b = r.uni(-kPi, kPi);
  const Vec2 p = control::pilot::safeCirclePoint(box, b, r.uni(350.0, 1000.0));
  const double face = std::atan2(box.pose.y - p.y(), box.pose.x - p.x());
  return Pose(p.x(), p.y(), face + r.gauss(0.4));
}

double wrapDeg(double rad) { return std::fabs(control::normalizeAngle(rad)) * kDeg; }

}  // namespace

bool parseSuite(const std::string& s, Suite* out) {
  if (s == "goto") *out = Suite::kGoto;
  else if (s == "push") *out = Suite::kPush;
  else if (s == "pushto") *out = Suite::kPushTo;
  else if (s == "faults") *out = Suite::kFaults;
  else return false;
  return true;
}

const char* suiteName(Suite s) {
  switch (s) {
    case Suite::kGoto: return "goto";
    case Suite::kPush: return "push";
    case Suite::kPushTo: return "pushto";
    default: return "faults";
  }
}

TrialSpec makeTrial(Suite suite, int index, std::uint64_t seed) {
  Rng r(seed * 1000003ull + static_cast<std::uint64_t>(index) * 7919ull + static_cast<std::uint64_t>(suite) * 104729ull);
  TrialSpec t;
  t.suite = suite;
  t.index = index;
  randomWorld(r, &t.world);
  const Footprint fp = control::pilot::defaultFootprint();
  const Box& box = t.world.box;
  Suite base = suite;
  if (suite == Suite::kFaults) {
    static const char* kFaults[5] = {"drops", "nudge", "occlusion", "slip", "removed"};
    t.fault = kFaults[index % 5];
    t.world.frame_drop = 0.2;
    base = r.pick(2) ? Suite::kPush : Suite::kGoto;
    if (t.fault == "nudge") {
      t.world.nudge_at_s = r.uni(3.0, 8.0);
      t.world.nudge = Pose(r.uni(-100.0, 100.0), r.uni(-100.0, 100.0), r.uni(-0.3, 0.3));
    } else if (t.fault == "occlusion") {
      t.world.occlusion_from_s = r.uni(2.0, 6.0);
      t.world.occlusion_to_s = t.world.occlusion_from_s + r.uni(3.0, 6.0);
    } else if (t.fault == "slip") {
      t.world.slip_at_s = r.uni(3.0, 8.0);
      t.world.slip = Pose(r.gauss(40.0), r.gauss(40.0), r.gauss(0.1));
    } else if (t.fault == "removed") {
      t.world.box_removed_at_s = r.uni(1.0, 4.0);
    }
  }
  t.world.robot = randomStart(r, box);
  if (base == Suite::kGoto) {
    t.request = control::makePilotRequest(msg::PilotRequest::kGotoTarget, static_cast<std::uint32_t>(index + 1));
    const double phi = r.uni(-kPi, kPi);
    // A goal standoff from the outline along object-centric bearing phi.
    Box local = box;
    local.pose = Pose(0.0, 0.0, 0.0);
    const Vec2 g = control::pilot::safeCirclePoint(local, phi, fp.front_mm + r.uni(40.0, 150.0));
    t.request.goal_x_mm = static_cast<float>(g.x());
    t.request.goal_y_mm = static_cast<float>(g.y());
  } else if (base == Suite::kPush) {
    t.request = control::makePilotRequest(msg::PilotRequest::kPushTarget, static_cast<std::uint32_t>(index + 1));
    control::pilot::PushPrimitive prim;
    prim.face = r.pick(4);
    bool rotate = suite == Suite::kPush && r.uni(0.0, 1.0) < 0.25;
    if (rotate) {
      // Turning needs a face long enough to push well off its centre: one of
      // the long faces (pushing along the box's x), if it is long enough.
      prim.face = r.pick(2) * 2;
      rotate = control::pilot::faceHalfLength(box, prim.face) >= fp.half_width_mm + 40.0;
      if (!rotate) prim.face = r.pick(4);
    }
    const double alpha = control::pilot::faceAngle(prim.face);
    if (rotate) {
      const double sign = r.pick(2) ? 1.0 : -1.0;
      t.request.push_rotation_rad = static_cast<float>(sign * r.uni(0.25, 0.6));
      // Push off-centre on the side that turns the box the requested way.
      prim.offset_mm = -sign * std::max(0.0, control::pilot::faceHalfLength(box, prim.face) - 15.0);
    } else {
      t.request.push_distance_mm = static_cast<float>(r.uni(150.0, 500.0));
    }
    const Vec2 s = control::pilot::pushStart(box, prim, fp, 60.0);
    t.request.goal_x_mm = static_cast<float>(s.x());
    t.request.goal_y_mm = static_cast<float>(s.y());
    t.request.push_angle_rad = static_cast<float>(alpha);
    if (r.pick(2)) {   // half the trials start where an approach would have ended
      const Pose start = box.pose * Pose(s.x(), s.y(), alpha);
      t.world.robot = start * Pose(r.gauss(20.0), r.gauss(20.0), r.gauss(0.08));
    }
  } else {
    t.request = control::makePilotRequest(msg::PilotRequest::kPushToPose, static_cast<std::uint32_t>(index + 1));
    const double d = r.uni(150.0, 450.0), dir = r.uni(-kPi, kPi);
    t.request.world_x_mm = static_cast<float>(box.pose.x + d * std::cos(dir));
    t.request.world_y_mm = static_cast<float>(box.pose.y + d * std::sin(dir));
    t.request.world_theta_rad = static_cast<float>(control::normalizeAngle(box.pose.theta + r.uni(-0.6, 0.6)));
  }
  t.request.time_limit_s = 600.0f;
  return t;
}

TrialResult runTrial(const TrialSpec& spec, bool record_path) {
  PlanWorld w(spec.world);
  Pilot pilot;
  TrialResult res;
  res.index = spec.index;
  res.fault = spec.fault;
  res.box_start = w.trueBox();
  // The PushToPose goal is in the odometry frame, which starts equal to the world.
  msg::PilotRequest req = spec.request;
  std::uint64_t now = 0;
  bool ended = false, prev_touch = false;
  msg::PilotEvent ev{};
  double next_sample = 0.0;
  const int steps = static_cast<int>(kBudgetS / kDt);
  const bool is_goto = req.kind == msg::PilotRequest::kGotoTarget;
  bool push_began = false;
  for (int i = 0; i < steps && !ended; ++i) {
    now += static_cast<std::uint64_t>(kDt * 1e6);
    w.allowFaults(pilot.phase() == Pilot::Phase::kApproach);
    w.step(now, kDt);
    // Push progress counts from where the box stood when pushing began.
    if (!push_began && pilot.phase() == Pilot::Phase::kPush) {
      push_began = true;
      if (req.kind == msg::PilotRequest::kPushTarget) res.box_start = w.trueBox();
    }
    pilot.onOdometry(w.odometry());
    pilot.onWaypointStatus(w.status());
    msg::TargetModel m;
    if (w.view(&m)) pilot.onTarget(m);
    if (i == 0) pilot.request(req, now);
    pilot.tick(now);
    msg::WaypointQueue q;
    while (pilot.popWaypoints(&q)) w.command(q);
    msg::HeadCommand h;
    while (pilot.popHead(&h)) {}
    const bool approaching = is_goto || pilot.phase() == Pilot::Phase::kApproach;
    const bool touch = w.touching();
    if (approaching && touch && !prev_touch) ++res.approach_contacts;
    prev_touch = touch;
    if (record_path && w.time_s() >= next_sample) {
      next_sample += 0.5;
      res.path.push_back({w.time_s(), w.trueRobot(), w.trueBox().pose, static_cast<std::uint8_t>(pilot.phase())});
    }
    if (pilot.popEvent(&ev)) ended = true;
  }
  res.time_s = w.time_s();
  res.box_end = w.trueBox();
  if (record_path) res.path.push_back({w.time_s(), w.trueRobot(), w.trueBox().pose, 0});
  if (!ended) {
    res.hung = true;
    res.failure = "HUNG";
    return res;
  }
  res.cycles = ev.cycles;
  res.text = ev.text;
  res.pilot_success = ev.result == msg::PilotEvent::kSuccess;
  const Box& b0 = res.box_start;
  const Box& b1 = res.box_end;
  bool within = false;
  if (is_goto) {
    const Vec2 g(spec.request.goal_x_mm, spec.request.goal_y_mm);
    const Vec2 gw = b1.pose.transform(g);
    res.goal = Pose(gw.x(), gw.y(), std::atan2(b1.pose.y - gw.y(), b1.pose.x - gw.x()));
    const Pose& r = w.trueRobot();
    res.error_mm = std::hypot(r.x - res.goal.x, r.y - res.goal.y);
    res.error_deg = wrapDeg(angleDiff(res.goal.theta, r.theta));
    within = res.error_mm <= 40.0 && res.error_deg <= 10.0 && res.approach_contacts == 0;
  } else if (req.kind == msg::PilotRequest::kPushTarget) {
    const double disp = std::hypot(b1.pose.x - b0.pose.x, b1.pose.y - b0.pose.y);
    const double want_rot = spec.request.push_rotation_rad;
    res.error_mm = std::fabs(disp - spec.request.push_distance_mm);
    res.error_deg = wrapDeg(angleDiff(b1.pose.theta, b0.pose.theta) - want_rot);
    const double d_req = spec.request.push_distance_mm;
    res.goal = b0.pose * Pose(0.0, 0.0, want_rot);
    if (d_req > 0.0) {
      const double a = b0.pose.theta + spec.request.push_angle_rad;
      res.goal = Pose(b0.pose.x + d_req * std::cos(a), b0.pose.y + d_req * std::sin(a), b0.pose.theta);
    }
    within = (d_req <= 0.0 || res.error_mm <= 0.15 * d_req) && res.error_deg <= 10.0;
    if (d_req <= 0.0) res.error_mm = std::nan("");   // a rotation-only push has no distance goal
  } else {
    res.goal = Pose(spec.request.world_x_mm, spec.request.world_y_mm, spec.request.world_theta_rad);
    res.error_mm = std::hypot(b1.pose.x - res.goal.x, b1.pose.y - res.goal.y);
    res.error_deg = wrapDeg(angleDiff(res.goal.theta, b1.pose.theta));
    within = res.error_mm <= 50.0 && res.error_deg <= 10.0;
  }
  if (spec.suite == Suite::kFaults) {
    // Recovered (met the base criterion) or failed cleanly with a reason.
    res.success = (res.pilot_success && within) || (!res.pilot_success && ev.reason != msg::PilotEvent::kNone);
    // The box taken away: the only clean failure is "target lost".
    if (spec.fault == "removed" && !res.pilot_success) res.success = ev.reason == msg::PilotEvent::kTargetLost;
    res.clean = res.success;
    if (!res.success) res.failure = res.pilot_success ? "SUCCESS_CLAIMED_WRONGLY" : "NO_REASON";
    if (!res.pilot_success) res.text = std::string(control::pilotReasonName(ev.reason)) + ": " + res.text;
    return res;
  }
  res.success = res.pilot_success && within;
  if (!res.pilot_success) res.failure = control::pilotReasonName(ev.reason);
  else if (!within) res.failure = (is_goto && res.approach_contacts > 0) ? "CONTACT" : "OUT_OF_TOLERANCE";
  return res;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  if (i + 1 >= v.size()) return v.back();
  return v[i] * (1.0 - f) + v[i + 1] * f;
}

SuiteResult runSuite(const SuiteOptions& o, const std::function<void(int, int)>& progress) {
  SuiteResult s;
  s.suite = o.suite;
  s.world = kPlanWorldName;
  s.trials = o.trials;
  std::vector<double> em, ed, ts, cy;
  for (int i = 0; i < o.trials; ++i) {
    const TrialSpec spec = makeTrial(o.suite, i, o.seed);
    TrialResult r = runTrial(spec, o.record_paths || i < 12);
    if (r.success) ++s.successes;
    if (r.hung) ++s.hung;
    // Faults: errors of the trials that ended in success (a clean failure
    // has no final pose to score).
    else if (o.suite != Suite::kFaults || r.pilot_success) {
      if (!std::isnan(r.error_mm)) em.push_back(r.error_mm);
      ed.push_back(r.error_deg);
      ts.push_back(r.time_s);
      cy.push_back(r.cycles);
    }
    s.contacts_during_approach += r.approach_contacts;
    if (!r.success) ++s.failures[r.failure.empty() ? "UNKNOWN" : r.failure];
    if (!o.record_paths && i >= 12) r.path.clear();
    s.results.push_back(std::move(r));
    if (progress) progress(i + 1, o.trials);
  }
  s.success_rate = o.trials > 0 ? static_cast<double>(s.successes) / o.trials : 0.0;
  s.err_mm_median = percentile(em, 0.5);
  s.err_mm_p95 = percentile(em, 0.95);
  s.err_deg_median = percentile(ed, 0.5);
  s.err_deg_p95 = percentile(ed, 0.95);
  s.time_median_s = percentile(ts, 0.5);
  s.time_p95_s = percentile(ts, 0.95);
  s.cycles_median = percentile(cy, 0.5);
  return s;
}

std::string resultsTable(const SuiteResult& r) {
  std::ostringstream o;
  char line[256];
  o << "world: " << r.world << "\n";
  std::snprintf(line, sizeof line, "%-8s %6s %8s %9s %9s %9s %9s %8s %8s %7s %8s %5s\n", "suite", "trials",
                "success", "err_mm50", "err_mm95", "err_deg50", "err_deg95", "time_s50", "time_s95", "cycles",
                "contacts", "hung");
  o << line;
  std::snprintf(line, sizeof line, "%-8s %6d %7.1f%% %9.1f %9.1f %9.2f %9.2f %8.1f %8.1f %7.0f %8d %5d\n",
                suiteName(r.suite), r.trials, 100.0 * r.success_rate, r.err_mm_median, r.err_mm_p95,
                r.err_deg_median, r.err_deg_p95, r.time_median_s, r.time_p95_s, r.cycles_median,
                r.contacts_during_approach, r.hung);
  o << line;
  if (!r.failures.empty()) {
    o << "failures:";
    for (const auto& f : r.failures) o << " " << f.first << "=" << f.second;
    o << "\n";
  }
  return o.str();
}

std::string resultsJson(const SuiteResult& r) {
  std::ostringstream o;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"suite\":\"%s\",\"trials\":%d,\"success_rate\":%.4f,\"error_mm\":{\"median\":%.2f,\"p95\":%.2f},"
                "\"error_deg\":{\"median\":%.3f,\"p95\":%.3f},\"contacts_during_approach\":%d,\"hung\":%d,"
                "\"failures\":{",
                suiteName(r.suite), r.trials, r.success_rate, r.err_mm_median, r.err_mm_p95, r.err_deg_median,
                r.err_deg_p95, r.contacts_during_approach, r.hung);
  o << buf;
  bool first = true;
  for (const auto& f : r.failures) {
    o << (first ? "" : ",") << "\"" << f.first << "\":" << f.second;
    first = false;
  }
  o << "},\"world\":\"" << (r.world.find("plan-level") == 0 ? "plan-level" : "mujoco") << "\"}";
  return o.str();
}

}  // namespace hakobu::eval
