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

// Whether the front and back lines of v lie where m's do: the mean offset
// across the box of each line's points within `gate`.
bool linesAgreeWith(const TargetEstimate& m, const TargetEstimate& v, float gate) {
  const Vec2 xh = unitFromAngle(m.heading_rad);
  const FeatureId lines[2][3] = {{kFrontLeft, kFrontRight, kFrontIntersection},
                                 {kBackLeft, kBackRight, kBackIntersection}};
  for (const auto& ids : lines) {
    float mx = 0, vx = 0;
    int mn = 0, vn = 0;
    for (FeatureId id : ids) {
      if (m.points[id].seen) { mx += dot(m.points[id].p, xh); ++mn; }
      if (v.points[id].seen) { vx += dot(v.points[id].p, xh); ++vn; }
    }
    if (mn && vn && std::fabs(mx / mn - vx / vn) > gate) return false;
  }
  return true;
}

// Whether v's real ends and intersections lie along the box where m's do:
// not when most of those seen in both (at least two) are farther than
// `gate` along the lines (a single one is a shadow-cut end: the point gate's
// business).
bool endsAgreeWith(const TargetEstimate& m, const TargetEstimate& v, float gate) {
  const Vec2 yh = rot90(unitFromAngle(m.heading_rad));
  int n = 0, off = 0;
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = v.points[i];
    const Feature& g = m.points[i];
    if (!(f.seen && f.valid && g.seen && g.valid)) continue;
    ++n;
    if (std::fabs(dot(f.p - g.p, yh)) > gate) ++off;
  }
  return n < 2 || 2 * off <= n;
}

// A small rigid correction of a model: turned by d[2] about c, then moved
// by (d[0], d[1]).
control::Pose2D correctionPose(const double d[3], Vec2 c) {
  const double cs = std::cos(d[2]), sn = std::sin(d[2]);
  return control::Pose2D(c.x + d[0] - (cs * c.x - sn * c.y), c.y + d[1] - (sn * c.x + cs * c.y), d[2]);
}

// Normal equations of a view's constraints on the correction of a model
// (both in one frame), linearised at the model as it is: rows J (with
// residual r, weight w) for the correction d = (dx, dy, dtheta about c) that
// would move the model onto the view.
struct Normal {
  double H[3][3] = {};
  double b[3] = {};
  int rows = 0;
  void add(Vec2 axis, Vec2 p, Vec2 c, double r, double w) {
    const double J[3] = {axis.x, axis.y, dot(axis, rot90(p - c))};
    for (int i = 0; i < 3; ++i) {
      b[i] += w * J[i] * r;
      for (int j = 0; j < 3; ++j) H[i][j] += w * J[i] * J[j];
    }
    ++rows;
  }
};

// The constraints: every seen point of a view's front/back line lies on the
// model's line of that role (offset across); a valid end or intersection
// seen in both is where the model's is (along; beyond `gate` it is taken
// for a shadow-cut end and skipped); an end seen only as far as the line
// was (invalid) that reaches beyond a valid end of the other lies there
// (the line is at least that long).
void constraints(const TargetEstimate& m, const TargetEstimate& v, Vec2 c, float min_sigma, float gate, bool gate_along,
                 Normal* n) {
  const Vec2 xh = unitFromAngle(m.heading_rad);
  const Vec2 yh = rot90(xh);
  const FeatureId lines[2][3] = {{kFrontLeft, kFrontRight, kFrontIntersection},
                                 {kBackLeft, kBackRight, kBackIntersection}};
  auto var = [&](float s) {
    const float f = std::fmax(s, min_sigma);
    return static_cast<double>(f) * f;
  };
  for (const auto& ids : lines) {
    double mx = 0, mv = 0;
    int mn = 0;
    for (FeatureId id : ids) {
      if (!m.points[id].seen) continue;
      mx += dot(m.points[id].p, xh);
      mv += var(m.points[id].sigma_mm);
      ++mn;
    }
    if (!mn) continue;
    mx /= mn;
    mv /= mn * mn;
    for (FeatureId id : ids) {
      const Feature& f = v.points[id];
      if (!f.seen) continue;
      n->add(xh, f.p, c, dot(f.p, xh) - mx, 1.0 / (var(f.sigma_mm) + mv));
    }
  }
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = v.points[i];
    const Feature& g = m.points[i];
    if (!f.seen || !g.seen) continue;
    const double s2 = var(f.sigma_mm) + var(g.sigma_mm);
    const double r = dot(f.p - g.p, yh);
    const FeatureId id = static_cast<FeatureId>(i);
    if (f.valid && g.valid) {
      if (gate_along && std::fabs(r) > std::fmax(gate, 3.0 * std::sqrt(s2))) continue;
      n->add(yh, f.p, c, r, 1.0 / s2);
    } else if (f.valid != g.valid && (isLeft(id) || isRight(id))) {
      // The invalid one only bounds the line: violated when it reaches
      // beyond the valid one (out: away from the box's middle).
      const double out = isLeft(id) ? 1.0 : -1.0;
      const double beyond = f.valid ? -r * out : r * out;
      if (beyond > 2.0 * std::sqrt(s2)) n->add(yh, f.p, c, r, 1.0 / s2);
    }
  }
}

// Solves (I + P H) d = P (b + H d0) for d (3x3, double): the correction's
// iterated update with prior covariance P (mean 0) at linearisation point
// d0; P_out = (I + P H)^-1 P.  False when singular.
bool kalmanStep(const double P[3][3], const Normal& n, const double d0[3], double d[3], double P_out[3][3]) {
  double A[3][3], rhs[3], hd[3];
  for (int i = 0; i < 3; ++i) {
    hd[i] = 0;
    for (int k = 0; k < 3; ++k) hd[i] += n.H[i][k] * d0[k];
  }
  for (int i = 0; i < 3; ++i) {
    rhs[i] = 0;
    for (int j = 0; j < 3; ++j) {
      double ph = 0;
      for (int k = 0; k < 3; ++k) ph += P[i][k] * n.H[k][j];
      A[i][j] = (i == j ? 1.0 : 0.0) + ph;
      rhs[i] += P[i][j] * (n.b[j] + hd[j]);
    }
  }
  const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                     A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                     A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(std::fabs(det) > 1e-12)) return false;
  double inv[3][3];
  inv[0][0] = (A[1][1] * A[2][2] - A[1][2] * A[2][1]) / det;
  inv[0][1] = (A[0][2] * A[2][1] - A[0][1] * A[2][2]) / det;
  inv[0][2] = (A[0][1] * A[1][2] - A[0][2] * A[1][1]) / det;
  inv[1][0] = (A[1][2] * A[2][0] - A[1][0] * A[2][2]) / det;
  inv[1][1] = (A[0][0] * A[2][2] - A[0][2] * A[2][0]) / det;
  inv[1][2] = (A[0][2] * A[1][0] - A[0][0] * A[1][2]) / det;
  inv[2][0] = (A[1][0] * A[2][1] - A[1][1] * A[2][0]) / det;
  inv[2][1] = (A[0][1] * A[2][0] - A[0][0] * A[2][1]) / det;
  inv[2][2] = (A[0][0] * A[1][1] - A[0][1] * A[1][0]) / det;
  for (int i = 0; i < 3; ++i) {
    d[i] = 0;
    for (int k = 0; k < 3; ++k) d[i] += inv[i][k] * rhs[k];
    for (int j = 0; j < 3; ++j) {
      P_out[i][j] = 0;
      for (int k = 0; k < 3; ++k) P_out[i][j] += inv[i][k] * P[k][j];
    }
  }
  return true;
}

// Registers view v onto model m (one frame) with prior covariance P on the
// correction: a few Gauss-Newton steps, each relinearised at the model moved
// by the correction so far (along-constraints gated from the second on).
bool registerView(const TargetEstimate& m, const TargetEstimate& v, const double P[3][3], float min_sigma, float gate,
                  double d[3], double P_out[3][3]) {
  const Vec2 c = m.centre;
  d[0] = d[1] = d[2] = 0;
  bool any = false;
  for (int it = 0; it < 3; ++it) {
    const TargetEstimate cur = it == 0 ? m : transformEstimate(m, correctionPose(d, c));
    Normal n;
    constraints(cur, v, c, min_sigma, gate, it > 0, &n);
    if (n.rows == 0) break;
    // The rows were linearised at the moved model: residuals there, so the
    // linearisation point of the total is d.
    double nd[3];
    if (!kalmanStep(P, n, d, nd, P_out)) break;
    d[0] = nd[0];
    d[1] = nd[1];
    d[2] = nd[2];
    any = true;
  }
  return any;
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
    case MergeResult::kRebased: return "rebased";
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
  published_ = TargetEstimate{};
  for (Acc& a : acc_) a = Acc{};
  heading_c_ = heading_s_ = 0;
  width_sum_ = width_w_ = 0;
  views_ = 0;
  flips_in_row_ = outliers_in_row_ = 0;
  for (std::uint8_t& r : point_rejects_) r = 0;
  resolved_views_ = false;
  anchor_ = control::Pose2D();
  for (auto& row : cov_)
    for (float& x : row) x = 0;
  have_outlier_ = false;
  displaced_in_row_ = 0;
}

void TargetTracker::expectMoved(const control::Pose2D& moved, float sigma_mm, float sigma_rad) {
  if (!model_.present) return;
  anchor_ = moved * anchor_;
  cov_[0][0] += sigma_mm * sigma_mm;
  cov_[1][1] += sigma_mm * sigma_mm;
  cov_[2][2] += sigma_rad * sigma_rad;
  have_outlier_ = false;
  displaced_in_row_ = 0;
  outliers_in_row_ = 0;
  publish();
}

void TargetTracker::publish() {
  published_ = model_.present ? transformEstimate(model_, anchor_) : model_;
}

float TargetTracker::positionSigma() const { return std::sqrt(std::fmax(0.0f, cov_[0][0] + cov_[1][1])); }
float TargetTracker::headingSigma() const { return std::sqrt(std::fmax(0.0f, cov_[2][2])); }

void TargetTracker::start(const TargetEstimate& v, const PoseSigma& sigma) {
  reset();
  last_sigma_ = sigma;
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
  addMeasures(v);
  const float w = headingWeight(v);
  heading_c_ = w * std::cos(v.heading_rad);
  heading_s_ = w * std::sin(v.heading_rad);
  resolved_views_ = v.orientation == OrientationState::kResolved;
  views_ = 1;
  finish();
  publish();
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
  return transformEstimate(published_, frame_from_world);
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

void TargetTracker::addMeasures(const TargetEstimate& v) {
  // The width a view measured, weighted by its lines' precision.
  auto var = [&](FeatureId id) {
    const float f = std::fmax(v.points[id].sigma_mm, params_.min_sigma_mm);
    return f * f;
  };
  if (v.width_known) {
    float sf = 0, sb = 0;
    int nf = 0, nb = 0;
    for (FeatureId id : {kFrontLeft, kFrontRight, kFrontIntersection}) {
      if (v.points[id].seen) { sf += var(id); ++nf; }
    }
    for (FeatureId id : {kBackLeft, kBackRight, kBackIntersection}) {
      if (v.points[id].seen) { sb += var(id); ++nb; }
    }
    if (nf && nb) {
      const float w = 1.0f / std::fmax(sf / (nf * nf) + sb / (nb * nb), 1.0f);
      width_sum_ += w * v.width_mm;
      width_w_ += w;
    }
  }
}

void TargetTracker::mergeAligned(const TargetEstimate& v) {
  flips_in_row_ = 0;
  outliers_in_row_ = 0;
  have_outlier_ = false;
  displaced_in_row_ = 0;
  for (int i = 0; i < kNumFeatures; ++i) {
    if (v.points[i].seen) mergePoint(static_cast<FeatureId>(i), v.points[i]);
  }
  addMeasures(v);
  const float w = headingWeight(v);
  heading_c_ += w * std::cos(v.heading_rad);
  heading_s_ += w * std::sin(v.heading_rad);
  if (v.orientation == OrientationState::kResolved) resolved_views_ = true;
  model_.cues = static_cast<std::uint8_t>(model_.cues | v.cues);
  ++views_;
  finish();
  publish();
}

MergeResult TargetTracker::outlier(const TargetEstimate& v, const PoseSigma& sigma) {
  ++rejected_;
  // Does the view fit the model's shape somewhere else (the box moved)?
  // Registered with a loose prior: where would the model have to be?
  const float jump = std::fabs(normalizeAngle(v.heading_rad - published_.heading_rad));
  bool fits = false;
  double d[3] = {0, 0, 0}, P[3][3];
  if (jump < params_.axis_rad) {
    const double loose[3][3] = {{1e6, 0, 0}, {0, 1e6, 0}, {0, 0, 1.0}};
    if (registerView(published_, v, loose, params_.min_sigma_mm, params_.point_gate_mm, d, P)) {
      const TargetEstimate moved = transformEstimate(published_, correctionPose(d, published_.centre));
      fits = std::fabs(normalizeAngle(v.heading_rad - moved.heading_rad)) < params_.axis_rad &&
             linesAgreeWith(moved, v, params_.line_gate_mm) && endsAgreeWith(moved, v, params_.point_gate_mm);
      if (fits) {
        const bool same = displaced_in_row_ > 0 &&
                          norm(moved.centre - displaced_centre_) < params_.rebase_agree_mm &&
                          std::fabs(normalizeAngle(moved.heading_rad - displaced_heading_)) < params_.rebase_agree_rad;
        displaced_in_row_ = same ? displaced_in_row_ + 1 : 1;
        displaced_centre_ = moved.centre;
        displaced_heading_ = moved.heading_rad;
        if (displaced_in_row_ >= params_.rebase_views) {
          // Re-base: the shape stays, the model goes where the views put it.
          anchor_ = correctionPose(d, published_.centre) * anchor_;
          for (auto& row : cov_)
            for (float& x : row) x = 0;
          cov_[0][0] = cov_[1][1] = 0.25f * params_.rebase_agree_mm * params_.rebase_agree_mm;
          cov_[2][2] = 0.25f * params_.rebase_agree_rad * params_.rebase_agree_rad;
          ++rebases_;
          --rejected_;
          mergeAligned(transformEstimate(v, anchor_.inverse()));
          return MergeResult::kRebased;
        }
      }
    }
  }
  if (!fits) displaced_in_row_ = 0;
  // Views that fit no pose of the model: rebuild from them only when they
  // agree with each other (the model was wrong), not from a run of odd ones.
  const bool agree = have_outlier_ &&
                     std::fabs(normalizeAngle(v.heading_rad - last_outlier_.heading_rad)) < params_.axis_rad &&
                     linesAgreeWith(last_outlier_, v, params_.line_gate_mm) &&
                     endsAgreeWith(last_outlier_, v, params_.point_gate_mm);
  outliers_in_row_ = agree ? outliers_in_row_ + 1 : 1;
  last_outlier_ = v;
  have_outlier_ = true;
  if (outliers_in_row_ >= params_.outliers_to_rebuild) {
    ++rebuilds_;
    start(v, sigma);
    return MergeResult::kRebuilt;
  }
  return MergeResult::kRejectedOutlier;
}

MergeResult TargetTracker::merge(const TargetEstimate& view_ego, const control::Pose2D& world_from_ego,
                                 const PoseSigma& odometry) {
  PoseSigma sigma = odometry;
  sigma.xy_mm *= params_.odometry_sigma_scale;
  sigma.theta_rad *= params_.odometry_sigma_scale;
  if (!view_ego.present) return MergeResult::kEmpty;
  TargetEstimate v = transformEstimate(view_ego, world_from_ego);
  if (!model_.present) {
    start(v, sigma);
    return MergeResult::kFirst;
  }
  // The odometry's uncertainty grew since the previous view: so did the
  // correction's.  A heading error turns the box about the robot.
  {
    const float q_xy = std::fmax(0.0f, sigma.xy_mm * sigma.xy_mm - last_sigma_.xy_mm * last_sigma_.xy_mm);
    const float q_th =
        std::fmax(0.0f, sigma.theta_rad * sigma.theta_rad - last_sigma_.theta_rad * last_sigma_.theta_rad);
    const Vec2 g = rot90(published_.centre -
                         Vec2{static_cast<float>(world_from_ego.x), static_cast<float>(world_from_ego.y)});
    cov_[0][0] += q_xy + q_th * g.x * g.x;
    cov_[1][1] += q_xy + q_th * g.y * g.y;
    cov_[0][1] += q_th * g.x * g.y;
    cov_[1][0] = cov_[0][1];
    cov_[0][2] += q_th * g.x;
    cov_[2][0] = cov_[0][2];
    cov_[1][2] += q_th * g.y;
    cov_[2][1] = cov_[1][2];
    cov_[2][2] += q_th;
    last_sigma_ = sigma;
  }
  const bool v_res = v.orientation == OrientationState::kResolved;
  const bool m_res = model_.orientation == OrientationState::kResolved;
  const float jump = std::fabs(normalizeAngle(v.heading_rad - published_.heading_rad));
  MergeResult result = MergeResult::kMerged;
  if (jump > params_.flip_rad) {
    if (!v_res) {
      flipEstimate(spec_, &v);
      result = MergeResult::kRelabelled;
    } else if (!m_res) {
      flipModel();
      publish();
      result = MergeResult::kRelabelled;
    } else {
      ++rejected_;
      if (++flips_in_row_ >= params_.flips_to_rebuild) {
        ++rebuilds_;
        start(v, sigma);
        return MergeResult::kRebuilt;
      }
      return MergeResult::kRejectedFlip;
    }
  } else if (jump > params_.axis_rad) {
    return outlier(v, sigma);
  }
  // The drift correction this view measures, with the prior the odometry
  // gives it; believed only within the gates, and when the view then lies
  // on the model's lines.
  double d[3] = {0, 0, 0}, P[3][3];
  double prior[3][3];
  bool drift = false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      prior[i][j] = cov_[i][j];
      drift = drift || cov_[i][j] != 0.0f;
    }
  control::Pose2D step;
  if (drift && registerView(published_, v, prior, params_.min_sigma_mm, params_.point_gate_mm, d, P)) {
    const double gate_mm = std::fmax(params_.drift_gate_mm, 4.0 * std::sqrt(prior[0][0] + prior[1][1]));
    const double gate_rad = std::fmax(params_.drift_gate_rad, 4.0 * std::sqrt(prior[2][2]));
    if (std::hypot(d[0], d[1]) > gate_mm || std::fabs(d[2]) > gate_rad) return outlier(v, sigma);
    step = correctionPose(d, published_.centre);
  }
  {
    const TargetEstimate moved = transformEstimate(model_, step * anchor_);
    if (!linesAgreeWith(moved, v, params_.line_gate_mm) || !endsAgreeWith(moved, v, params_.point_gate_mm)) {
      return outlier(v, sigma);
    }
  }
  if (drift) {
    anchor_ = step * anchor_;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov_[i][j] = static_cast<float>(0.5 * (P[i][j] + P[j][i]));
  }
  mergeAligned(transformEstimate(v, anchor_.inverse()));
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
  // Along the box: where the merged front and back lines' real ends
  // disagree by more than a merged end's noise, the shorter was cut (an end
  // vision took for real where a shadow, an occluder or the perspective's
  // slant at a corner cut the tape), as deriveOutline takes it beyond a
  // single view's noise (15 mm); averaged over views, the ends are precise
  // enough to see a smaller cut.
  if (model_.length_known) {
    const Vec2 yh = rot90(unitFromAngle(heading));
    auto side = [&](FeatureId a, FeatureId b, float out) {
      const float ya = dot(P[a].p, yh), yb = dot(P[b].p, yh);
      if (!(P[a].valid && P[b].valid)) return P[a].valid ? ya : yb;
      // (Until both are averaged over views, one view's margin.)
      const bool averaged = P[a].observations > 1 && P[b].observations > 1;
      if (std::fabs(ya - yb) <= (averaged ? params_.merged_end_disagree_mm : 15.0f)) return 0.5f * (ya + yb);
      return (ya - yb) * out > 0 ? ya : yb;
    };
    const float yl = side(kFrontLeft, kBackLeft, 1.0f), yr = side(kFrontRight, kBackRight, -1.0f);
    model_.length_mm = spec_.lengthFromLine(yl - yr);
    model_.centre = model_.centre + (0.5f * (yl + yr) - dot(model_.centre, yh)) * yh;
  }
  // The outline is measured along the merged lines; the orientation is the
  // views' (ends averaged from different head poses carry the projection's
  // pose-dependent errors into the direction between them); recomputed,
  // as a flip above turned the sums.
  model_.heading_rad = std::atan2(heading_s_, heading_c_);
  // The width as the views measured it within one image (the two lines'
  // spacing), averaged by precision: lines seen in one image share the
  // head pose's projection error, which cancels in their spacing; lines
  // merged from different head poses do not.  (The length stays the merged
  // ends': a view's length is biased short by its ends, the merged ends'
  // never-shrink rule is not; measured on the corpus and the spread.)
  if (width_w_ > 0) {
    model_.width_mm = width_sum_ / width_w_;
    model_.width_known = true;
  }
}

}  // namespace hakobu::vision
