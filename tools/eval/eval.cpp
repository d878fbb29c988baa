#include "tools/eval/eval.h"

#include "tools/eval/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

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
// The MuJoCo world draws the box from the issue's ranges (length 150-350,
// width 80-200 but not above the length, height 50-120) and its own camera,
// odometry and lighting noise; the plan world keeps its own ranges.
void randomWorld(Rng& r, WorldKind kind, WorldConfig* w, SimParams* sp) {
  if (kind == WorldKind::kSim) {
    w->box.size_y_mm = r.uni(150.0, 350.0);
    w->box.size_x_mm = std::min(w->box.size_y_mm, r.uni(80.0, 200.0));
  } else {
    // Length (left-right, the length-wise lines) along the box's y, depth along x.
    w->box.size_y_mm = r.uni(200.0, 450.0);
    w->box.size_x_mm = std::min(w->box.size_y_mm, r.uni(120.0, 260.0));
  }
  w->box.pose = Pose(r.uni(-200.0, 200.0), r.uni(-200.0, 200.0), r.uni(-kPi, kPi));
  w->box_height_mm = kind == WorldKind::kSim ? r.uni(50.0, 120.0) : 100.0;
  w->odo_scale_error = r.gauss(0.05);
  w->odo_turn_error = r.gauss(0.05);
  w->odo_drift_rad_per_mm = r.gauss(0.0001);
  w->obs_size_bias_mm = r.gauss(5.0);
  w->push_c_scale = r.uni(0.75, 1.3);
  w->push_rot_bias_rad_per_mm = r.gauss(0.00008);
  w->push_slip = r.uni(0.0, 0.1);
  w->seed = r.g();
  sp->box_height_mm = w->box_height_mm;
  if (kind == WorldKind::kSim) {
    // Card boxes of 0.2-0.6 kg on carpet; the camera's noise around the
    // levels measured on the real frames (scenario defaults 2.5 / 2.0 / 0.35);
    // the walk's error around the walkcal residuals (noise scale 1).
    sp->box_mass_kg = r.uni(0.2, 0.6);
    sp->box_friction = r.uni(0.35, 0.65);
    sp->camera_noise_y = r.uni(1.5, 3.5);
    sp->camera_noise_c = r.uni(1.0, 3.0);
    sp->vignetting = r.uni(0.2, 0.45);
    sp->odometry_noise_scale = r.uni(0.7, 1.3);
    sp->sun = r.uni(0.5, 0.8);
    sp->ambient = r.uni(0.28, 0.42);
    sp->seed = r.g() >> 1;
  }
}

// A robot pose around the box: random bearing, lo..hi mm from the outline,
// roughly facing the box.
Pose randomStart(Rng& r, const Box& box, double lo, double hi) {
  const double b = r.uni(-kPi, kPi);
  const Vec2 p = control::pilot::safeCirclePoint(box, b, r.uni(lo, hi));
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

TrialSpec makeTrial(Suite suite, int index, std::uint64_t seed, WorldKind kind) {
  Rng r(seed * 1000003ull + static_cast<std::uint64_t>(index) * 7919ull + static_cast<std::uint64_t>(suite) * 104729ull);
  TrialSpec t;
  t.suite = suite;
  t.index = index;
  t.suite_seed = seed;
  t.kind = kind;
  randomWorld(r, kind, &t.world, &t.sim);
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
  // The simulator's camera sees the box's tape reliably out to about 1.2 m.
  t.world.robot = kind == WorldKind::kSim ? randomStart(r, box, 300.0, 900.0) : randomStart(r, box, 350.0, 1000.0);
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
  // The simulator costs real time per simulated second: a tighter limit.
  t.request.time_limit_s = kind == WorldKind::kSim ? 180.0f : 600.0f;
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
  // The Pilot's belief of the box in the world (its odometry frame starts as the world's).
  const auto believedBox = [&pilot] { return pilot.worldFromOdom() * pilot.box().pose; };
  BeliefAttribution attribution;
  for (int i = 0; i < steps && !ended; ++i) {
    now += static_cast<std::uint64_t>(kDt * 1e6);
    w.allowFaults(pilot.phase() == Pilot::Phase::kApproach);
    w.step(now, kDt);
    // Push progress counts from where the box stood when pushing began.
    if (!push_began && pilot.phase() == Pilot::Phase::kPush) {
      push_began = true;
      if (req.kind == msg::PilotRequest::kPushTarget) res.box_start = w.trueBox();
    }
    attribution.step(push_began && pilot.haveBox(), pilot.cycles(), w.touching(), believedBox(), w.trueBox().pose);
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
  attribution.finish(believedBox(), w.trueBox().pose, &res);
  if (record_path) res.path.push_back({w.time_s(), w.trueRobot(), w.trueBox().pose, 0});
  TrialOutcome out;
  out.ended = ended;
  out.event = ev;
  out.box_start = res.box_start;
  out.box_end = w.trueBox();
  out.robot_end = w.trueRobot();
  out.approach_contacts = res.approach_contacts;
  judge(spec, out, &res);
  return res;
}

void judge(const TrialSpec& spec, const TrialOutcome& out, TrialResult* rp) {
  TrialResult& res = *rp;
  res.index = spec.index;
  res.fault = spec.fault;
  res.box_start = out.box_start;
  res.box_end = out.box_end;
  res.approach_contacts = out.approach_contacts;
  const msg::PilotRequest& req = spec.request;
  const bool is_goto = req.kind == msg::PilotRequest::kGotoTarget;
  if (!out.ended) {
    res.hung = true;
    res.success = false;
    res.failure = "HUNG";
    return;
  }
  const msg::PilotEvent& ev = out.event;
  res.cycles = static_cast<int>(ev.cycles);
  res.text = std::string(ev.text, strnlen(ev.text, sizeof ev.text));
  res.pilot_success = ev.result == msg::PilotEvent::kSuccess;
  const Box& b0 = res.box_start;
  const Box& b1 = res.box_end;
  bool within = false;
  if (is_goto) {
    const Vec2 g(spec.request.goal_x_mm, spec.request.goal_y_mm);
    const Vec2 gw = b1.pose.transform(g);
    res.goal = Pose(gw.x(), gw.y(), std::atan2(b1.pose.y - gw.y(), b1.pose.x - gw.x()));
    const Pose& r = out.robot_end;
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
  res.within = within;
  res.claim_wrong = res.pilot_success != within;
  if (spec.suite == Suite::kFaults) {
    // Recovered (met the base criterion) or failed cleanly with a reason.
    res.success = (res.pilot_success && within) || (!res.pilot_success && ev.reason != msg::PilotEvent::kNone);
    // The box taken away: the only clean failure is "target lost".
    if (spec.fault == "removed" && !res.pilot_success) res.success = ev.reason == msg::PilotEvent::kTargetLost;
    if (spec.fault == "removed") res.claim_wrong = res.pilot_success;
    else if (!res.pilot_success) res.claim_wrong = false;   // a clean failure under a fault is not a wrong claim
    res.clean = res.success;
    if (!res.success) {
      if (!res.pilot_success && ev.reason != msg::PilotEvent::kNone) res.failure = std::string("WRONG_REASON_") + control::pilotReasonName(ev.reason);
      else res.failure = res.pilot_success ? "SUCCESS_CLAIMED_WRONGLY" : "NO_REASON";
    }
    if (!res.pilot_success) res.text = std::string(control::pilotReasonName(ev.reason)) + ": " + res.text;
    return;
  }
  res.success = res.pilot_success && within;
  if (!res.pilot_success) res.failure = control::pilotReasonName(ev.reason);
  else if (!within) res.failure = (is_goto && res.approach_contacts > 0) ? "CONTACT" : "OUT_OF_TOLERANCE";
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

namespace {

// Text fields: '%' escapes of whitespace and '%'.
void putText(std::ostringstream& o, const std::string& t) {
  o << ' ';
  if (t.empty()) o << "%-";
  for (char c : t) {
    if (c == '%' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\0') {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", static_cast<unsigned char>(c));
      o << b;
    } else {
      o << c;
    }
  }
}

bool getText(std::istringstream& in, std::string* t) {
  std::string w;
  if (!(in >> w)) return false;
  t->clear();
  if (w == "%-") return true;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == '%' && i + 2 < w.size()) {
      *t += static_cast<char>(std::strtol(w.substr(i + 1, 2).c_str(), nullptr, 16));
      i += 2;
    } else {
      *t += w[i];
    }
  }
  return true;
}

void putPose(std::ostringstream& o, const Pose& p) { o << ' ' << p.x << ' ' << p.y << ' ' << p.theta; }
bool getPose(std::istringstream& in, Pose* p) { return static_cast<bool>(in >> p->x >> p->y >> p->theta); }
void putBox(std::ostringstream& o, const Box& b) {
  putPose(o, b.pose);
  o << ' ' << b.size_x_mm << ' ' << b.size_y_mm;
}
bool getBox(std::istringstream& in, Box* b) { return getPose(in, &b->pose) && (in >> b->size_x_mm >> b->size_y_mm); }

}  // namespace

void BeliefAttribution::start(const Pose& believed, const Pose& truth) {
  *this = BeliefAttribution();
  started_ = true;
  believed0_ = believed;
  truth0_ = truth;
}

void BeliefAttribution::decision(bool touched_since, const Pose& believed, const Pose& truth) {
  if (!started_) return;
  const double mm = std::hypot(believed.x - believed0_.x, believed.y - believed0_.y) -
                    std::hypot(truth.x - truth0_.x, truth.y - truth0_.y);
  const double rad = control::normalizeAngle(angleDiff(believed.theta, believed0_.theta) - angleDiff(truth.theta, truth0_.theta));
  double d_rad = control::normalizeAngle(rad - last_rad_);
  // A model flipped end for end is a half turn of the same box.
  if (d_rad > 0.5 * kPi) d_rad -= kPi;
  if (d_rad < -0.5 * kPi) d_rad += kPi;
  if (touched_since) {
    ++strokes_;
    stroke_mm_ += mm - last_mm_;
    stroke_rad_ += d_rad;
  } else {
    stand_mm_ += mm - last_mm_;
    stand_rad_ += d_rad;
  }
  last_mm_ = mm;
  last_rad_ = rad;
}

void BeliefAttribution::step(bool pushing, int cycles, bool touching, const Pose& believed, const Pose& truth) {
  if (!started_) {
    if (!pushing) return;
    start(believed, truth);
    cycles_ = cycles;
  }
  touched_since_ = touched_since_ || touching;
  if (cycles == cycles_) return;
  cycles_ = cycles;
  decision(touched_since_, believed, truth);
  touched_since_ = false;
}

void BeliefAttribution::finish(const Pose& believed, const Pose& truth, TrialResult* r) {
  if (!started_) return;
  decision(touched_since_, believed, truth);
  touched_since_ = false;
  r->strokes = strokes_;
  r->stroke_err_mm = stroke_mm_;
  r->stroke_err_deg = stroke_rad_ * kDeg;
  r->stand_err_mm = stand_mm_;
  r->stand_err_deg = stand_rad_ * kDeg;
}

std::string serializeResult(const TrialResult& r) {
  std::ostringstream o;
  o.precision(17);
  o << "R " << r.index << ' ' << r.success << ' ' << r.clean << ' ' << r.hung << ' ' << r.pilot_success << ' '
    << r.within << ' ' << r.claim_wrong;
  putText(o, r.failure);
  putText(o, r.text);
  putText(o, r.fault);
  o << ' ' << (std::isnan(r.error_mm) ? -1.0 : r.error_mm) << ' ' << r.error_deg << ' ' << r.time_s << ' '
    << r.wall_s << ' ' << r.cpu_s << ' ' << r.cycles << ' ' << r.approach_contacts << ' ' << r.odo_err_mm << ' ' << r.odo_err_deg << ' ' << r.belief_err_mm << ' ' << r.belief_err_deg << ' ' << r.strokes << ' ' << r.stroke_err_mm << ' ' << r.stroke_err_deg << ' ' << r.stand_err_mm << ' ' << r.stand_err_deg;
  putPose(o, r.goal);
  putBox(o, r.box_start);
  putBox(o, r.box_end);
  o << ' ' << r.path.size();
  for (const Sample& s : r.path) {
    o << ' ' << s.t_s;
    putPose(o, s.robot);
    putPose(o, s.box);
    o << ' ' << static_cast<int>(s.phase);
  }
  o << ' ' << r.believed_path.size();
  for (const Pose& p : r.believed_path) putPose(o, p);
  return o.str();
}

bool parseResult(const std::string& line, TrialResult* r) {
  std::istringstream in(line);
  std::string tag;
  *r = TrialResult();
  if (!(in >> tag) || tag != "R") return false;
  if (!(in >> r->index >> r->success >> r->clean >> r->hung >> r->pilot_success >> r->within >> r->claim_wrong))
    return false;
  if (!getText(in, &r->failure) || !getText(in, &r->text) || !getText(in, &r->fault)) return false;
  if (!(in >> r->error_mm >> r->error_deg >> r->time_s >> r->wall_s >> r->cpu_s >> r->cycles >> r->approach_contacts >> r->odo_err_mm >> r->odo_err_deg >> r->belief_err_mm >> r->belief_err_deg >> r->strokes >> r->stroke_err_mm >> r->stroke_err_deg >> r->stand_err_mm >> r->stand_err_deg)) return false;
  if (r->error_mm < 0) r->error_mm = std::nan("");
  if (!getPose(in, &r->goal) || !getBox(in, &r->box_start) || !getBox(in, &r->box_end)) return false;
  std::size_t n = 0;
  if (!(in >> n) || n > 100000) return false;
  for (std::size_t i = 0; i < n; ++i) {
    Sample s{};
    int ph = 0;
    if (!(in >> s.t_s) || !getPose(in, &s.robot) || !getPose(in, &s.box) || !(in >> ph)) return false;
    s.phase = static_cast<std::uint8_t>(ph);
    r->path.push_back(s);
  }
  if (!(in >> n) || n > 1000000) return false;
  for (std::size_t i = 0; i < n; ++i) {
    Pose p;
    if (!getPose(in, &p)) return false;
    r->believed_path.push_back(p);
  }
  return true;
}

namespace {

double processCpuS() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TrialResult runOne(const SuiteOptions& o, int i) {
  const TrialSpec spec = makeTrial(o.suite, i, o.seed, o.kind);
  const bool rec = o.record_paths || i - o.first < 12;
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = processCpuS();
  TrialResult r = o.runner ? o.runner(spec, rec) : runTrial(spec, rec);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  r.cpu_s = processCpuS() - c0;
  if (!rec) r.path.clear();
  return r;
}

// Worker processes: every trial runs in a child process of its own (at most
// jobs at once), which writes its result as one line to a pipe.  A trial's
// world lives and dies in its process (no simulator or GL state shared
// between trials), and a trial that crashes is counted as CRASHED rather
// than taking the suite down.
bool runParallel(const SuiteOptions& o, std::vector<TrialResult>* out, const std::function<void(int, int)>& progress,
                 std::string* error) {
  const int jobs = std::max(1, std::min(o.jobs, o.trials));
  struct Child {
    pid_t pid;
    int fd;
    int index;
    std::string acc;
  };
  std::vector<Child> running;
  int next = o.first, got = 0;
  const int end = o.first + o.trials;
  std::fflush(stdout);
  std::fflush(stderr);
  while (next < end || !running.empty()) {
    while (next < end && static_cast<int>(running.size()) < jobs) {
      int p[2];
      if (::pipe(p) != 0) {
        *error = std::string("pipe: ") + std::strerror(errno);
        return false;
      }
      const pid_t pid = ::fork();
      if (pid < 0) {
        *error = std::string("fork: ") + std::strerror(errno);
        return false;
      }
      if (pid == 0) {
        ::close(p[0]);
        for (const Child& c : running) ::close(c.fd);
        const std::string line = serializeResult(runOne(o, next)) + "\n";
        std::size_t done = 0;
        while (done < line.size()) {
          const ssize_t w = ::write(p[1], line.data() + done, line.size() - done);
          if (w < 0 && errno == EINTR) continue;
          if (w <= 0) ::_exit(3);
          done += static_cast<std::size_t>(w);
        }
        ::close(p[1]);
        ::_exit(0);
      }
      ::close(p[1]);
      running.push_back({pid, p[0], next, std::string()});
      ++next;
    }
    std::vector<pollfd> pf;
    for (const Child& c : running) pf.push_back({c.fd, POLLIN, 0});
    if (::poll(pf.data(), pf.size(), -1) < 0) {
      if (errno == EINTR) continue;
      *error = std::string("poll: ") + std::strerror(errno);
      return false;
    }
    for (std::size_t k = 0; k < pf.size(); ++k) {
      if (!(pf[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto it = std::find_if(running.begin(), running.end(), [&](const Child& c) { return c.fd == pf[k].fd; });
      char buf[65536];
      const ssize_t n = ::read(it->fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        it->acc.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      // End of the child's output: its result, or a crash.
      ::close(it->fd);
      int st = 0;
      ::waitpid(it->pid, &st, 0);
      TrialResult r;
      const std::size_t nl = it->acc.find('\n');
      if (nl == std::string::npos || !parseResult(it->acc.substr(0, nl), &r) || !WIFEXITED(st) ||
          WEXITSTATUS(st) != 0) {
        r = TrialResult();
        r.index = it->index;
        r.hung = false;
        r.success = false;
        char why[96];
        r.failure = "CRASHED";
        std::snprintf(why, sizeof why, "trial process ended by %s %d", WIFSIGNALED(st) ? "signal" : "exit status",
                      WIFSIGNALED(st) ? WTERMSIG(st) : WEXITSTATUS(st));
        r.text = why;
        r.error_mm = std::nan("");
      }
      out->push_back(std::move(r));
      running.erase(it);
      ++got;
      if (progress) progress(got, o.trials);
    }
  }
  std::sort(out->begin(), out->end(), [](const TrialResult& a, const TrialResult& b) { return a.index < b.index; });
  return true;
}

}  // namespace

SuiteResult runSuite(const SuiteOptions& o, const std::function<void(int, int)>& progress) {
  SuiteResult s;
  s.suite = o.suite;
  s.world = o.world_name.empty() ? kPlanWorldName : o.world_name;
  s.trials = o.trials;
  s.jobs = std::max(1, o.jobs);
  const auto w0 = std::chrono::steady_clock::now();
  std::vector<TrialResult> all;
  // Simulator trials always run in processes of their own (a crash is one
  // failed trial); plan-world trials in this process unless jobs > 1.
  if ((o.jobs > 1 || o.runner) && o.trials > 1) {
    std::string error;
    if (!runParallel(o, &all, progress, &error)) throw std::runtime_error("hakobu eval: " + error);
  } else {
    for (int i = o.first; i < o.first + o.trials; ++i) {
      all.push_back(runOne(o, i));
      if (progress) progress(i - o.first + 1, o.trials);
    }
  }
  s.wall_total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::vector<double> em, ed, ts, cy, ws, cs, om, od, bm, bd;
  int pushed = 0;                 // trials whose push began (the belief attribution)
  double sq[4] = {0, 0, 0, 0};    // its squared sums: stroke mm, deg; standing mm, deg
  for (TrialResult& r : all) {
    if (r.success) ++s.successes;
    if (r.hung) ++s.hung;
    else if (r.failure == "CRASHED") {
      // no final pose to score
    }
    // Faults: errors of the trials that ended in success (a clean failure
    // has no final pose to score).
    else if (o.suite != Suite::kFaults || r.pilot_success) {
      if (!std::isnan(r.error_mm)) em.push_back(r.error_mm);
      ed.push_back(r.error_deg);
      ts.push_back(r.time_s);
      cy.push_back(r.cycles);
    }
    ws.push_back(r.wall_s);
    cs.push_back(r.cpu_s);
    if (r.odo_err_mm >= 0) {
      om.push_back(r.odo_err_mm);
      od.push_back(r.odo_err_deg);
    }
    if (r.belief_err_mm >= 0) {
      bm.push_back(r.belief_err_mm);
      bd.push_back(r.belief_err_deg);
    }
    if (r.strokes >= 0) {
      ++pushed;
      sq[0] += r.stroke_err_mm * r.stroke_err_mm;
      sq[1] += r.stroke_err_deg * r.stroke_err_deg;
      sq[2] += r.stand_err_mm * r.stand_err_mm;
      sq[3] += r.stand_err_deg * r.stand_err_deg;
    }
    s.cpu_total_s += r.cpu_s;
    if (!r.hung && r.claim_wrong) {
      ++s.claims_wrong;
      if (r.pilot_success) ++s.claimed_success_wrongly;
    }
    s.contacts_during_approach += r.approach_contacts;
    if (!r.success) ++s.failures[r.failure.empty() ? "UNKNOWN" : r.failure];
    s.results.push_back(std::move(r));
  }
  s.success_rate = o.trials > 0 ? static_cast<double>(s.successes) / o.trials : 0.0;
  s.err_mm_median = percentile(em, 0.5);
  s.err_mm_p95 = percentile(em, 0.95);
  s.err_deg_median = percentile(ed, 0.5);
  s.err_deg_p95 = percentile(ed, 0.95);
  s.time_median_s = percentile(ts, 0.5);
  s.time_p95_s = percentile(ts, 0.95);
  s.cycles_median = percentile(cy, 0.5);
  s.wall_median_s = percentile(ws, 0.5);
  s.cpu_median_s = percentile(cs, 0.5);
  if (!om.empty()) {
    s.odo_err_mm_median = percentile(om, 0.5);
    s.odo_err_deg_median = percentile(od, 0.5);
  }
  if (pushed > 0) {
    s.stroke_err_mm_rms = std::sqrt(sq[0] / pushed);
    s.stroke_err_deg_rms = std::sqrt(sq[1] / pushed);
    s.stand_err_mm_rms = std::sqrt(sq[2] / pushed);
    s.stand_err_deg_rms = std::sqrt(sq[3] / pushed);
  }
  if (!bm.empty()) {
    s.belief_err_mm_median = percentile(bm, 0.5);
    s.belief_err_deg_median = percentile(bd, 0.5);
    s.belief_err_mm_p90 = percentile(bm, 0.9);
    s.belief_err_deg_p90 = percentile(bd, 0.9);
  }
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
  {
    const Interval ci = wilsonInterval(r.successes, r.trials);
    std::snprintf(line, sizeof line, "success %d of %d: 95 %% interval %.1f-%.1f %%\n", r.successes, r.trials,
                  100.0 * ci.lo, 100.0 * ci.hi);
    o << line;
  }
  if (!r.failures.empty()) {
    o << "failures:";
    for (const auto& f : r.failures) o << " " << f.first << "=" << f.second;
    o << "\n";
  }
  std::snprintf(line, sizeof line,
                "Pilot's claim vs truth: %d of %d ended trials disagree (%d claimed success the truth does not"
                " show)\n",
                r.claims_wrong, r.trials - r.hung, r.claimed_success_wrongly);
  o << line;
  if (r.odo_err_mm_median >= 0) {
    std::snprintf(line, sizeof line, "odometry vs truth at the end: %.0f mm, %.1f deg (medians)\n", r.odo_err_mm_median,
                  r.odo_err_deg_median);
    o << line;
  }
  if (r.belief_err_mm_median >= 0) {
    std::snprintf(line, sizeof line,
                  "Pilot's box belief vs truth at the end: %.0f mm, %.1f deg (medians); %.0f mm, %.1f deg (90th percentiles)\n",
                  r.belief_err_mm_median, r.belief_err_deg_median, r.belief_err_mm_p90, r.belief_err_deg_p90);
    o << line;
  }
  if (r.stroke_err_mm_rms >= 0) {
    std::snprintf(line, sizeof line,
                  "the believed push's error (RMS over trials): %.0f mm, %.1f deg added by strokes; %.0f mm, %.1f deg by updates while the box stood\n",
                  r.stroke_err_mm_rms, r.stroke_err_deg_rms, r.stand_err_mm_rms, r.stand_err_deg_rms);
    o << line;
  }
  std::snprintf(line, sizeof line,
                "time per trial: %.2f s CPU, %.2f s wall (medians); %.1f s CPU in all trials, %.1f s wall for the"
                " suite with %d job%s\n",
                r.cpu_median_s, r.wall_median_s, r.cpu_total_s, r.wall_total_s, r.jobs, r.jobs == 1 ? "" : "s");
  o << line;
  return o.str();
}

std::string resultsJson(const SuiteResult& r) {
  std::ostringstream o;
  const Interval ci = wilsonInterval(r.successes, r.trials);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"suite\":\"%s\",\"trials\":%d,\"success_rate\":%.4f,\"error_mm\":{\"median\":%.2f,\"p95\":%.2f},"
                "\"error_deg\":{\"median\":%.3f,\"p95\":%.3f},\"contacts_during_approach\":%d,\"hung\":%d,"
                "\"success_ci95\":[%.4f,%.4f],\"failures\":{",
                suiteName(r.suite), r.trials, r.success_rate, r.err_mm_median, r.err_mm_p95, r.err_deg_median,
                r.err_deg_p95, r.contacts_during_approach, r.hung, ci.lo, ci.hi);
  o << buf;
  bool first = true;
  for (const auto& f : r.failures) {
    o << (first ? "" : ",") << "\"" << f.first << "\":" << f.second;
    first = false;
  }
  o << "}}";
  return o.str();
}

}  // namespace hakobu::eval
