#include "vision/target_infer.h"

#include <cmath>

namespace hakobu::vision {
namespace {

struct End {
  Vec2 p;
  bool valid = false;
  float sigma = 0;
};

// One role's segments fused into a single line: end a at t = 0, b at t = len.
struct Line {
  bool seen = false;
  End a, b;
  Vec2 dir;
  float len = 0;
  float width = 0;   // the best segment's projected width (0: unknown)
  Vec2 mid() const { return 0.5f * (a.p + b.p); }
};

Vec2 unit(Vec2 v) {
  const float n = norm(v);
  return n > 0 ? (1.0f / n) * v : Vec2{1, 0};
}

// The segments of one colour that lie on one line: the longest one, and
// every other whose two ends both lie near its axis (within the ends' own
// uncertainty: far away, a short piece's direction on the plane is mostly
// noise, so its angle is not asked).  The line's direction is then fitted
// through all the members' ends (weighted by 1/sigma^2), and its ends are the
// outermost member ends along it.
bool fuse(const PlaneLine* segs, int n, const InferParams& prm, Line* out) {
  // The best segment is the one most precisely measured (length over its
  // ends' uncertainty), not the longest on the plane: a stray blob of the
  // colour near the horizon projects long but vague.
  int best = -1;
  float best_score = 0;
  for (int i = 0; i < n; ++i) {
    const float l = norm(segs[i].b - segs[i].a);
    if (l < prm.min_line_mm) continue;
    if (std::fmin(segs[i].sigma_a_mm, segs[i].sigma_b_mm) > prm.max_sigma_mm) continue;
    const float score = l / (1.0f + segs[i].sigma_a_mm + segs[i].sigma_b_mm);
    if (score > best_score) { best = i; best_score = score; }
  }
  if (best < 0) return false;
  const PlaneLine& s = segs[best];
  Vec2 d = unit(s.b - s.a);
  const Vec2 o = s.a;
  bool member[PlaneView::kMaxPerRole] = {};
  member[best] = true;
  int members = 1;
  const float max_cross = std::sin(prm.collinear_angle_rad);
  for (int i = 0; i < n && i < static_cast<int>(PlaneView::kMaxPerRole); ++i) {
    if (i == best) continue;
    const PlaneLine& q = segs[i];
    const float l = norm(q.b - q.a);
    if (l < prm.min_line_mm) continue;
    if (std::fmin(q.sigma_a_mm, q.sigma_b_mm) > prm.max_sigma_mm) continue;
    const float off_a = std::fabs(cross(d, q.a - o)), off_b = std::fabs(cross(d, q.b - o));
    const float tol_a = std::fmax(prm.collinear_offset_mm, 2.0f * q.sigma_a_mm);
    const float tol_b = std::fmax(prm.collinear_offset_mm, 2.0f * q.sigma_b_mm);
    if (off_a > tol_a || off_b > tol_b) continue;
    // A long piece must also be parallel (a short one's angle is noise).
    const float sig = std::fmax(q.sigma_a_mm, q.sigma_b_mm);
    if (l > 4.0f * sig && std::fabs(cross(d, unit(q.b - q.a))) > max_cross) continue;
    member[i] = true;
    ++members;
  }
  if (members > 1) {
    // Weighted principal axis of the members' ends.
    float sw = 0;
    Vec2 m{0, 0};
    for (int i = 0; i < n; ++i) {
      if (!member[i]) continue;
      const float wa = 1.0f / std::fmax(1.0f, segs[i].sigma_a_mm * segs[i].sigma_a_mm);
      const float wb = 1.0f / std::fmax(1.0f, segs[i].sigma_b_mm * segs[i].sigma_b_mm);
      m = m + wa * segs[i].a + wb * segs[i].b;
      sw += wa + wb;
    }
    m = (1.0f / sw) * m;
    float sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < n; ++i) {
      if (!member[i]) continue;
      const float wa = 1.0f / std::fmax(1.0f, segs[i].sigma_a_mm * segs[i].sigma_a_mm);
      const float wb = 1.0f / std::fmax(1.0f, segs[i].sigma_b_mm * segs[i].sigma_b_mm);
      const Vec2 pa = segs[i].a - m, pb = segs[i].b - m;
      sxx += wa * pa.x * pa.x + wb * pb.x * pb.x;
      sxy += wa * pa.x * pa.y + wb * pb.x * pb.y;
      syy += wa * pa.y * pa.y + wb * pb.y * pb.y;
    }
    const float ang = 0.5f * std::atan2(2 * sxy, sxx - syy);
    Vec2 fit = unitFromAngle(ang);
    if (dot(fit, d) < 0) fit = -1.0f * fit;
    d = fit;
  }
  End lo{s.a, s.valid_a, s.sigma_a_mm}, hi{s.b, s.valid_b, s.sigma_b_mm};
  float tlo = dot(s.a - o, d), thi = dot(s.b - o, d);
  for (int i = 0; i < n; ++i) {
    if (!member[i] || i == best) continue;
    const PlaneLine& q = segs[i];
    const End ends[2] = {{q.a, q.valid_a, q.sigma_a_mm}, {q.b, q.valid_b, q.sigma_b_mm}};
    for (const End& e : ends) {
      const float t = dot(e.p - o, d);
      if (t < tlo) { tlo = t; lo = e; }
      if (t > thi) { thi = t; hi = e; }
    }
  }
  // Both ends on the fitted axis (the line's own position across is kept).
  out->seen = true;
  out->a = lo;
  out->b = hi;
  out->dir = d;
  out->len = thi - tlo;
  out->width = s.width_mm;
  return true;
}

// Where the side line S crosses line L, if both segments reach it.
bool intersect(const Line& L, const Line& S, float tol, float min_cross, Vec2* at, float* t_on_l) {
  const float c = cross(L.dir, S.dir);
  if (std::fabs(c) < std::sin(min_cross)) return false;
  const Vec2 w = S.a.p - L.a.p;
  const float t = cross(w, S.dir) / c;
  const float s = cross(w, L.dir) / c;
  if (t < -tol || t > L.len + tol || s < -tol || s > S.len + tol) return false;
  *at = L.a.p + t * L.dir;
  *t_on_l = t;
  return true;
}

struct Vote {
  int sign;      // +1: the box's +x is +n0
  bool strong;   // decisive
  std::uint8_t cue;
};

int signOf(float v) { return v >= 0 ? 1 : -1; }

// x-axis sign implied by "right end is `right`, left end is `left`".
int signFromEnds(Vec2 left, Vec2 right, Vec2 n0) {
  const Vec2 yh = unit(left - right);
  const Vec2 xh{yh.y, -yh.x};
  return signOf(dot(xh, n0));
}

void setFeature(Feature* f, FeatureId id, Vec2 p, bool valid, float sigma) {
  f->p = p;
  f->valid = valid;
  f->sigma_mm = sigma;
  f->seen = true;
  f->observations = 1;
  f->seen_as = static_cast<std::uint8_t>(1u << id);
}

}  // namespace

bool inferTarget(const PlaneView& view, const TargetSpec& spec, const InferParams& prm,
                 TargetEstimate* out) {
  TargetEstimate e;
  Line line[kNumRoles];
  for (std::size_t r = 0; r < kNumRoles; ++r) fuse(view.seg[r], view.count[r], prm, &line[r]);
  Line& F = line[static_cast<int>(LineRole::kFront)];
  Line& B = line[static_cast<int>(LineRole::kBack)];
  Line& S = line[static_cast<int>(LineRole::kSide)];

  // Step 1b: a stub about as long as the tape is wide, and as wide on the
  // plane as it is long, has no direction of its own.
  for (Line* L : {&F, &B}) {
    if (L->seen && L->len <= prm.min_line_widths * spec.tape_width_mm && L->width >= 0.8f * L->len) {
      e.dropped |= static_cast<std::uint8_t>(1u << (L == &F ? 0 : 1));
      L->seen = false;
    }
  }
  // Step 2: drop a much shorter, or skewed, line as noise.
  if (F.seen && B.seen) {
    Line& shorter = F.len < B.len ? F : B;
    const Line& longer = F.len < B.len ? B : F;
    const float ratio = shorter.len / longer.len;
    const bool skewed = std::fabs(cross(F.dir, B.dir)) > std::sin(prm.max_line_angle_rad);
    const bool complete = shorter.a.valid && shorter.b.valid;
    if (ratio < prm.drop_ratio || (complete && ratio < prm.drop_ratio_complete) || skewed) {
      e.dropped |= static_cast<std::uint8_t>(1u << (&shorter == &F ? 0 : 1));
      shorter.seen = false;
    }
  }
  for (std::size_t r = 0; r < kNumRoles; ++r) {
    e.line_seen[r] = line[r].seen;
    e.line_mm[r] = line[r].seen ? line[r].len : 0;
  }
  if (!F.seen && !B.seen) {
    e.why = S.seen ? "only the side line in view" : "no front or back line in view";
    *out = e;
    return false;
  }
  e.present = true;

  // The length-wise axis and a reference normal n0; the cues vote on the
  // sign of the box's +x along n0.
  Vec2 u;
  if (F.seen && B.seen) {
    // Each line's direction weighted by its precision (length^2 over the
    // ends' variances).
    const Vec2 db = dot(F.dir, B.dir) >= 0 ? B.dir : -1.0f * B.dir;
    const float wf = F.len * F.len / std::fmax(1.0f, F.a.sigma * F.a.sigma + F.b.sigma * F.b.sigma);
    const float wb = B.len * B.len / std::fmax(1.0f, B.a.sigma * B.a.sigma + B.b.sigma * B.b.sigma);
    u = unit(wf * F.dir + wb * db);
  } else {
    u = F.seen ? F.dir : B.dir;
  }
  const Vec2 n0 = rot90(u);

  Vote votes[8];
  int nv = 0;
  bool has_int[2] = {false, false};
  Vec2 ipt[2];
  const float tol = spec.tape_width_mm;
  for (int k = 0; k < 2; ++k) {
    Line& L = k == 0 ? F : B;
    if (!L.seen || !S.seen) continue;
    float t = 0;
    if (!intersect(L, S, tol, prm.min_crossing_rad, &ipt[k], &t)) continue;
    has_int[k] = true;
    // Step 3: the right end.
    const float da = std::fabs(t), db = std::fabs(L.len - t);
    // The tape goes on past the side line (the layout has no line end at
    // the intersection): an end seen there was cut by the side line's tape,
    // however it looked in the image.  The end beyond is the right end, so
    // the cut end is on the right - unless what was seen is the short right
    // piece alone: only a hint.
    const float cut = 0.5f * spec.tape_width_mm + prm.cut_margin_mm;
    const bool a_cut = da < cut, b_cut = db < cut;
    if (a_cut || b_cut) {
      if (a_cut) L.a.valid = false;
      if (b_cut) L.b.valid = false;
      if (a_cut != b_cut) {
        const End& right = a_cut ? L.a : L.b;
        const End& left = a_cut ? L.b : L.a;
        votes[nv++] = {signFromEnds(left.p, right.p, n0), false, kCueIntersectionEnd};
      }
    } else if (L.a.valid != L.b.valid) {
      const bool right_is_a = L.a.valid;
      const float dv = right_is_a ? da : db, dc = right_is_a ? db : da;
      const End& right = right_is_a ? L.a : L.b;
      const End& left = right_is_a ? L.b : L.a;
      // A valid left end is always farther from the intersection than the
      // cut end; so a valid end that is nearer must be the right end.
      votes[nv++] = {signFromEnds(left.p, right.p, n0), dv <= dc, kCueIntersectionEnd};
    } else if (std::fabs(da - db) > prm.end_margin_mm) {
      const bool right_is_a = da < db;
      const End& right = right_is_a ? L.a : L.b;
      const End& left = right_is_a ? L.b : L.a;
      votes[nv++] = {signFromEnds(left.p, right.p, n0), L.a.valid && L.b.valid, kCueIntersectionEnd};
    }
    // The side line runs from this line into the box: behind the front
    // line, in front of the back line.  Beyond the line it can reach only
    // to the long edge (edge inset plus tape).
    const float ea = dot(S.a.p - L.a.p, n0), eb = dot(S.b.p - L.a.p, n0);
    const float pos = std::fmax(0.0f, std::fmax(ea, eb)), neg = std::fmax(0.0f, -std::fmin(ea, eb));
    const float big = std::fmax(pos, neg), small = std::fmin(pos, neg);
    const float beyond = spec.edge_inset_mm + spec.tape_width_mm + 5;
    if (big > small + 5) {
      const int interior = pos > neg ? 1 : -1;
      const bool strong = small <= beyond && big >= small + 15 && big >= 25;
      votes[nv++] = {k == 0 ? -interior : interior, strong, kCueSideDirection};
    }
  }
  // Step 5: the front line lies on the +x side of the back line.
  if (F.seen && B.seen) {
    const float s = dot(F.mid() - B.mid(), n0);
    votes[nv++] = {signOf(s), std::fabs(s) > prm.min_separation_mm, kCueLinePositions};
  }

  int strong_pos = 0, strong_neg = 0, weak_pos = 0, weak_neg = 0;
  for (int i = 0; i < nv; ++i) {
    if (votes[i].strong) (votes[i].sign > 0 ? strong_pos : strong_neg)++;
    else (votes[i].sign > 0 ? weak_pos : weak_neg)++;
  }
  int sign = 0;
  if (strong_pos || strong_neg) {
    if (strong_pos && strong_neg) {
      e.orientation = OrientationState::kUnresolved;
      e.why = "decisive cues disagree";
      // Keep the front/back lines' hypothesis: colours are the surer cue.
      sign = strong_pos >= strong_neg ? 1 : -1;
      for (int i = 0; i < nv; ++i) {
        if (votes[i].cue == kCueLinePositions) sign = votes[i].sign;
      }
    } else {
      e.orientation = OrientationState::kResolved;
      sign = strong_pos ? 1 : -1;
      e.why = "resolved";
    }
  } else if (weak_pos || weak_neg) {
    e.orientation = OrientationState::kUnresolved;
    sign = weak_pos >= weak_neg ? 1 : -1;
    e.why = (weak_pos && weak_neg) ? "weak cues disagree" : "only weak cues (tentative)";
  } else {
    // Step 6: one line alone without an intersection.  Guess that the box
    // lies beyond the line as seen from the robot, and say it is a guess.
    e.orientation = OrientationState::kUnresolved;
    e.why = "one line without an intersection: left/right unknown";
    sign = F.seen ? signOf(dot(n0, -1.0f * F.mid())) : signOf(dot(n0, B.mid()));
  }
  for (int i = 0; i < nv; ++i) {
    if (votes[i].sign == sign) e.cues |= votes[i].cue;
    else e.conflicts |= votes[i].cue;
  }
  // Step 4: a line without an intersection took its left/right from the other.
  if (F.seen && B.seen && (has_int[0] != has_int[1]) &&
      e.orientation == OrientationState::kResolved) {
    e.cues |= kCueOtherLine;
  }

  const Vec2 xh = static_cast<float>(sign) * n0;
  const Vec2 yh = rot90(xh);
  e.heading_rad = std::atan2(xh.y, xh.x);
  for (int k = 0; k < 2; ++k) {
    const Line& L = k == 0 ? F : B;
    if (!L.seen) continue;
    const bool a_left = dot(L.a.p, yh) > dot(L.b.p, yh);
    const End& left = a_left ? L.a : L.b;
    const End& right = a_left ? L.b : L.a;
    const FeatureId lid = k == 0 ? kFrontLeft : kBackLeft;
    const FeatureId rid = k == 0 ? kFrontRight : kBackRight;
    setFeature(&e.points[lid], lid, left.p, left.valid, left.sigma);
    setFeature(&e.points[rid], rid, right.p, right.valid, right.sigma);
    if (has_int[k]) {
      const FeatureId iid = k == 0 ? kFrontIntersection : kBackIntersection;
      const float sl = 0.5f * (L.a.sigma + L.b.sigma), ss = 0.5f * (S.a.sigma + S.b.sigma);
      setFeature(&e.points[iid], iid, ipt[k], true, std::sqrt(0.5f * (sl * sl + ss * ss)));
    }
  }
  deriveOutline(spec, 0, 0, &e);
  *out = e;
  return true;
}

void flipEstimate(const TargetSpec& spec, TargetEstimate* e) {
  const float kPiF = 3.14159265358979323846f;
  e->heading_rad = normalizeAngle(e->heading_rad + kPiF);
  Feature t = e->points[kFrontLeft];
  e->points[kFrontLeft] = e->points[kFrontRight];
  e->points[kFrontRight] = t;
  t = e->points[kBackLeft];
  e->points[kBackLeft] = e->points[kBackRight];
  e->points[kBackRight] = t;
  deriveOutline(spec, 0, 0, e);
}

}  // namespace hakobu::vision
