#include "vision/target_merge.h"

#include <cmath>

#include "vision/target_infer.h"

namespace hakobu::vision {
namespace {

constexpr float kPiF = 3.14159265358979323846f;

void swapPoints(Feature* p, FeatureId a, FeatureId b) {
  const Feature t = p[a];
  p[a] = p[b];
  p[b] = t;
}

bool isLeft(FeatureId id) { return id == kFrontLeft || id == kBackLeft; }
bool isRight(FeatureId id) { return id == kFrontRight || id == kBackRight; }

// How much a view's heading is worth: 1/sigma^2 of its lines' directions
// (length^2 over the ends' variances, summed over the front and back
// lines).  A cut end still lies on its line, so it counts too.
float headingWeight(const TargetEstimate& v) {
  float w = 0;
  const FeatureId ends[2][2] = {{kFrontLeft, kFrontRight}, {kBackLeft, kBackRight}};
  for (const auto& e : ends) {
    const Feature& l = v.points[e[0]];
    const Feature& r = v.points[e[1]];
    if (!l.seen || !r.seen) continue;
    const Vec2 d = l.p - r.p;
    const float s2 = l.sigma_mm * l.sigma_mm + r.sigma_mm * r.sigma_mm;
    w += dot(d, d) / std::fmax(s2, 1.0f);
  }
  return w > 0 ? w : 1e-3f;
}

}  // namespace

const char* mergeResultName(MergeResult r) {
  switch (r) {
    case MergeResult::kEmpty: return "empty";
    case MergeResult::kFirst: return "first";
    case MergeResult::kMerged: return "merged";
    case MergeResult::kRelabelled: return "relabelled";
    case MergeResult::kRejectedOutlier: return "rejected_outlier";
    case MergeResult::kRejectedFlip: return "rejected_flip";
    case MergeResult::kRebuilt: return "rebuilt";
  }
  return "?";
}

TargetEstimate transformEstimate(const TargetEstimate& e, const control::Pose2D& to_from) {
  TargetEstimate out = e;
  const float c = static_cast<float>(std::cos(to_from.theta));
  const float s = static_cast<float>(std::sin(to_from.theta));
  const float tx = static_cast<float>(to_from.x), ty = static_cast<float>(to_from.y);
  auto move = [&](Vec2 p) { return Vec2{tx + c * p.x - s * p.y, ty + s * p.x + c * p.y}; };
  for (Feature& f : out.points) {
    if (f.seen) f.p = move(f.p);
  }
  out.centre = move(e.centre);
  out.heading_rad = normalizeAngle(e.heading_rad + static_cast<float>(to_from.theta));
  return out;
}

TargetTracker::TargetTracker(const TargetSpec& spec, const MergeParams& params)
    : spec_(spec), params_(params) {}

void TargetTracker::reset() {
  model_ = TargetEstimate{};
  for (Acc& a : acc_) a = Acc{};
  heading_c_ = heading_s_ = 0;
  views_ = 0;
  flips_in_row_ = outliers_in_row_ = 0;
  for (std::uint8_t& r : point_rejects_) r = 0;
  resolved_views_ = false;
}

void TargetTracker::start(const TargetEstimate& v) {
  reset();
  model_ = v;
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = v.points[i];
    if (f.seen && f.valid) {
      const float s = std::fmax(f.sigma_mm, params_.min_sigma_mm);
      const float w = 1.0f / (s * s);
      acc_[i].sw = w;
      acc_[i].swp = w * f.p;
    }
  }
  const float w = headingWeight(v);
  heading_c_ = w * std::cos(v.heading_rad);
  heading_s_ = w * std::sin(v.heading_rad);
  resolved_views_ = v.orientation == OrientationState::kResolved;
  views_ = 1;
  finish();
}

float TargetTracker::confidence() const {
  if (!model_.present) return 0;
  int valid = 0;
  for (const Feature& f : model_.points) valid += f.valid ? 1 : 0;
  const float v = views_ > 5 ? 1.0f : views_ / 5.0f;
  return (model_.orientation == OrientationState::kResolved ? 0.4f : 0.0f) + 0.1f * v +
         0.5f * valid / kNumFeatures;
}

TargetEstimate TargetTracker::modelIn(const control::Pose2D& frame_from_world) const {
  return transformEstimate(model_, frame_from_world);
}

void TargetTracker::flipModel() {
  swapPoints(model_.points, kFrontLeft, kFrontRight);
  swapPoints(model_.points, kBackLeft, kBackRight);
  Acc t = acc_[kFrontLeft];
  acc_[kFrontLeft] = acc_[kFrontRight];
  acc_[kFrontRight] = t;
  t = acc_[kBackLeft];
  acc_[kBackLeft] = acc_[kBackRight];
  acc_[kBackRight] = t;
  heading_c_ = -heading_c_;
  heading_s_ = -heading_s_;
  model_.heading_rad = normalizeAngle(model_.heading_rad + kPiF);
}

bool TargetTracker::linesAgree(const TargetEstimate& v) const {
  const Vec2 xh = unitFromAngle(model_.heading_rad);
  const FeatureId lines[2][3] = {{kFrontLeft, kFrontRight, kFrontIntersection},
                                 {kBackLeft, kBackRight, kBackIntersection}};
  for (const auto& ids : lines) {
    float mx = 0, vx = 0;
    int mn = 0, vn = 0;
    for (FeatureId id : ids) {
      if (model_.points[id].seen) { mx += dot(model_.points[id].p, xh); ++mn; }
      if (v.points[id].seen) { vx += dot(v.points[id].p, xh); ++vn; }
    }
    if (mn && vn && std::fabs(mx / mn - vx / vn) > params_.line_gate_mm) return false;
  }
  return true;
}

void TargetTracker::mergePoint(FeatureId id, const Feature& f) {
  Feature& m = model_.points[id];
  Acc& a = acc_[id];
  const float s = std::fmax(f.sigma_mm, params_.min_sigma_mm);
  const float w = 1.0f / (s * s);
  m.seen_as = static_cast<std::uint8_t>(m.seen_as | f.seen_as);
  if (f.valid) {
    if (m.valid) {
      const float gate = std::fmax(params_.point_gate_mm,
                                   3.0f * std::sqrt(s * s + m.sigma_mm * m.sigma_mm));
      if (norm(f.p - m.p) > gate && ++point_rejects_[id] < 3) {
        ++rejected_points_;
        return;
      }
      if (point_rejects_[id] >= 3) a = Acc{};   // the model's point was the odd one out
      point_rejects_[id] = 0;
    } else {
      a = Acc{};   // a valid point replaces an invalid one
    }
    a.sw += w;
    a.swp = a.swp + w * f.p;
    m.p = (1.0f / a.sw) * a.swp;
    m.sigma_mm = 1.0f / std::sqrt(a.sw);
    m.observations = static_cast<std::uint16_t>(m.valid ? m.observations + 1 : 1);
    m.valid = true;
    m.seen = true;
    return;
  }
  if (m.valid) return;   // an invalid end never moves a valid one
  if (!m.seen) {
    m = f;
    return;
  }
  // Keep the invalid end that reaches farther along the line: never shrink.
  const Vec2 yh = rot90(unitFromAngle(model_.heading_rad));
  const Vec2 out = isLeft(id) ? yh : (isRight(id) ? -1.0f * yh : Vec2{});
  ++m.observations;
  if (dot(f.p - m.p, out) > 0) {
    m.p = f.p;
    m.sigma_mm = f.sigma_mm;
  }
}

MergeResult TargetTracker::merge(const TargetEstimate& view_ego, const control::Pose2D& world_from_ego) {
  if (!view_ego.present) return MergeResult::kEmpty;
  TargetEstimate v = transformEstimate(view_ego, world_from_ego);
  if (!model_.present) {
    start(v);
    return MergeResult::kFirst;
  }
  const bool v_res = v.orientation == OrientationState::kResolved;
  const bool m_res = model_.orientation == OrientationState::kResolved;
  const float jump = std::fabs(normalizeAngle(v.heading_rad - model_.heading_rad));
  MergeResult result = MergeResult::kMerged;
  auto rebuild = [&]() {
    ++rebuilds_;
    start(v);
    return MergeResult::kRebuilt;
  };
  if (jump > params_.flip_rad) {
    if (!v_res) {
      flipEstimate(spec_, &v);
      result = MergeResult::kRelabelled;
    } else if (!m_res) {
      flipModel();
      result = MergeResult::kRelabelled;
    } else {
      ++rejected_;
      if (++flips_in_row_ >= params_.flips_to_rebuild) return rebuild();
      return MergeResult::kRejectedFlip;
    }
  } else if (jump > params_.axis_rad || !linesAgree(v)) {
    ++rejected_;
    if (++outliers_in_row_ >= params_.outliers_to_rebuild) return rebuild();
    return MergeResult::kRejectedOutlier;
  }
  if (result == MergeResult::kRelabelled && !linesAgree(v)) {
    ++rejected_;
    if (++outliers_in_row_ >= params_.outliers_to_rebuild) return rebuild();
    return MergeResult::kRejectedOutlier;
  }
  flips_in_row_ = 0;
  outliers_in_row_ = 0;
  for (int i = 0; i < kNumFeatures; ++i) {
    if (v.points[i].seen) mergePoint(static_cast<FeatureId>(i), v.points[i]);
  }
  const float w = headingWeight(v);
  heading_c_ += w * std::cos(v.heading_rad);
  heading_s_ += w * std::sin(v.heading_rad);
  if (v_res) resolved_views_ = true;
  model_.cues = static_cast<std::uint8_t>(model_.cues | v.cues);
  ++views_;
  finish();
  return result;
}

void TargetTracker::finish() {
  Feature* P = model_.points;
  // Heading for the outline: from the merged lines where both their ends
  // are real and averaged (long enough), else the views' headings weighted
  // by their precision.
  float heading = std::atan2(heading_s_, heading_c_);
  Vec2 yv{0, 0};
  if (P[kFrontLeft].valid && P[kFrontRight].valid) yv = yv + (P[kFrontLeft].p - P[kFrontRight].p);
  if (P[kBackLeft].valid && P[kBackRight].valid) yv = yv + (P[kBackLeft].p - P[kBackRight].p);
  if (norm(yv) > 40) {
    const float h = std::atan2(-yv.x, yv.y);   // x = rot(-90) y
    if (std::fabs(normalizeAngle(h - heading)) < 0.5f) heading = h;
  }
  model_.heading_rad = heading;

  // The front and back lines merged from different views decide the
  // orientation by their positions, as in a single view (step 5).
  const Vec2 xh = unitFromAngle(heading);
  float xf = 0, xb = 0;
  int nf = 0, nb = 0;
  for (FeatureId id : {kFrontLeft, kFrontRight, kFrontIntersection}) {
    if (P[id].seen) { xf += dot(P[id].p, xh); ++nf; }
  }
  for (FeatureId id : {kBackLeft, kBackRight, kBackIntersection}) {
    if (P[id].seen) { xb += dot(P[id].p, xh); ++nb; }
  }
  bool contradiction = false;
  bool by_positions = false;
  if (nf && nb) {
    const float sep = xf / nf - xb / nb;
    const float kMinSep = 15;
    if (sep < -kMinSep) {
      if (!resolved_views_) {
        flipModel();
        by_positions = true;
      } else {
        contradiction = true;
      }
    } else if (sep > kMinSep) {
      by_positions = true;
    }
  }
  if (contradiction) {
    model_.orientation = OrientationState::kUnresolved;
    model_.why = "merged front/back lines contradict the orientation";
  } else if (resolved_views_ || by_positions) {
    model_.orientation = OrientationState::kResolved;
    model_.why = resolved_views_ ? "resolved" : "resolved by lines from different views";
  } else {
    model_.orientation = OrientationState::kUnresolved;
    model_.why = "no view resolved left/right yet";
  }
  const bool f_seen = P[kFrontLeft].seen && P[kFrontRight].seen;
  const bool b_seen = P[kBackLeft].seen && P[kBackRight].seen;
  model_.line_seen[0] = nf > 0;
  model_.line_seen[1] = nb > 0;
  model_.line_mm[0] = f_seen ? norm(P[kFrontLeft].p - P[kFrontRight].p) : 0;
  model_.line_mm[1] = b_seen ? norm(P[kBackLeft].p - P[kBackRight].p) : 0;
  model_.present = true;
  deriveOutline(spec_, 0, 0, &model_);
  // The outline is measured along the merged lines; the orientation is the
  // views' (ends averaged from different head poses carry the projection's
  // pose-dependent errors into the direction between them); recomputed,
  // as a flip above turned the sums.
  model_.heading_rad = std::atan2(heading_s_, heading_c_);
}

}  // namespace hakobu::vision
