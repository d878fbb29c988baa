// Exact box-top geometry for the cognition tests: the three tape lines of a
// box laid out as the spec says, seen through a window (the part of the box
// top in view), as plane segments in the egocentric frame.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <random>

#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::test {

using vision::LineRole;
using vision::PlaneLine;
using vision::PlaneView;
using vision::TargetSpec;
using vision::Vec2;

inline TargetSpec defaultSpec() {
  TargetSpec s;
  s.height_mm = 90;
  std::snprintf(s.front, sizeof s.front, "pink");
  std::snprintf(s.back, sizeof s.back, "blue");
  std::snprintf(s.side, sizeof s.side, "yellow");
  s.tape_width_mm = 20;
  s.end_inset_mm = 10;
  s.edge_inset_mm = 5;
  return s;
}

struct Box {
  float cx = 500, cy = 0;      // centre, egocentric (mm)
  float heading = 3.14159265f; // heading of the box's +x (rad); pi: front faces the robot
  float length = 250, width = 120;
  float side_from_right = 50;  // side line centre from the right tape end (mm)

  Vec2 toEgo(Vec2 o) const {
    const float c = std::cos(heading), s = std::sin(heading);
    return {cx + c * o.x - s * o.y, cy + s * o.x + c * o.y};
  }
  // Object-frame segment of each line's centreline, tape end to tape end.
  void line(const TargetSpec& sp, LineRole r, Vec2* a, Vec2* b) const {
    const float xf = width / 2 - sp.edge_inset_mm - sp.tape_width_mm / 2;
    const float ye = length / 2 - sp.end_inset_mm;
    if (r == LineRole::kFront) { *a = {xf, -ye}; *b = {xf, ye}; }
    else if (r == LineRole::kBack) { *a = {-xf, -ye}; *b = {-xf, ye}; }
    else {
      const float ys = -ye + side_from_right;
      const float xe = width / 2 - sp.edge_inset_mm;
      *a = {-xe, ys}; *b = {xe, ys};
    }
  }
};

// The part of a line in view: a rectangle in the object frame.
struct Window {
  float x0 = -1e4f, x1 = 1e4f, y0 = -1e4f, y1 = 1e4f;
  bool hidden = false;   // not in view at all
};
// What is in view of each line (front, back, side).
struct Sight {
  Window w[3];
  static Sight all(const Window& win) { return Sight{{win, win, win}}; }
  Sight& hide(LineRole r) { w[static_cast<int>(r)].hidden = true; return *this; }
  Sight& only(LineRole r, const Window& win) { w[static_cast<int>(r)] = win; return *this; }
};

// Liang-Barsky clip of a..b to the window; false when nothing is left.
inline bool clip(const Window& w, Vec2* a, Vec2* b, bool* va, bool* vb) {
  float t0 = 0, t1 = 1;
  const float dx = b->x - a->x, dy = b->y - a->y;
  const float p[4] = {-dx, dx, -dy, dy};
  const float q[4] = {a->x - w.x0, w.x1 - a->x, a->y - w.y0, w.y1 - a->y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const float r = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
  }
  if (t0 >= t1) return false;
  *va = t0 == 0;
  *vb = t1 == 1;
  const Vec2 A = *a;
  *a = {A.x + t0 * dx, A.y + t0 * dy};
  *b = {A.x + t1 * dx, A.y + t1 * dy};
  return true;
}

// Renders the view; `noise_mm` adds Gaussian noise to every end.
inline PlaneView render(const TargetSpec& sp, const Box& box, const Sight& sight,
                        float noise_mm = 0, std::mt19937* rng = nullptr, float sigma_mm = 5) {
  PlaneView v;
  std::normal_distribution<float> n(0, 1);
  for (int r = 0; r < 3; ++r) {
    const Window& w = sight.w[r];
    if (w.hidden) continue;
    Vec2 a, b;
    box.line(sp, static_cast<LineRole>(r), &a, &b);
    bool va = false, vb = false;
    if (!clip(w, &a, &b, &va, &vb)) continue;
    PlaneLine s;
    s.a = box.toEgo(a);
    s.b = box.toEgo(b);
    if (noise_mm > 0 && rng) {
      s.a = s.a + Vec2{noise_mm * n(*rng), noise_mm * n(*rng)};
      s.b = s.b + Vec2{noise_mm * n(*rng), noise_mm * n(*rng)};
    }
    s.valid_a = va;
    s.valid_b = vb;
    s.sigma_a_mm = s.sigma_b_mm = sigma_mm;
    v.add(static_cast<LineRole>(r), s);
  }
  return v;
}

inline float angleDiff(float a, float b) { return std::fabs(vision::normalizeAngle(a - b)); }

}  // namespace hakobu::test
