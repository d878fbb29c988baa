#include "control/pilot_push_model.h"

#include <algorithm>
#include <cmath>

namespace hakobu::control::pilot {
namespace {
constexpr double kHalfPi = 1.57079632679489661923;

double clampd(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }
}  // namespace

double faceAngle(int face) { return normalizeAngle(static_cast<double>(face) * kHalfPi); }

int faceForAngle(double object_angle) {
  const int f = static_cast<int>(std::lround(normalizeAngle(object_angle) / kHalfPi));
  return (f % 4 + 4) % 4;
}

double faceOffset(int face, const Vec2& object_point) {
  const double a = faceAngle(face);
  return -std::sin(a) * object_point.x() + std::cos(a) * object_point.y();
}

double faceHalfLength(const Box& box, int face) {
  return (face % 2 == 0 ? box.size_y_mm : box.size_x_mm) * 0.5;
}

double faceDepth(const Box& box, int face) {
  return (face % 2 == 0 ? box.size_x_mm : box.size_y_mm) * 0.5;
}

Vec2 pushStart(const Box& box, const PushPrimitive& p, const Footprint& fp, double standoff_mm) {
  const double a = faceAngle(p.face);
  const Vec2 u(std::cos(a), std::sin(a)), left(-std::sin(a), std::cos(a));
  const double back = faceDepth(box, p.face) + fp.front_mm + standoff_mm;
  return -back * u + p.offset_mm * left;
}

PushResponse predictPush(const Box& box, const PushPrimitive& p, const Footprint& fp) {
  const double w = faceHalfLength(box, p.face);
  const double a = faceDepth(box, p.face);
  // Contact segment: the chest span on the face, in the push frame's y; and
  // the part of it the chest's flat holds square.
  const double lo = std::max(-w, p.offset_mm - fp.chest_half_width_mm);
  const double hi = std::min(w, p.offset_mm + fp.chest_half_width_mm);
  const double flat_lo = std::max(-w, p.offset_mm - fp.chest_flat_half_width_mm);
  const double flat_hi = std::min(w, p.offset_mm + fp.chest_flat_half_width_mm);
  double ux = 0.0, uy = 0.0, om = 0.0;   // push frame: x along the push, y left
  if (lo > hi) {
    // The chest misses the face.
  } else if (flat_lo <= 0.0 && flat_hi >= 0.0) {
    ux = 1.0;   // stable pushing: the box translates with the chest
  } else {
    // Pushed at the contact nearest the centre line: the flat's end, or
    // where the chest's rounded side meets the face's end.
    const double b = flat_lo <= flat_hi ? ((flat_lo > 0.0) ? flat_lo : flat_hi) : ((lo > 0.0) ? lo : hi);
    // Limit-surface ratio c = m_max / f_max: the mean distance of the
    // support from its centre, 0.27 of the diagonal for a uniform pressure
    // and 0.5 for support at the four corners; 0.4 fitted with the flat
    // width (hal/ers7/robot.h) to MuJoCo's strokes.
    const double c = 0.4 * std::sqrt(box.size_x_mm * box.size_x_mm + box.size_y_mm * box.size_y_mm);
    const double c2 = c * c;
    const double d = c2 + a * a + b * b;
    ux = (c2 + a * a) / d;
    uy = -a * b / d;
    om = -b / d;
  }
  const double ang = faceAngle(p.face);
  const double cs = std::cos(ang), sn = std::sin(ang);
  PushResponse r;
  r.dx = cs * ux - sn * uy;
  r.dy = sn * ux + cs * uy;
  r.dtheta = om;
  return r;
}

void PushAdaptation::update(const PushResponse& predicted, const PushResponse& observed,
                            double travel_mm) {
  if (travel_mm < 15.0) return;
  const double pt = std::hypot(predicted.dx, predicted.dy) * travel_mm;
  const double ot = std::hypot(observed.dx, observed.dy);
  const double w = samples == 0 ? 0.7 : 0.5;
  if (pt > 5.0) translation = clampd((1.0 - w) * translation + w * (ot / pt), 0.2, 1.6);
  const double pr = predicted.dtheta * travel_mm;
  if (std::fabs(pr) > 0.02) rotation = clampd((1.0 - w) * rotation + w * (observed.dtheta / pr), 0.2, 3.0);
  ++samples;
}

PushResponse PushAdaptation::apply(const PushResponse& r) const {
  PushResponse o;
  o.dx = r.dx * translation;
  o.dy = r.dy * translation;
  o.dtheta = r.dtheta * rotation;
  return o;
}

}  // namespace hakobu::control::pilot
