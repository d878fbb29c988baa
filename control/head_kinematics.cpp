#include "control/head_kinematics.h"

#include <algorithm>
#include <cmath>

#include "control/dh.h"
#include "control/pose2d.h"
#include "hal/ers7/robot.h"

namespace hakobu::control {
namespace {

using ers7::kCameraLink;
using ers7::kHeadChainFixed;
using ers7::kHeadChainJoints;
using ers7::kJoints;

constexpr int kTiltSamples = 48;      // coarse search over the tilt range
constexpr int kBisections = 40;       // boundary refinement: range / 2^40
constexpr double kLimitTol = 1e-9;    // rad

double lo(ers7::Joint j) { return kJoints[j].min_rad; }
double hi(ers7::Joint j) { return kJoints[j].max_rad; }
double clampJoint(ers7::Joint j, double q) { return std::min(std::max(q, lo(j)), hi(j)); }
bool inside(ers7::Joint j, double q) { return q >= lo(j) - kLimitTol && q <= hi(j) + kLimitTol; }

Eigen::Isometry3d bodyFromTiltFrame(double tilt) {
  return dhTransform(kHeadChainFixed) * dhTransform(kHeadChainJoints[0], tilt);
}

// What solving with the tilt held fixed gave.
struct TiltSolution {
  bool geometric = false;   // angles exist ignoring the pan/nod limits
  bool feasible = false;    // ... and within them (then `angles` is the answer)
  HeadAngles angles;
};

// With the tilt fixed, the optical axis lies in the plane through the pan
// axis perpendicular to the nod axis, offset 14.6 mm (the nod link's a) from
// the nod axis: pan turns that plane onto the point, nod turns the offset
// line through it.
TiltSolution solveAtTilt(const Eigen::Vector3d& p_body, double tilt) {
  TiltSolution out;
  const Eigen::Vector3d t1 = bodyFromTiltFrame(tilt).inverse() * p_body;
  const double offset = kHeadChainJoints[2].a;     // optical axis to nod axis
  const double lens = kCameraLink.d;               // nod link end to the lens, along the axis
  const double psi0 = std::atan2(t1.y(), t1.x());
  for (int k = 0; k < 2; ++k) {
    HeadAngles a;
    a.tilt = tilt;
    a.pan = normalizeAngle(psi0 + k * ers7::kPi - kHeadChainJoints[1].theta);
    const Eigen::Vector3d t2 = dhTransform(kHeadChainJoints[1], a.pan).inverse() * t1;
    const double rho = std::hypot(t2.x(), t2.y());
    if (!(rho > offset)) continue;
    const double along = std::sqrt(rho * rho - offset * offset);
    if (!(along > lens)) continue;                 // behind (or at) the lens
    const double phi = std::atan2(t2.y(), t2.x()) - std::acos(offset / rho);
    a.nod = normalizeAngle(phi - kHeadChainJoints[2].theta);
    out.geometric = true;
    if (inside(ers7::kHeadPan, a.pan) && inside(ers7::kHeadNod, a.nod)) {
      a.pan = clampJoint(ers7::kHeadPan, a.pan);
      a.nod = clampJoint(ers7::kHeadNod, a.nod);
      out.feasible = true;
      out.angles = a;
      return out;
    }
  }
  return out;
}

// The reachable angles nearest to pointing at p: seeded from every sampled
// tilt with pan and nod aimed as well as the limits allow, then refined by a
// pattern search on the three angles inside the limit box.
HeadAngles nearestReachable(const Eigen::Vector3d& p_body) {
  HeadAngles best;
  double best_err = 1e300;
  for (int i = 0; i <= kTiltSamples; ++i) {
    HeadAngles a;
    a.tilt = lo(ers7::kHeadTilt) + (hi(ers7::kHeadTilt) - lo(ers7::kHeadTilt)) * i / kTiltSamples;
    const Eigen::Vector3d t1 = bodyFromTiltFrame(a.tilt).inverse() * p_body;
    a.pan = clampJoint(ers7::kHeadPan, normalizeAngle(std::atan2(t1.y(), t1.x()) - kHeadChainJoints[1].theta));
    const Eigen::Vector3d t2 = dhTransform(kHeadChainJoints[1], a.pan).inverse() * t1;
    const double rho = std::hypot(t2.x(), t2.y());
    const double off = rho > kHeadChainJoints[2].a ? std::acos(kHeadChainJoints[2].a / rho) : 0.0;
    a.nod = clampJoint(ers7::kHeadNod,
                       normalizeAngle(std::atan2(t2.y(), t2.x()) - off - kHeadChainJoints[2].theta));
    const double e = pointingError(a, p_body);
    if (e < best_err) { best_err = e; best = a; }
  }
  const ers7::Joint joints[3] = {ers7::kHeadTilt, ers7::kHeadPan, ers7::kHeadNod};
  double step = 0.05;
  for (int iter = 0; iter < 400 && step > 1e-5; ++iter) {
    bool improved = false;
    for (int j = 0; j < 3; ++j) {
      for (int sign = -1; sign <= 1; sign += 2) {
        HeadAngles c = best;
        double* q = j == 0 ? &c.tilt : j == 1 ? &c.pan : &c.nod;
        *q = clampJoint(joints[j], *q + sign * step);
        const double e = pointingError(c, p_body);
        if (e < best_err) { best_err = e; best = c; improved = true; }
      }
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

}  // namespace

bool headWithinLimits(const HeadAngles& a, double tol_rad) {
  auto in = [tol_rad](ers7::Joint j, double q) {
    return q >= lo(j) - tol_rad && q <= hi(j) + tol_rad;
  };
  return in(ers7::kHeadTilt, a.tilt) && in(ers7::kHeadPan, a.pan) && in(ers7::kHeadNod, a.nod);
}

HeadAngles clampHead(const HeadAngles& a) {
  HeadAngles c;
  c.tilt = clampJoint(ers7::kHeadTilt, a.tilt);
  c.pan = clampJoint(ers7::kHeadPan, a.pan);
  c.nod = clampJoint(ers7::kHeadNod, a.nod);
  return c;
}

Eigen::Isometry3d bodyFromHeadLink(const HeadAngles& a, int link) {
  Eigen::Isometry3d t = dhTransform(kHeadChainFixed);
  if (link <= 0) return t;
  t = t * dhTransform(kHeadChainJoints[0], a.tilt);
  if (link == 1) return t;
  t = t * dhTransform(kHeadChainJoints[1], a.pan);
  if (link == 2) return t;
  t = t * dhTransform(kHeadChainJoints[2], a.nod);
  if (link == 3) return t;
  return t * dhTransform(kCameraLink);
}

Eigen::Isometry3d bodyFromCamera(const HeadAngles& a) { return bodyFromHeadLink(a, 4); }

double pointingError(const HeadAngles& a, const Eigen::Vector3d& point_body) {
  const Eigen::Vector3d v = bodyFromCamera(a).inverse() * point_body;
  return std::atan2(std::hypot(v.x(), v.y()), v.z());
}

const char* headIkStatusName(HeadIkStatus s) {
  switch (s) {
    case HeadIkStatus::kOk: return "ok";
    case HeadIkStatus::kUnreachable: return "unreachable";
    case HeadIkStatus::kTooClose: return "too close";
  }
  return "?";
}

HeadIkResult lookAt(const Eigen::Vector3d& point_body, double preferred_tilt_rad) {
  HeadIkResult r;
  const double tlo = lo(ers7::kHeadTilt), thi = hi(ers7::kHeadTilt);
  const double pref = std::isfinite(preferred_tilt_rad) ? clampJoint(ers7::kHeadTilt, preferred_tilt_rad) : thi;
  if (!point_body.allFinite()) {
    r.status = HeadIkStatus::kUnreachable;
    r.angles = clampHead(HeadAngles{pref, 0.0, 0.0});
    r.error_rad = ers7::kPi;
    return r;
  }
  TiltSolution s = solveAtTilt(point_body, pref);
  bool geometric = s.geometric;
  if (!s.feasible) {
    // The feasible sampled tilt nearest the preferred one ...
    double best_tilt = 0.0, best_dist = 1e300;
    for (int i = 0; i <= kTiltSamples; ++i) {
      const double tilt = tlo + (thi - tlo) * i / kTiltSamples;
      const TiltSolution si = solveAtTilt(point_body, tilt);
      geometric = geometric || si.geometric;
      if (si.feasible && std::abs(tilt - pref) < best_dist) {
        best_dist = std::abs(tilt - pref);
        best_tilt = tilt;
        s = si;
      }
    }
    if (s.feasible) {
      // ... then pushed toward it: every sample between is infeasible, so
      // bisect for the boundary of the feasible range.
      const double dir = pref > best_tilt ? 1.0 : -1.0;
      const double spacing = (thi - tlo) / kTiltSamples;
      double good = best_tilt;
      double bad = std::abs(pref - best_tilt) < spacing ? pref : best_tilt + dir * spacing;
      for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (good + bad);
        const TiltSolution sm = solveAtTilt(point_body, mid);
        if (sm.feasible) { good = mid; s = sm; } else { bad = mid; }
      }
    }
  }
  if (s.feasible) {
    r.status = HeadIkStatus::kOk;
    r.angles = s.angles;
  } else {
    r.status = geometric ? HeadIkStatus::kUnreachable : HeadIkStatus::kTooClose;
    r.angles = nearestReachable(point_body);
  }
  r.error_rad = pointingError(r.angles, point_body);
  return r;
}

}  // namespace hakobu::control
