// A simplified pan/tilt head for the cognition tests, and the box's lines
// as seen through it: the part of each line in the ERS-7's field of view,
// ends valid only where the tape's real end is in view.
#pragma once

#include <cmath>

#include "hal/ers7/robot.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_view.h"

namespace hakobu::test {

using vision::AimAngles;
using vision::AimStatus;
using vision::HeadAimer;

// A simplified head for these tests: the camera at a fixed height above the
// egocentric origin, pan about z and elevation (tilt + nod), limited to the
// ERS-7's pan range and its combined tilt + nod range.
struct PanTiltHead final : HeadAimer {
  float camera_z = 200;
  AimStatus aim(float x, float y, float z, AimAngles* out) const override {
    const float r = std::hypot(x, y);
    if (r < 40) return AimStatus::kTooClose;
    const float pan = std::atan2(y, x);
    const float elev = std::atan2(z - camera_z, r);
    const auto& j = ers7::kJoints;
    if (std::fabs(pan) > j[ers7::kHeadPan].max_rad) return AimStatus::kOutOfRange;
    if (elev < j[ers7::kHeadTilt].min_rad + j[ers7::kHeadNod].min_rad ||
        elev > j[ers7::kHeadNod].max_rad) {
      return AimStatus::kOutOfRange;
    }
    out->pan_rad = pan;
    out->tilt_rad = std::fmax(elev, static_cast<float>(j[ers7::kHeadTilt].min_rad));
    out->nod_rad = elev - out->tilt_rad;
    return AimStatus::kOk;
  }
  // Is the egocentric point (x, y, z) in the image for these angles?
  bool sees(const AimAngles& a, float x, float y, float z) const {
    const float e = a.tilt_rad + a.nod_rad, p = a.pan_rad;
    const float d[3] = {x, y, z - camera_z};
    const float ax[3] = {std::cos(e) * std::cos(p), std::cos(e) * std::sin(p), std::sin(e)};
    const float rt[3] = {std::sin(p), -std::cos(p), 0};
    const float up[3] = {-std::sin(e) * std::cos(p), -std::sin(e) * std::sin(p), std::cos(e)};
    const float f = d[0] * ax[0] + d[1] * ax[1] + d[2] * ax[2];
    if (f <= 0) return false;
    const float h = std::atan2(d[0] * rt[0] + d[1] * rt[1], f);
    const float v = std::atan2(d[0] * up[0] + d[1] * up[1] + d[2] * up[2], f);
    return std::fabs(h) < ers7::kHorizontalFov / 2 && std::fabs(v) < ers7::kVerticalFov / 2;
  }
};

// The lines of `box` (egocentric) as seen with head angles `a`: the part of
// each line in the field of view (sampled every mm), ends valid only where
// the tape's real end is in view.  `hide` masks roles (e.g. a shadow).
inline PlaneView look(const TargetSpec& spec, const Box& box, const PanTiltHead& head, const AimAngles& a,
               std::uint8_t hide = 0) {
  PlaneView v;
  for (int r = 0; r < 3; ++r) {
    if (hide & (1u << r)) continue;
    Vec2 oa, ob;
    box.line(spec, static_cast<LineRole>(r), &oa, &ob);
    const Vec2 A = box.toEgo(oa), B = box.toEgo(ob);
    const float len = norm(B - A);
    float t0 = -1, t1 = -1;
    for (float t = 0; t <= len; t += 1.0f) {
      const Vec2 p = A + (t / len) * (B - A);
      if (head.sees(a, p.x, p.y, spec.height_mm)) {
        if (t0 < 0) t0 = t;
        t1 = t;
      }
    }
    if (t0 < 0 || t1 - t0 < 10) continue;
    PlaneLine s;
    s.a = A + (t0 / len) * (B - A);
    s.b = A + (t1 / len) * (B - A);
    s.valid_a = t0 == 0;
    s.valid_b = t1 + 1.0f > len;
    v.add(static_cast<LineRole>(r), s);
  }
  return v;
}

}  // namespace hakobu::test
