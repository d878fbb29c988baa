// PushToPose (beyond the thesis): the decision of each cycle, choosing a
// pushing primitive from the pushing model.  The rest of the Pilot's
// machinery (modelling, strokes, the drift-corrected world) is in pilot.cpp.
#include "control/pilot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hakobu::control {

using pilot::PushPrimitive;
using pilot::PushResponse;
using pilot::Pose;
using pilot::Vec2;

namespace {

double clampd(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

// Offset classes of PushToPose: fractions of the usable half face.
constexpr double kOffsetFraction[5] = {-1.0, -0.55, 0.0, 0.55, 1.0};

}  // namespace

void Pilot::decidePushToPose(std::uint64_t now) {
  observeStroke();
  if (stuck_ >= 3) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kBoxStuck, "box does not move when pushed", 0.0, 0.0, now);
    return;
  }
  // The goal in the odometry frame, through the drift correction.
  const Pose goal = world_from_odom_.inverse() * Pose(req_.world_x_mm, req_.world_y_mm, req_.world_theta_rad);
  const Vec2 ep(goal.x - box_.pose.x, goal.y - box_.pose.y);
  const double eth = angleDiff(goal.theta, box_.pose.theta);
  if (ep.norm() <= tune_.pose_tolerance_mm && std::fabs(eth) <= tune_.pose_tolerance_rad) {
    if (!confirmed(now)) return;
    char text[48];
    std::snprintf(text, sizeof text, "box at pose: %.0f mm %.1f deg", ep.norm(), eth * 57.29578);
    finish(msg::PilotEvent::kSuccess, msg::PilotEvent::kNone, text, ep.norm(), eth, now);
    return;
  }
  if (strokes_ >= tune_.max_strokes) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kRetriesExhausted, "pushes exhausted", ep.norm(), eth, now);
    return;
  }
  // Choice over pushing primitives: the face, the offset of the line of
  // action and the travel whose predicted box motion (pushing model scaled
  // by what earlier pushes of that kind did) leaves the smallest pose
  // error, looking one push ahead (a turn that shifts the box, then a push
  // that takes the shift back); changing face costs a walk around the box.
  constexpr double kMm = 50.0, kRad = 0.1745;
  const double c = std::cos(box_.pose.theta), sn = std::sin(box_.pose.theta);
  auto cost = [&](const Vec2& e, double et) {
    return (e.x() * e.x() + e.y() * e.y()) / (kMm * kMm) + et * et / (kRad * kRad);
  };
  struct Option {
    PushPrimitive prim;
    int face, off;
    Vec2 a;          // world motion per mm
    double dth;      // rad per mm
  };
  Option opts[4 * 5];
  int n_opts = 0;
  for (int face = 0; face < 4; ++face) {
    const double usable = std::max(0.0, pilot::faceHalfLength(box_, face) - 10.0);
    for (int k = 0; k < 5; ++k) {
      if (k != 2 && usable < 1.0) continue;
      Option& o = opts[n_opts];
      o.prim.face = face;
      o.prim.offset_mm = kOffsetFraction[k] * usable;
      const PushResponse resp = adapt_[face][k].apply(pilot::predictPush(box_, o.prim, fp_));
      o.face = face;
      o.off = k;
      o.a = Vec2(c * resp.dx - sn * resp.dy, sn * resp.dx + c * resp.dy);
      o.dth = resp.dtheta;
      if (o.a.squaredNorm() / (kMm * kMm) + o.dth * o.dth / (kRad * kRad) > 1e-12) ++n_opts;
    }
  }
  // The best travel for a linear response minimises the weighted squared
  // error in closed form; 0 when the push cannot help.
  auto travelFor = [&](const Option& o, const Vec2& e, double et) {
    const double den = o.a.squaredNorm() / (kMm * kMm) + o.dth * o.dth / (kRad * kRad);
    const double num = e.dot(o.a) / (kMm * kMm) + et * o.dth / (kRad * kRad);
    const double t = clampd(num / den, 0.0, 150.0);
    return t < 5.0 ? 0.0 : t;
  };
  const double cost_now = cost(ep, eth);
  double best = 1e30, best_raw = 1e30, best_travel = 0.0;
  PushPrimitive best_prim;
  int best_face = -1, best_off = -1;
  for (int i = 0; i < n_opts; ++i) {
    const Option& o = opts[i];
    const double t = travelFor(o, ep, eth);
    if (t <= 0.0) continue;
    const Vec2 e1 = ep - t * o.a;
    const double et1 = eth - t * o.dth;
    const double raw = cost(e1, et1);
    double ahead = raw;
    for (int j = 0; j < n_opts; ++j) {
      const double t2 = travelFor(opts[j], e1, et1);
      if (t2 > 0.0) ahead = std::min(ahead, cost(e1 - t2 * opts[j].a, et1 - t2 * opts[j].dth) + 0.1);
    }
    double penalty = 0.0;
    if (o.face != pose_prim_face_) penalty = 0.3;
    else if (o.off != pose_prim_off_) penalty = 0.05;
    // Mostly the cost after two pushes, partly after this one.
    const double score = 0.7 * ahead + 0.3 * raw + penalty;
    if (score < best) {
      best = score;
      best_raw = std::min(raw, ahead);
      best_prim = o.prim;
      best_face = o.face;
      best_off = o.off;
      best_travel = t;
    }
  }
  if (best_face < 0 || best_raw > 0.97 * cost_now) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kUnreachable, "no push improves the pose", ep.norm(), eth,
           now);
    return;
  }
  if (best_face != pose_prim_face_ || best_off != pose_prim_off_) pushing_ = false;   // new start pose
  pose_prim_face_ = best_face;
  pose_prim_off_ = best_off;
  const Vec2 start = pilot::pushStart(box_, best_prim, fp_, tune_.standoff_mm);
  strokeOrApproach(start, pilot::faceAngle(best_face), best_prim, best_travel, now);
}

}  // namespace hakobu::control
