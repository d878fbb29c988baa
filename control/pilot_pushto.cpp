// PushToPose (beyond the thesis): the decision of each cycle, choosing a
// pushing primitive from the pushing model, and its strokes.  The rest of
// the Pilot's machinery (modelling, the drift-corrected world, how a stroke
// is observed) is in pilot.cpp.
//
// The goal is in the world frame, which the Pilot knows only through the
// box: while the box stands still it is the landmark that corrects the
// odometry, and while a stroke moves it the robot's own walk carries the
// box's world pose from the model before the stroke to the one after.  Each
// stroke therefore adds the walk's error over it and the two models' errors
// to the belief, so PushToPose
//   - plans pushes from the pushing model for their whole travel (which
//     face, which offset: translate or rotate) and changes face only when
//     that pays for the walk round the box;
//   - models before and after every stroke from the push start, at the
//     modelling range (complete, settled models, the box fully in view);
//   - places the robot on the line of action with a walk of its own (the
//     box corrects that walk's error) so the stroke itself is a straight
//     walk to the face, through it, and back along the same line to where
//     it began: the walk's error is a gain on the commanded speed, and the
//     way back takes most of it out again (the head never scans with the
//     chest at the box: it kicked the box in MuJoCo push trial 19).
#include "control/pilot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hakobu::control {

using pilot::LineOfAction;
using pilot::PushPrimitive;
using pilot::PushResponse;
using pilot::Pose;
using pilot::Vec2;

namespace {

double clampd(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

// Offset classes of PushToPose: fractions of the usable half face.
constexpr double kOffsetFraction[5] = {-1.0, -0.55, 0.0, 0.55, 1.0};

// The request's criterion the claim band is set inside of (issue #8: 50 mm,
// 10 deg).
constexpr double kPoseCriterionMm = 50.0;
constexpr double kPoseCriterionRad = 0.1745;
// Planning: the pose error's cost is in units of the criterion.  A push
// is planned for its whole travel (strokes then take it in pieces of at
// most the request's max_walk_mm), up to this much (mm).
constexpr double kMm = kPoseCriterionMm, kRad = kPoseCriterionRad;
constexpr double kPlanTravelMaxMm = 600.0;
// The responses are linear in the travel, which holds while the box turns
// little: a push is planned to turn it at most this much (rad).  (MuJoCo
// pushto trial 19, seed 1: a plan of two pushes 490 mm each way, one turning
// the box +85 deg and the other back, began with the first; the box ended
// 83 deg off.)
constexpr double kPlanTurnMaxRad = 0.5;
// What a change of face costs in those units: the walk round the box (about
// 20 s to the next face in MuJoCo), and with it the time limit's margin.
constexpr double kAdjacentFaceCost = 0.5;
constexpr double kOppositeFaceCost = 0.8;
constexpr double kOffsetChangeCost = 0.05;
// Every stroke adds the walk's and two models' errors to the belief (about
// 1-1.5 deg and 5-10 mm in MuJoCo) and costs a cycle: a plan pays this per
// push, and a push shorter than kMinTravelMm is not planned.
constexpr double kPushCost = 0.15;
constexpr double kMinTravelMm = 20.0;
// The belief's error added by one stroke (1 sigma): a fixed part and a part
// in proportion to the pusher's travel (mm, mm/mm, rad).
constexpr double kStrokeSigmaMm = 6.0;
constexpr double kStrokeSigmaPerMm = 0.04;
constexpr double kStrokeSigmaRad = 0.02;
// Before the first stroke, a complete model re-anchors the world on the box
// while the path walked since the request began is shorter than this (mm).
constexpr double kReanchorPathMm = 450.0;

double faceChangeCost(int from, int to) {
  if (from < 0 || from == to) return 0.0;
  return ((from - to + 4) % 4 == 2) ? kOppositeFaceCost : kAdjacentFaceCost;
}

}  // namespace

PoseClaimBand poseClaimBand(double var_mm2, double var_rad2) {
  // Two standard deviations of the belief and a margin inside the
  // criterion (50 mm, 10 deg), within bounds: a belief that has been
  // through few strokes may claim further out; one through many must be
  // nearer the goal.
  PoseClaimBand b;
  b.mm = clampd(kPoseCriterionMm - 2.0 * std::sqrt(std::max(0.0, var_mm2)) - 8.0, 25.0, 35.0);
  b.rad = clampd(kPoseCriterionRad - 2.0 * std::sqrt(std::max(0.0, var_rad2)) - 0.02, 0.06, 0.105);
  return b;
}


void Pilot::decidePushToPose(std::uint64_t now) {
  if (pose_request_us_ != start_us_) {   // this request's first decision
    pose_request_us_ = start_us_;
    pose_aligns_ = 0;
    pose_var_mm2_ = pose_var_rad2_ = 0.0;
    pose_anchor_complete_ = model_.missing == 0;
    pose_start_path_mm_ = odom_.distance_mm;
  } else if (!pose_anchor_complete_ && model_.missing == 0 && strokes_ == 0 && !stroke_.valid) {
    // The world anchor (the box's pose at the first decision) came from a
    // model still missing points: a cut end of the far box puts its centre
    // 20-60 mm off along it (MuJoCo pushto trial 14, seed 1: 26 mm, and the
    // goal with it).  The first complete model replaces it while the robot
    // has walked too little for its odometry to be worse than that.
    pose_anchor_complete_ = true;
    if (odom_.distance_mm - pose_start_path_mm_ < kReanchorPathMm && !landmarkFixUsable(now)) {
      box_world_ = box_.pose;
      world_from_odom_ = Pose();
    }
  }
  if (stroke_.valid) {
    // What the stroke added to the belief's uncertainty (MuJoCo, seed 1,
    // traces of out-and-back strokes: 1-1.5 deg and 5-10 mm each).
    const double travel = std::max(0.0, stroke_.forward_mm - stroke_.gap_mm);
    pose_var_mm2_ += kStrokeSigmaMm * kStrokeSigmaMm + (kStrokeSigmaPerMm * travel) * (kStrokeSigmaPerMm * travel);
    pose_var_rad2_ += kStrokeSigmaRad * kStrokeSigmaRad;
  }
  if (landmarkFixUsable(now)) {
    // The landmarks bound the belief: the fix's uncertainty and the model's.
    pose_var_mm2_ = fix_.sigma_mm * fix_.sigma_mm + kStrokeSigmaMm * kStrokeSigmaMm;
    pose_var_rad2_ = fix_.sigma_rad * fix_.sigma_rad + kStrokeSigmaRad * kStrokeSigmaRad;
  }
  observeStroke();
  if (stuck_ >= 3) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kBoxStuck, "box does not move when pushed", 0.0, 0.0, now);
    return;
  }
  // The goal in the odometry frame, through the drift correction.
  const Pose goal = world_from_odom_.inverse() * Pose(req_.world_x_mm, req_.world_y_mm, req_.world_theta_rad);
  const Vec2 ep(goal.x - box_.pose.x, goal.y - box_.pose.y);
  const double eth = angleDiff(goal.theta, box_.pose.theta);
  const PoseClaimBand band = poseClaimBand(pose_var_mm2_, pose_var_rad2_);
  if (ep.norm() <= band.mm && std::fabs(eth) <= band.rad) {
    if (!confirmed(now)) return;
    char text[48];
    std::snprintf(text, sizeof text, "box at pose: %.0f mm %.1f deg (+-%.0f, %.1f)", ep.norm(), eth * 57.29578,
                  std::sqrt(pose_var_mm2_), std::sqrt(pose_var_rad2_) * 57.29578);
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
  const double c = std::cos(box_.pose.theta), sn = std::sin(box_.pose.theta);
  auto cost = [&](const Vec2& e, double et) {
    return (e.x() * e.x() + e.y() * e.y()) / (kMm * kMm) + et * et / (kRad * kRad);
  };
  struct Option {
    PushPrimitive prim;
    int face, off;
    Vec2 a;          // world motion per mm
    double dth;      // rad per mm
    double max_travel;   // planned at most (mm)
  };
  Option opts[4 * 5];
  int n_opts = 0;
  for (int face = 0; face < 4; ++face) {
    const double usable = std::max(0.0, pilot::faceHalfLength(box_, face) - 10.0);
    for (int m = 0; m < 5; ++m) {
      // The centre first: among pushes predicted alike, the least off-centre wins.
      static constexpr int kCentreOut[5] = {2, 1, 3, 0, 4};
      const int k = kCentreOut[m];
      if (k != 2 && usable < 1.0) continue;
      Option& o = opts[n_opts];
      o.prim.face = face;
      o.prim.offset_mm = kOffsetFraction[k] * usable;
      const PushResponse resp = adapt_[face][k].apply(pilot::predictPush(box_, o.prim, fp_));
      o.face = face;
      o.off = k;
      o.a = Vec2(c * resp.dx - sn * resp.dy, sn * resp.dx + c * resp.dy);
      o.dth = resp.dtheta;
      o.max_travel = std::min(kPlanTravelMaxMm, kPlanTurnMaxRad / std::max(1e-9, std::fabs(o.dth)));
      if (o.a.squaredNorm() / (kMm * kMm) + o.dth * o.dth / (kRad * kRad) > 1e-12) ++n_opts;
    }
  }
  // Plans of one or two pushes (i, then j): the travels that minimise the
  // weighted squared pose error left for the linear responses, in closed
  // form (two-variable least squares with non-negative travels), scored by
  // that error plus what the face changes cost.  Rotating while
  // translating is found this way: an off-centre push and a centred one
  // from another face together, not one greedy push after another.
  auto weighted = [&](const Option& o, double* v) {
    v[0] = o.a.x() / kMm;
    v[1] = o.a.y() / kMm;
    v[2] = o.dth / kRad;
  };
  const double e0[3] = {ep.x() / kMm, ep.y() / kMm, eth / kRad};
  auto dot3 = [](const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto left = [&](const double* vi, double ti, const double* vj, double tj) {
    double r = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = e0[k] - ti * vi[k] - tj * vj[k];
      r += d * d;
    }
    return r;
  };
  auto changeCost = [](int face_from, int off_from, int face_to, int off_to) {
    if (face_from < 0) return 0.0;
    if (face_from != face_to) return faceChangeCost(face_from, face_to);
    return off_from != off_to ? kOffsetChangeCost : 0.0;
  };
  const double cost_now = cost(ep, eth);
  double best = 1e30, best_raw = 1e30, best_travel = 0.0;
  PushPrimitive best_prim;
  int best_face = -1, best_off = -1;
  const double zero[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < n_opts; ++i) {
    double vi[3];
    weighted(opts[i], vi);
    const double ii = dot3(vi, vi);
    const double ti1 = clampd(dot3(vi, e0) / ii, 0.0, opts[i].max_travel);
    const double start_cost = changeCost(pose_prim_face_, pose_prim_off_, opts[i].face, opts[i].off);
    for (int j = -1; j < n_opts; ++j) {
      if (j == i) continue;
      double ti = ti1, tj = 0.0, res;
      double vj[3] = {0.0, 0.0, 0.0};
      if (j < 0) {
        res = left(vi, ti, zero, 0.0);
      } else {
        weighted(opts[j], vj);
        const double ij = dot3(vi, vj), jj = dot3(vj, vj);
        const double det = ii * jj - ij * ij;
        if (!(det > 1e-9 * ii * jj)) continue;
        ti = (jj * dot3(vi, e0) - ij * dot3(vj, e0)) / det;
        tj = (ii * dot3(vj, e0) - ij * dot3(vi, e0)) / det;
        // Both pushes must help (the one-push plans cover the rest).
        if (ti < kMinTravelMm || tj < kMinTravelMm) continue;
        ti = std::min(ti, opts[i].max_travel);
        tj = std::min(tj, opts[j].max_travel);
        res = left(vi, ti, vj, tj);
      }
      if (ti < kMinTravelMm) continue;
      const double score = res + start_cost +
                           (j >= 0 ? kPushCost + changeCost(opts[i].face, opts[i].off, opts[j].face, opts[j].off) : 0.0);
      if (score < best) {
        best = score;
        best_raw = res;
        best_prim = opts[i].prim;
        best_face = opts[i].face;
        best_off = opts[i].off;
        best_travel = ti;
      }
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
  // This stroke's share: a long push stops short and finishes after a look
  // (the box's response is the least certain number here).
  const double travel = std::min(pushStrokeAim(best_travel, tune_.stop_short_mm), static_cast<double>(req_.max_walk_mm));
  // The tracker is told the pushing model's prior (not this class's adapted response).
  pushStroke(best_prim, travel, pilot::predictPush(box_, best_prim, fp_), now);
}


}  // namespace hakobu::control
