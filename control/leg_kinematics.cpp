#include "control/leg_kinematics.h"

#include <algorithm>
#include <cmath>

#include "control/dh.h"
#include "control/frames.h"
#include "control/pose2d.h"

namespace hakobu::control {
namespace {

using ers7::kLegChains;
using ers7::Leg;
using ers7::legJoint;

constexpr double kExactTolMm = 1e-6;   // an IK candidate counts as exact within this
constexpr double kLimitTol = 1e-9;     // rad

static_assert(kLegChains[0].joints[0].a == 0.0 && kLegChains[1].joints[0].a == 0.0 &&
                  kLegChains[2].joints[0].a == 0.0 && kLegChains[3].joints[0].a == 0.0,
              "legIk assumes the rotator link has no a offset");

double lo(Leg leg, int j) { return ers7::kJoints[legJoint(leg, j)].min_rad; }
double hi(Leg leg, int j) { return ers7::kJoints[legJoint(leg, j)].max_rad; }
double& at(LegAngles& a, int j) { return j == 0 ? a.rotator : j == 1 ? a.elevator : a.knee; }
double at(const LegAngles& a, int j) { return j == 0 ? a.rotator : j == 1 ? a.elevator : a.knee; }

double jointDistance(const LegAngles& a, const LegAngles& b) {
  double s = 0.0;
  for (int j = 0; j < 3; ++j) s += (at(a, j) - at(b, j)) * (at(a, j) - at(b, j));
  return s;
}

// Up to four exact solutions; returns how many were written.  `stretch`
// replaces an out-of-reach point by the nearest distance the knee allows (used
// to seed the search for the nearest reachable pose).
int solveCandidates(Leg leg, const Eigen::Vector3d& p_body, bool stretch, LegAngles out[4]) {
  const ers7::LegChain& ch = kLegChains[leg];
  const ers7::DHLink& l1 = ch.joints[0];
  const ers7::DHLink& l2 = ch.joints[1];
  const ers7::DHLink& l3 = ch.joints[2];
  const Eigen::Vector3d p0 = dhTransform(ch.fixed).inverse() * p_body;
  Eigen::Vector3d r = p0 - Eigen::Vector3d(0.0, 0.0, l1.d);   // from the shoulder (axes' crossing)
  const double ca2 = std::cos(l2.alpha), sa2 = std::sin(l2.alpha);
  const double ca1 = std::cos(l1.alpha), sa1 = std::sin(l1.alpha);
  // Knee: |r|^2 = K + 2 a3 (a2 cos phi3 + d2 sin(alpha2) sin phi3).
  const double k = l2.a * l2.a + l3.a * l3.a + l2.d * l2.d + l3.d * l3.d + 2.0 * l2.d * l3.d * ca2;
  const double ra = l2.a, rb = l2.d * sa2;
  const double rr = std::hypot(ra, rb);
  const double beta = std::atan2(rb, ra);
  double c = (r.squaredNorm() - k) / (2.0 * l3.a * rr);
  if (std::abs(c) > 1.0) {
    if (!stretch) return 0;
    c = c > 0.0 ? 1.0 : -1.0;
  }
  const double dphi = std::acos(std::min(1.0, std::max(-1.0, c)));
  int n = 0;
  for (int ks = 0; ks < 2; ++ks) {
    const double phi3 = beta + (ks == 0 ? dphi : -dphi);
    const double c3 = std::cos(phi3), s3 = std::sin(phi3);
    const Eigen::Vector3d u(l2.a + l3.a * c3, l3.a * s3 * ca2 - l3.d * sa2,
                            l2.d + l3.a * s3 * sa2 + l3.d * ca2);
    Eigen::Vector3d rs = r;
    if (stretch && r.norm() > 1e-9) rs = r * (u.norm() / r.norm());
    // Elevator: the body-lateral component fixes phi2 (two mirror solutions).
    const double wy = (rs.z() - u.z() * ca1) / sa1;
    const double rho = std::hypot(u.x(), u.y());
    if (rho < 1e-12) continue;
    double sn = wy / rho;
    if (std::abs(sn) > 1.0) {
      if (!stretch) continue;
      sn = sn > 0.0 ? 1.0 : -1.0;
    }
    const double gamma = std::atan2(u.y(), u.x());
    const double as = std::asin(sn);
    for (int es = 0; es < 2; ++es) {
      const double phi2 = (es == 0 ? as : ers7::kPi - as) - gamma;
      const double c2 = std::cos(phi2), s2 = std::sin(phi2);
      const double wx = u.x() * c2 - u.y() * s2;
      const double wyr = u.x() * s2 + u.y() * c2;
      // Rotator: turns (wx, wy cos a1 - wz sin a1) onto r's x-y direction.
      const double phi1 = std::atan2(rs.y(), rs.x()) - std::atan2(wyr * ca1 - u.z() * sa1, wx);
      LegAngles a;
      a.rotator = normalizeAngle(phi1 - l1.theta);
      a.elevator = normalizeAngle(phi2 - l2.theta);
      a.knee = normalizeAngle(phi3 - l3.theta);
      out[n++] = a;
    }
    if (dphi == 0.0) break;   // both knee branches coincide
  }
  return n;
}

// Reachable angles with the paw nearest p: the best of the seeds and a coarse
// grid over the limit box, refined by a pattern search inside the limits.
LegAngles nearestReachable(Leg leg, const Eigen::Vector3d& p, const LegAngles* seeds, int num_seeds) {
  LegAngles best;
  double best_err = 1e300;
  auto consider = [&](const LegAngles& a) {
    const LegAngles s = clampLeg(leg, a);
    const double e = (pawInBody(leg, s) - p).norm();
    if (e < best_err) { best_err = e; best = s; }
  };
  for (int i = 0; i < num_seeds; ++i) consider(seeds[i]);
  constexpr int kGrid = 4;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j)
      for (int k = 0; k < kGrid; ++k) {
        const double f[3] = {(i + 0.5) / kGrid, (j + 0.5) / kGrid, (k + 0.5) / kGrid};
        LegAngles a;
        for (int q = 0; q < 3; ++q) at(a, q) = lo(leg, q) + (hi(leg, q) - lo(leg, q)) * f[q];
        consider(a);
      }
  double step = 0.1;
  for (int iter = 0; iter < 600 && step > 1e-7; ++iter) {
    bool improved = false;
    for (int j = 0; j < 3; ++j) {
      for (int sign = -1; sign <= 1; sign += 2) {
        LegAngles c = best;
        at(c, j) = std::min(std::max(at(c, j) + sign * step, lo(leg, j)), hi(leg, j));
        const double e = (pawInBody(leg, c) - p).norm();
        if (e < best_err) { best_err = e; best = c; improved = true; }
      }
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

// The knee angle at which the leg is straightest (paw farthest from the
// shoulder): the boundary between the two knee branches.
double straightKnee(Leg leg) {
  const ers7::LegChain& ch = kLegChains[leg];
  return std::atan2(ch.joints[1].d * std::sin(ch.joints[1].alpha), ch.joints[1].a) - ch.joints[2].theta;
}

// Barycentric coordinates of the body origin, seen from above (body x-y),
// in triangle abc; returns the smallest of the three (>= 0 inside).
double minBarycentricOfOrigin(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>(), c2 = c.head<2>();
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double area = cross(b2 - a2, c2 - a2);
  if (std::abs(area) < 1e-9) return -1e300;
  const double wa = cross(c2 - b2, -b2) / area;
  const double wb = cross(a2 - c2, -c2) / area;
  return std::min(wa, std::min(wb, 1.0 - wa - wb));
}

}  // namespace

bool legWithinLimits(Leg leg, const LegAngles& a, double tol_rad) {
  for (int j = 0; j < 3; ++j) {
    if (!(at(a, j) >= lo(leg, j) - tol_rad && at(a, j) <= hi(leg, j) + tol_rad)) return false;
  }
  return true;
}

LegAngles clampLeg(Leg leg, const LegAngles& a) {
  LegAngles c;
  for (int j = 0; j < 3; ++j) at(c, j) = std::min(std::max(at(a, j), lo(leg, j)), hi(leg, j));
  return c;
}

Eigen::Isometry3d bodyFromLegLink(Leg leg, const LegAngles& a, int link) {
  const ers7::LegChain& ch = kLegChains[leg];
  Eigen::Isometry3d t = dhTransform(ch.fixed);
  for (int j = 0; j < 3 && j < link; ++j) t = t * dhTransform(ch.joints[j], at(a, j));
  return t;
}

Eigen::Vector3d pawInBody(Leg leg, const LegAngles& a) {
  return bodyFromLegLink(leg, a, 3).translation();
}

const char* legIkStatusName(LegIkStatus s) {
  switch (s) {
    case LegIkStatus::kOk: return "ok";
    case LegIkStatus::kOutOfReach: return "out of reach";
    case LegIkStatus::kJointLimits: return "outside joint limits";
  }
  return "?";
}

static LegIkResult solveLeg(Leg leg, const Eigen::Vector3d& paw_body, const LegAngles* seed_or_null) {
  LegIkResult r;
  const LegAngles seed = seed_or_null ? *seed_or_null : LegAngles{};
  const double straight = straightKnee(leg);
  if (!paw_body.allFinite()) {
    r.status = LegIkStatus::kOutOfReach;
    r.angles = clampLeg(leg, seed);
    r.error_mm = 1e300;
    return r;
  }
  LegAngles cand[4];
  const int n = solveCandidates(leg, paw_body, false, cand);
  int exact = 0;
  double best = 1e300;
  for (int i = 0; i < n; ++i) {
    if ((pawInBody(leg, cand[i]) - paw_body).norm() > kExactTolMm) continue;
    ++exact;
    if (!legWithinLimits(leg, cand[i], kLimitTol)) continue;
    // Without a seed: the bent-knee branch first, then nearest the zero pose.
    const double branch = (!seed_or_null && cand[i].knee < straight - kLimitTol) ? 1e6 : 0.0;
    const double d = branch + jointDistance(cand[i], seed);
    if (d < best) { best = d; r.angles = clampLeg(leg, cand[i]); r.status = LegIkStatus::kOk; }
  }
  if (r.status != LegIkStatus::kOk) {
    r.status = exact > 0 ? LegIkStatus::kJointLimits : LegIkStatus::kOutOfReach;
    LegAngles seeds[9];
    int ns = 0;
    seeds[ns++] = seed;
    for (int i = 0; i < n; ++i) seeds[ns++] = cand[i];
    const int first_stretched = ns;
    if (n == 0) ns += solveCandidates(leg, paw_body, true, seeds + ns);
    // Out of reach by distance alone: the reachable paw positions lie between
    // two spheres about the shoulder, so a stretched (or folded) pose within
    // the limits whose paw lies on the shoulder-to-point line is the nearest.
    const Eigen::Vector3d shoulder = bodyFromLegLink(leg, LegAngles{}, 1).translation();
    const Eigen::Vector3d dir = paw_body - shoulder;
    double best_radial = 1e300;
    for (int i = first_stretched; i < ns; ++i) {
      if (!legWithinLimits(leg, seeds[i], kLimitTol) || !(dir.norm() > 1e-6)) continue;
      const Eigen::Vector3d q = pawInBody(leg, seeds[i]) - shoulder;
      if (q.cross(dir).norm() > 1e-9 * q.norm() * dir.norm() || q.dot(dir) <= 0.0) continue;
      const double d = jointDistance(seeds[i], seed);
      if (d < best_radial) { best_radial = d; r.angles = clampLeg(leg, seeds[i]); }
    }
    if (best_radial == 1e300) r.angles = nearestReachable(leg, paw_body, seeds, ns);
  }
  r.error_mm = (pawInBody(leg, r.angles) - paw_body).norm();
  return r;
}

LegIkResult legIk(Leg leg, const Eigen::Vector3d& paw_body) { return solveLeg(leg, paw_body, nullptr); }

LegIkResult legIk(Leg leg, const Eigen::Vector3d& paw_body, const LegAngles& seed) {
  return solveLeg(leg, paw_body, &seed);
}

LegSet LegSet::fromJoints(const double joints_rad[ers7::kNumJoints]) {
  LegSet s;
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    const Leg leg = static_cast<Leg>(l);
    for (int j = 0; j < 3; ++j) at(s.legs[l], j) = joints_rad[legJoint(leg, j)];
  }
  return s;
}

const char* postureStatusName(PostureStatus s) {
  switch (s) {
    case PostureStatus::kOk: return "ok";
    case PostureStatus::kTooFewContacts: return "fewer than three feet in contact";
    case PostureStatus::kDegenerate: return "feet in contact are collinear";
  }
  return "?";
}

BodyPosture bodyPosture(const LegSet& legs, std::uint8_t contact_mask) {
  BodyPosture p;
  int idx[ers7::kNumLegs];
  int count = 0;
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    p.paws_body[l] = pawInBody(static_cast<Leg>(l), legs.legs[l]);
    if (contact_mask & (1u << l)) idx[count++] = l;
  }
  if (count < 3) {
    p.status = PostureStatus::kTooFewContacts;
    return p;
  }
  // Triples of contact feet; with four, each leaves one foot out.
  constexpr int kTriples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  const int num_triples = count == 3 ? 1 : 4;
  bool found = false;
  double best_score = -1e300;
  for (int t = 0; t < num_triples; ++t) {
    const Eigen::Vector3d& a = p.paws_body[idx[kTriples[t][0]]];
    const Eigen::Vector3d& b = p.paws_body[idx[kTriples[t][1]]];
    const Eigen::Vector3d& c = p.paws_body[idx[kTriples[t][2]]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double scale = std::max((b - a).squaredNorm(), (c - a).squaredNorm());
    if (!(n.norm() > 1e-6 * scale)) continue;   // collinear
    n.normalize();
    if (n.dot(-a) < 0.0) n = -n;                 // point toward the body origin: up
    if (count == 4) {
      const int other = 6 - kTriples[t][0] - kTriples[t][1] - kTriples[t][2];
      if (n.dot(p.paws_body[idx[other]] - a) < -1e-6) continue;   // 4th foot below: not a support plane
    }
    const double h = n.dot(-a);
    const double score = minBarycentricOfOrigin(a, b, c);
    if (score > best_score) {
      best_score = score;
      found = true;
      p.ground_normal_body = n;
      p.height_mm = h;
      p.support_mask = static_cast<std::uint8_t>((1u << idx[kTriples[t][0]]) | (1u << idx[kTriples[t][1]]) |
                                                 (1u << idx[kTriples[t][2]]));
    }
  }
  if (!found) {
    p.status = PostureStatus::kDegenerate;
    p.ground_normal_body = Eigen::Vector3d::UnitZ();
    p.height_mm = 0.0;
    return p;
  }
  const Eigen::Vector3d& n = p.ground_normal_body;
  for (int i = 0; i < count; ++i) {   // other contact feet on the same plane (within 1e-6 mm)
    if (std::abs(n.dot(p.paws_body[idx[i]]) + p.height_mm) <= 1e-6) p.support_mask |= 1u << idx[i];
  }
  p.pitch_rad = std::asin(std::min(1.0, std::max(-1.0, n.x())));
  p.roll_rad = std::atan2(n.y(), n.z());
  p.status = PostureStatus::kOk;
  return p;
}

Eigen::Isometry3d egoFromBody(const BodyPosture& p) {
  return egoFromBody(p.height_mm, p.pitch_rad, p.roll_rad);
}

}  // namespace hakobu::control
