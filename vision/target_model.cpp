#include "vision/target_model.h"

namespace hakobu::vision {

const char* featureName(FeatureId id) {
  switch (id) {
    case kFrontLeft: return "front_left";
    case kFrontRight: return "front_right";
    case kBackLeft: return "back_left";
    case kBackRight: return "back_right";
    case kFrontIntersection: return "front_intersection";
    case kBackIntersection: return "back_intersection";
    default: return "?";
  }
}

void deriveOutline(const TargetSpec& spec, float prior_length_mm, float prior_width_mm,
                   TargetEstimate* e) {
  const Vec2 xh = unitFromAngle(e->heading_rad);
  const Vec2 yh = rot90(xh);
  const Feature* P = e->points;

  // Across the box: the line centrelines' x (object axes, origin of e's frame).
  auto lineX = [&](FeatureId l, FeatureId r, FeatureId i, float* out) {
    float sum = 0;
    int n = 0;
    for (FeatureId id : {l, r, i}) {
      if (P[id].seen) { sum += dot(P[id].p, xh); ++n; }
    }
    if (n) *out = sum / n;
    return n > 0;
  };
  float xf = 0, xb = 0;
  const bool has_f = lineX(kFrontLeft, kFrontRight, kFrontIntersection, &xf);
  const bool has_b = lineX(kBackLeft, kBackRight, kBackIntersection, &xb);
  bool cx_known = false;
  float cx = 0;
  e->width_known = false;
  if (has_f && has_b) {
    e->separation_mm = xf - xb;
    e->width_mm = spec.widthFromSeparation(e->separation_mm);
    e->width_known = true;
    cx = 0.5f * (xf + xb);
    cx_known = true;
  } else if (has_f || has_b) {
    const float w = prior_width_mm > 0 ? prior_width_mm : 0;
    e->width_mm = w;
    const float half_sep = 0.5f * spec.separationFromWidth(w);
    cx = has_f ? xf - half_sep : xb + half_sep;
    cx_known = w > 0;
  }

  // Along the box: the valid ends place it; invalid ends only bound it.
  float yl = 0, yr = 0, lo = 0, hi = 0;
  int nl = 0, nr = 0;
  bool any = false;
  for (FeatureId id : {kFrontLeft, kBackLeft, kFrontRight, kBackRight, kFrontIntersection,
                       kBackIntersection}) {
    if (!P[id].seen) continue;
    const float y = dot(P[id].p, yh);
    if (!any) { lo = hi = y; any = true; }
    lo = y < lo ? y : lo;
    hi = y > hi ? y : hi;
    if (!P[id].valid) continue;
    if (id == kFrontLeft || id == kBackLeft) { yl += y; ++nl; }
    if (id == kFrontRight || id == kBackRight) { yr += y; ++nr; }
  }
  // The front and back lines' ends disagree along the box: an end taken for
  // real was cut (by a shadow, an occluder), which only ever shortens a
  // line, so the outermost valid end places that end of the box.
  auto outermost = [&](FeatureId a, FeatureId b, float sign, float* y, int* n) {
    if (!(P[a].valid && P[b].valid)) return;
    const float ya = dot(P[a].p, yh), yb = dot(P[b].p, yh);
    if (std::fabs(ya - yb) <= 15.0f) return;
    *y = (ya - yb) * sign > 0 ? ya : yb;
    *n = 1;
  };
  outermost(kFrontLeft, kBackLeft, 1.0f, &yl, &nl);
  outermost(kFrontRight, kBackRight, -1.0f, &yr, &nr);
  bool cy_known = false;
  float cy = 0.5f * (lo + hi);
  e->length_known = false;
  const float bound = spec.lengthFromLine(hi - lo);
  if (nl && nr) {
    yl /= nl;
    yr /= nr;
    e->length_mm = spec.lengthFromLine(yl - yr);
    e->length_known = true;
    cy = 0.5f * (yl + yr);
    cy_known = true;
  } else {
    const float len = prior_length_mm > bound ? prior_length_mm : bound;
    e->length_mm = len;
    const float half_line = 0.5f * spec.lineFromLength(len);
    if (nl) { cy = yl / nl - half_line; cy_known = prior_length_mm > 0; }
    else if (nr) { cy = yr / nr + half_line; cy_known = prior_length_mm > 0; }
  }
  e->centre = cx * xh + cy * yh;
  e->centre_known = cx_known && cy_known;
}

}  // namespace hakobu::vision
