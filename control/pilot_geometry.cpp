#include "control/pilot_geometry.h"

#include <cmath>

#include "hal/ers7/robot.h"

namespace hakobu::control::pilot {
namespace {

Vec2 sub(const Vec2& a, const Vec2& b) { return a - b; }
Vec2 add(const Vec2& a, const Vec2& b) { return a + b; }
double norm(const Vec2& a) { return a.norm(); }
Vec2 rotate(const Vec2& a, double t) {
  const double c = std::cos(t), s = std::sin(t);
  return {c * a.x() - s * a.y(), s * a.x() + c * a.y()};
}
Vec2 xy(const Pose& p) { return {p.x, p.y}; }

// Step from a toward b of at most max_len.
Vec2 clipStep(const Vec2& a, const Vec2& b, double max_len) {
  const Vec2 d = sub(b, a);
  const double n = norm(d);
  if (n <= max_len || n <= 0.0) return b;
  return {a.x() + d.x() * max_len / n, a.y() + d.y() * max_len / n};
}

double faceAngle(const Box& box, const Vec2& from) {
  return std::atan2(box.pose.y - from.y(), box.pose.x - from.x());
}

// Corners of the robot footprint (counter-clockwise).
void footprintCorners(const Pose& r, const Footprint& fp, Vec2 out[4]) {
  const Vec2 local[4] = {{fp.front_mm, fp.half_width_mm},
                         {-fp.rear_mm, fp.half_width_mm},
                         {-fp.rear_mm, -fp.half_width_mm},
                         {fp.front_mm, -fp.half_width_mm}};
  for (int i = 0; i < 4; ++i) out[i] = add(xy(r), rotate(local[i], r.theta));
}

void boxCorners(const Box& b, Vec2 out[4]) {
  const double hx = 0.5 * b.size_x_mm, hy = 0.5 * b.size_y_mm;
  const Vec2 local[4] = {{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}};
  for (int i = 0; i < 4; ++i) out[i] = add(xy(b.pose), rotate(local[i], b.pose.theta));
}

// Separating-axis test on two convex quadrilaterals.
bool separated(const Vec2 a[4], const Vec2 b[4]) {
  for (int i = 0; i < 4; ++i) {
    const Vec2 e = sub(a[(i + 1) % 4], a[i]);
    const Vec2 n = {-e.y(), e.x()};
    double amin = 1e30, amax = -1e30, bmin = 1e30, bmax = -1e30;
    for (int k = 0; k < 4; ++k) {
      const double pa = n.x() * a[k].x() + n.y() * a[k].y();
      const double pb = n.x() * b[k].x() + n.y() * b[k].y();
      amin = std::min(amin, pa); amax = std::max(amax, pa);
      bmin = std::min(bmin, pb); bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return true;
  }
  return false;
}

// Distance along the ray o + t*u (t >= 0) to the box, -1 when it misses.
double rayToBox(const Box& box, const Vec2& o, double heading) {
  const Vec2 lo = toObject(box, o);
  const Vec2 u = rotate({std::cos(heading), std::sin(heading)}, -box.pose.theta);
  const double h[2] = {0.5 * box.size_x_mm, 0.5 * box.size_y_mm};
  const double p[2] = {lo.x(), lo.y()}, d[2] = {u.x(), u.y()};
  double t0 = 0.0, t1 = 1e30;
  for (int i = 0; i < 2; ++i) {
    if (std::fabs(d[i]) < 1e-12) {
      if (p[i] < -h[i] || p[i] > h[i]) return -1.0;
      continue;
    }
    double ta = (-h[i] - p[i]) / d[i], tb = (h[i] - p[i]) / d[i];
    if (ta > tb) { const double t = ta; ta = tb; tb = t; }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1.0;
  }
  return t0;
}

constexpr double kNearGoalMm = 100.0;   // planGotoStep: within this of the goal, no back-off

}  // namespace

Footprint defaultFootprint() {
  return {static_cast<double>(ers7::kFootprintFront), static_cast<double>(ers7::kFootprintRear),
          static_cast<double>(ers7::kFootprintHalfWidth), static_cast<double>(ers7::kChestHalfWidth),
          static_cast<double>(ers7::kChestFlatHalfWidth)};
}

Vec2 toObject(const Box& box, const Vec2& world) { return box.pose.inverseTransform(world); }

Vec2 fromObject(const Box& box, const Vec2& object) { return box.pose.transform(object); }

double fromObjectAngle(const Box& box, double object_angle) {
  return normalizeAngle(box.pose.theta + object_angle);
}

double outlineDistance(const Box& box, const Vec2& p) {
  const Vec2 l = toObject(box, p);
  const double qx = std::fabs(l.x()) - 0.5 * box.size_x_mm;
  const double qy = std::fabs(l.y()) - 0.5 * box.size_y_mm;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
  const double outside = std::sqrt(ox * ox + oy * oy);
  return outside + std::min(std::max(qx, qy), 0.0);
}

double bearingFromBox(const Box& box, const Vec2& p) {
  return std::atan2(p.y() - box.pose.y, p.x() - box.pose.x);
}

Vec2 safeCirclePoint(const Box& box, double bearing, double safe_mm) {
  const Vec2 u = {std::cos(bearing), std::sin(bearing)};
  // Outline distance grows monotonically along a ray from the centre of a
  // convex outline: bisect for the radius at which it equals safe_mm.
  double lo = 0.0;
  double hi = 0.5 * std::sqrt(box.size_x_mm * box.size_x_mm + box.size_y_mm * box.size_y_mm) +
             safe_mm + 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double d = outlineDistance(box, {box.pose.x + u.x() * mid, box.pose.y + u.y() * mid});
    if (d < safe_mm) lo = mid; else hi = mid;
  }
  const double r = 0.5 * (lo + hi);
  return {box.pose.x + u.x() * r, box.pose.y + u.y() * r};
}

double bearingError(const Box& box, const Vec2& robot, const Vec2& goal) {
  return normalizeAngle(bearingFromBox(box, goal) - bearingFromBox(box, robot));
}

double segmentClearance(const Box& box, const Vec2& a, const Vec2& b) {
  const double len = norm(sub(b, a));
  const int n = 1 + static_cast<int>(len / 10.0);
  double best = 1e30;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    best = std::min(best, outlineDistance(box, {a.x() + (b.x() - a.x()) * t, a.y() + (b.y() - a.y()) * t}));
  }
  return best;
}

bool footprintTouches(const Box& box, const Pose& robot, const Footprint& fp) {
  Vec2 a[4], b[4];
  footprintCorners(robot, fp, a);
  boxCorners(box, b);
  return !separated(a, b) && !separated(b, a);
}

Box assumedOutline(const Box& seen, int seen_line, double depth_mm) {
  if (seen.size_x_mm >= 1.0 || !(depth_mm > 0.0)) return seen;
  Box b = seen;
  if (seen_line == 0) {
    b.size_x_mm = 2.0 * depth_mm;
    return b;
  }
  // The seen edge stays where it is; the centre moves half the depth into the box.
  const double shift = seen_line > 0 ? -0.5 * depth_mm : 0.5 * depth_mm;
  const Vec2 c = fromObject(seen, {shift, 0.0});
  b.pose = Pose(c.x(), c.y(), seen.pose.theta);
  b.size_x_mm = depth_mm;
  return b;
}

Pose gotoGoal(const Box& box, const GotoParams& p) {
  const Vec2 g = fromObject(box, p.goal_object);
  double th;
  if (std::isnan(p.goal_theta_object)) {
    th = faceAngle(box, g);
    // A goal at the centre has no facing direction: keep the box heading.
    if (norm(sub(g, xy(box.pose))) < 1.0) th = box.pose.theta;
  } else {
    th = fromObjectAngle(box, p.goal_theta_object);
  }
  return {g.x(), g.y(), th};
}

GotoStep planGotoStep(const Box& box, const Pose& robot, const GotoParams& p,
                      const Footprint& fp) {
  const Pose goal = gotoGoal(box, p);
  const Vec2 r = xy(robot), g = xy(goal);
  GotoStep step{};
  step.bearing_error = bearingError(box, r, g);
  const double pos_err = norm(sub(g, r));
  const double head_err = normalizeAngle(goal.theta - robot.theta);
  if (pos_err <= p.arrive_mm && std::fabs(head_err) <= p.arrive_rad) {
    step.phase = GotoStep::kArrived;
    step.target = robot;
    return step;
  }
  // Direct approach: the bearings agree (or the goal is nearly reached).
  if (std::fabs(step.bearing_error) <= p.approach_angle_rad || pos_err < 2.0 * p.arrive_mm) {
    step.phase = GotoStep::kDirect;
    const Vec2 t = clipStep(r, g, p.max_walk_mm);
    const bool final_step = norm(sub(g, t)) < 0.5;
    step.target = {t.x(), t.y(), final_step ? goal.theta : faceAngle(box, t)};
    return step;
  }
  const double robot_bearing = bearingFromBox(box, r);
  const double clearance = outlineDistance(box, r);
  // Inside the safe circle and not yet at the goal bearing: back out
  // radially first (moving away from the centre of a convex outline never
  // comes nearer to it), still facing the box.
  // Near the goal, with the straight way there never nearer the outline
  // than the goal itself: walk it (backing out to the safe circle from the
  // goal's neighbourhood on a jittering bearing oscillates).
  if (clearance < p.safe_distance_mm - 60.0 && pos_err < kNearGoalMm &&
      segmentClearance(box, r, g) >= outlineDistance(box, g) - 5.0) {
    step.phase = GotoStep::kDirect;
    step.target = goal;
    return step;
  }
  if (clearance < p.safe_distance_mm - 60.0) {
    step.phase = GotoStep::kBackOff;
    const Vec2 out = safeCirclePoint(box, robot_bearing, p.safe_distance_mm);
    const Vec2 t = clipStep(r, out, p.max_walk_mm);
    step.target = {t.x(), t.y(), faceAngle(box, t)};
    return step;
  }
  step.phase = GotoStep::kCircle;
  step.direction = step.bearing_error > 0.0 ? 1 : -1;
  double advance = std::min(p.subtend_angle_rad, std::fabs(step.bearing_error));
  // Keep the footprint clear of the outline along the chord; smaller steps
  // hug the grown outline more closely.
  Vec2 t = r;
  for (int tries = 0; tries < 4; ++tries) {
    const Vec2 c = safeCirclePoint(box, robot_bearing + static_cast<double>(step.direction) * advance,
                                   p.safe_distance_mm);
    t = clipStep(r, c, p.max_walk_mm);
    if (segmentClearance(box, r, t) >= fp.half_width_mm + 40.0) break;
    advance *= 0.5;
  }
  step.target = {t.x(), t.y(), faceAngle(box, t)};
  return step;
}

LineOfAction lineOfAction(const Box& box, const Vec2& start_object, double push_angle_object) {
  return {fromObject(box, start_object), fromObjectAngle(box, push_angle_object)};
}

double sideOfLine(const LineOfAction& line, const Vec2& p) {
  const double dx = std::cos(line.heading), dy = std::sin(line.heading);
  return dx * (p.y() - line.origin.y()) - dy * (p.x() - line.origin.x());
}

double sidestepOntoLine(const LineOfAction& line, const Pose& robot, bool* ok) {
  // Body frame: the robot at the origin facing +x; find t with (0, t) on the line.
  const double rel = normalizeAngle(line.heading - robot.theta);
  const double c = std::cos(rel), s = std::sin(rel);
  const Vec2 o = rotate(sub(line.origin, xy(robot)), -robot.theta);
  const bool good = std::fabs(c) >= 0.2;
  if (ok) *ok = good;
  if (!good) return 0.0;
  return o.y() - (s / c) * o.x();
}

double chestGap(const Box& box, const Pose& robot, const Footprint& fp) {
  const Vec2 u = {std::cos(robot.theta), std::sin(robot.theta)};
  const Vec2 left = {-u.y(), u.x()};
  double best = -1.0;
  for (int k = -1; k <= 1; ++k) {
    const double off = static_cast<double>(k) * fp.chest_half_width_mm;
    const Vec2 o = {robot.x + u.x() * fp.front_mm + left.x() * off,
                    robot.y + u.y() * fp.front_mm + left.y() * off};
    const double t = rayToBox(box, o, robot.theta);
    if (t >= 0.0 && (best < 0.0 || t < best)) best = t;
  }
  return best;
}

}  // namespace hakobu::control::pilot
