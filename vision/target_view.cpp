#include "vision/target_view.h"

#include <cmath>

#include "hal/ers7/robot.h"

namespace hakobu::vision {

const char* unseeableName(Unseeable u) {
  switch (u) {
    case Unseeable::kNo: return "visible";
    case Unseeable::kOutOfHeadRange: return "out of the head's range";
    case Unseeable::kTooClose: return "too close";
    case Unseeable::kTooFar: return "too far";
    case Unseeable::kNotFound: return "not found after looking (hidden or occluded)";
    case Unseeable::kTooForeshortened: return "too foreshortened from here (the side line is a stub in the image)";
    case Unseeable::kSeenOnlyCut: return "seen only cut after looking (its end never judged real)";
  }
  return "?";
}

const char* viewStatusName(ViewPlan::Status s) {
  switch (s) {
    case ViewPlan::Status::kNoModel: return "no_model";
    case ViewPlan::Status::kLook: return "look";
    case ViewPlan::Status::kComplete: return "complete";
    case ViewPlan::Status::kStuck: return "stuck";
  }
  return "?";
}

static_assert(static_cast<int>(kNumFeatures) == static_cast<int>(msg::TargetModel::kNumPoints), "points differ");
static_assert(static_cast<int>(Unseeable::kTooForeshortened) == 5 && static_cast<int>(Unseeable::kSeenOnlyCut) == 6 &&
                  static_cast<int>(ViewPlan::Status::kStuck) == 3,
              "msg::viewWhyText / viewStatusText name these codes");

void describePlan(const ViewPlan& p, msg::TargetModel* t) {
  t->unseeable = p.unseeable;
  t->view_status = static_cast<std::uint8_t>(p.status);
  const bool look = p.status == ViewPlan::Status::kLook;
  t->view_point = look ? static_cast<std::uint8_t>(p.point) : msg::TargetModel::kNoPoint;
  for (int i = 0; i < kNumFeatures; ++i) t->why[i] = static_cast<std::uint8_t>(p.reason[i]);
  t->look_x_mm = look ? p.target_world.x : 0;
  t->look_y_mm = look ? p.target_world.y : 0;
  t->head_tilt_rad = look ? p.head.tilt_rad : 0;
  t->head_pan_rad = look ? p.head.pan_rad : 0;
  t->head_nod_rad = look ? p.head.nod_rad : 0;
  const float a10 = p.side_aspect * 10 + 0.5f;
  t->side_aspect_x10 = static_cast<std::uint8_t>(a10 > 255 ? 255 : a10 < 0 ? 0 : a10);
}

void ViewPlanner::looked(FeatureId id, bool now_valid) {
  if (now_valid) looks_[id] = 0;
  else if (looks_[id] < 255) ++looks_[id];
}

void ViewPlanner::reset() {
  for (std::uint8_t& n : looks_) n = 0;
}

Vec2 ViewPlanner::predict(const TargetEstimate& m, FeatureId id) const {
  const Feature* P = m.points;
  if (P[id].seen && P[id].valid) return P[id].p;
  const Vec2 xh = unitFromAngle(m.heading_rad);
  const Vec2 yh = rot90(xh);
  // Across: each line's x from its points, or from the other line.
  auto meanX = [&](FeatureId a, FeatureId b, FeatureId c, float* out) {
    float s = 0;
    int n = 0;
    for (FeatureId f : {a, b, c}) {
      if (P[f].seen) { s += dot(P[f].p, xh); ++n; }
    }
    if (n) *out = s / n;
    return n > 0;
  };
  const float sep = m.width_known ? m.separation_mm : spec_.separationFromWidth(params_.guess_width_mm);
  float xf = 0, xb = 0;
  const bool hf = meanX(kFrontLeft, kFrontRight, kFrontIntersection, &xf);
  const bool hb = meanX(kBackLeft, kBackRight, kBackIntersection, &xb);
  if (!hf) xf = xb + sep;
  if (!hb) xb = xf - sep;
  // Along: a valid end of either line, else beyond a cut end, else the
  // other end and the line's length.
  const float line = spec_.lineFromLength(m.length_known ? m.length_mm : params_.guess_length_mm);
  auto endY = [&](FeatureId a, FeatureId b, float outward, float* out) {
    for (FeatureId f : {a, b}) {
      if (P[f].seen && P[f].valid) { *out = dot(P[f].p, yh); return 2; }
    }
    float best = 0;
    bool any = false;
    for (FeatureId f : {a, b}) {
      if (!P[f].seen) continue;
      const float y = dot(P[f].p, yh);
      if (!any || (y - best) * outward > 0) best = y;
      any = true;
    }
    if (any) *out = best + outward * params_.look_ahead_mm;
    return any ? 1 : 0;
  };
  float yl = 0, yr = 0;
  const int kl = endY(kFrontLeft, kBackLeft, 1.0f, &yl);
  const int kr = endY(kFrontRight, kBackRight, -1.0f, &yr);
  if (!kl && kr) yl = yr + line;
  if (!kr && kl) yr = yl - line;
  if (!kl && !kr) {
    // Only intersections seen: the right end is a little to their right.
    float yi = 0;
    int n = 0;
    for (FeatureId f : {kFrontIntersection, kBackIntersection}) {
      if (P[f].seen) { yi += dot(P[f].p, yh); ++n; }
    }
    yr = (n ? yi / n : dot(m.centre, yh)) - params_.look_ahead_mm;
    yl = yr + line;
  }
  float yi = yr + 0.2f * line;
  for (FeatureId f : {kFrontIntersection, kBackIntersection}) {
    if (P[f].seen) yi = dot(P[f].p, yh);
  }
  float x = 0, y = 0;
  switch (id) {
    case kFrontLeft: x = xf; y = yl; break;
    case kFrontRight: x = xf; y = yr; break;
    case kBackLeft: x = xb; y = yl; break;
    case kBackRight: x = xb; y = yr; break;
    case kFrontIntersection: x = xf; y = yi; break;
    default: x = xb; y = yi; break;
  }
  return x * xh + y * yh;
}

bool ViewPlanner::sideInImage(const TargetEstimate& m, Vec2 p, float heading_ego_rad, float cx, float cy, float cz,
                              float* aspect, float* px) const {
  const float top = spec_.height_mm;
  if (cz <= top + 1) return false;
  // The side tape runs across the box from one long edge's inset to the
  // other's (tools/sim/mjcf.cpp lays it so; the spec's layout).
  const float width = m.width_known ? m.width_mm : params_.guess_width_mm;
  const float len = std::fmax(width - 2 * spec_.edge_inset_mm, spec_.tape_width_mm);
  const Vec2 xh = unitFromAngle(heading_ego_rad), yh = rot90(xh);
  const float r[3] = {p.x - cx, p.y - cy, top - cz};
  const float rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (rn < 1) return false;
  // Each vector's part across the line of sight: its size in the image.
  auto across = [&](Vec2 v) {
    const float a = (v.x * r[0] + v.y * r[1]) / (rn * rn);
    const float q[3] = {v.x - a * r[0], v.y - a * r[1], -a * r[2]};
    return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  };
  const float l_img = across(len * xh), w_img = across(spec_.tape_width_mm * yh);
  const float focal_px = static_cast<float>(ers7::kImageWidth / 2 / std::tan(ers7::kHorizontalFov / 2));
  *aspect = w_img > 0 ? l_img / w_img : 0;
  *px = focal_px * l_img / rn;
  return true;
}

ViewPlan ViewPlanner::plan(const TargetEstimate& m, const control::Pose2D& world_from_ego,
                           const HeadAimer& aimer) const {
  ViewPlan out;
  if (!m.present) return out;
  for (int i = 0; i < kNumFeatures; ++i) {
    if (!m.points[i].valid) out.missing = static_cast<std::uint8_t>(out.missing | (1u << i));
  }
  // Candidates in order: never seen, seen but invalid, valid but uncertain.
  FeatureId order[kNumFeatures];
  int rank[kNumFeatures];
  int n = 0;
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = m.points[i];
    int r = -1;
    if (!f.seen) r = 0;
    else if (!f.valid) r = 1;
    else if (params_.sigma_goal_mm > 0 && f.sigma_mm > params_.sigma_goal_mm) r = 2;
    if (r < 0) continue;
    int k = n++;
    // Stable insertion: by rank, then fewer looks, then feature order.
    while (k > 0 && (rank[k - 1] > r || (rank[k - 1] == r && looks_[order[k - 1]] > looks_[i]))) {
      order[k] = order[k - 1];
      rank[k] = rank[k - 1];
      --k;
    }
    order[k] = static_cast<FeatureId>(i);
    rank[k] = r;
  }
  const float top = spec_.height_mm;
  for (int k = 0; k < n; ++k) {
    const FeatureId id = order[k];
    const Vec2 w = predict(m, id);
    const Eigen::Vector2d e = world_from_ego.inverseTransform({w.x, w.y});
    const Vec2 ego{static_cast<float>(e.x()), static_cast<float>(e.y())};
    Unseeable why = Unseeable::kNo;
    AimAngles head;
    const float range = norm(ego);
    if (looks_[id] >= params_.max_looks) why = m.points[id].seen ? Unseeable::kSeenOnlyCut : Unseeable::kNotFound;
    else if (range < params_.min_range_mm) why = Unseeable::kTooClose;
    else if (range > params_.max_range_mm) why = Unseeable::kTooFar;
    else {
      const AimStatus s = aimer.aim(ego.x, ego.y, top, &head);
      if (s == AimStatus::kOutOfRange) why = Unseeable::kOutOfHeadRange;
      else if (s == AimStatus::kTooClose) why = Unseeable::kTooClose;
    }
    // An intersection needs the side line: is it long and slender enough
    // in the image from the camera of this look?
    float cx = 0, cy = 0, cz = 0, aspect = 0, px = 0;
    if (why == Unseeable::kNo && (id == kFrontIntersection || id == kBackIntersection) &&
        aimer.cameraAt(head, &cx, &cy, &cz) &&
        sideInImage(m, ego, m.heading_rad - static_cast<float>(world_from_ego.theta), cx, cy, cz, &aspect, &px)) {
      out.side_aspect = aspect;
      out.side_px = px;
      const float fa = aspect / params_.min_side_aspect, fl = px / params_.min_side_px;
      const float worst = std::fmin(fa, fl);
      if (worst < params_.foreshortened_margin || (worst < 1 && looks_[id] >= 1)) why = Unseeable::kTooForeshortened;
    }
    if (why == Unseeable::kNo) {
      out.status = ViewPlan::Status::kLook;
      out.point = id;
      out.target_world = w;
      out.target_ego = ego;
      out.head = head;
      return out;
    }
    // Certain-enough refinement is optional: only missing points are reported.
    if (rank[k] < 2) {
      out.unseeable = static_cast<std::uint8_t>(out.unseeable | (1u << id));
      out.reason[id] = why;
    }
  }
  out.status = out.missing ? ViewPlan::Status::kStuck : ViewPlan::Status::kComplete;
  return out;
}

}  // namespace hakobu::vision
