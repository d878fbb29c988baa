#include "vision/target_project.h"

#include <cmath>

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "control/leg_kinematics.h"
#include "hal/ers7/robot.h"

namespace hakobu::vision {

namespace {

constexpr double kBorderStripPx = 4;    // the strip along the image border scraps live in
constexpr double kShortScrapPx = 20;    // ... and how short a scrap with no real end is
constexpr double kCornerLinePx = 60;    // a piece with both ends on the border this long crosses the corner: a line

bool nearBorder(const Eigen::Vector2d& p) {
  return p.x() < kBorderStripPx || p.y() < kBorderStripPx || p.x() > ers7::kImageWidth - kBorderStripPx ||
         p.y() > ers7::kImageHeight - kBorderStripPx;
}

}  // namespace

Eigen::Isometry3d CameraProjector::egoFromCamera(const msg::LineSet& l) {
  control::HeadAngles h;
  h.tilt = l.head_urad[0] * 1e-6;
  h.pan = l.head_urad[1] * 1e-6;
  h.nod = l.head_urad[2] * 1e-6;
  double joints[ers7::kNumJoints] = {};
  for (std::size_t j = 0; j < ers7::kNumLegs * ers7::kJointsPerLeg; ++j) {
    joints[ers7::kLFRotator + j] = l.leg_urad[j] * 1e-6;
  }
  control::BodyPosture p = control::bodyPosture(control::LegSet::fromJoints(joints));
  if (p.status != control::PostureStatus::kOk) {
    const double zero[ers7::kNumJoints] = {};
    p = control::bodyPosture(control::LegSet::fromJoints(zero));   // the zero stance
  }
  return control::egoFromBody(p) * control::bodyFromCamera(h);
}

int CameraProjector::projectLines(const msg::LineSet& l, const RoleTable& roles, float top_mm,
                             PlaneView* out) const {
  const Eigen::Isometry3d ego_from_cam = egoFromCamera(l);
  int added = 0;
  const std::uint32_t n = l.num_segments < msg::LineSet::kMaxSegments ? l.num_segments
                                                                       : msg::LineSet::kMaxSegments;
  for (std::uint32_t i = 0; i < n; ++i) {
    const msg::LineSegment& s = l.segments[i];
    const LineRole role = roles.of(s.color);
    if (role == LineRole::kNone) continue;
    const Eigen::Vector2d ua(s.x1_q8 / 256.0, s.y1_q8 / 256.0), ub(s.x2_q8 / 256.0, s.y2_q8 / 256.0);
    // A scrap in the border strip (lying along it, or a short piece with no
    // real end reaching into it) is not a line: the corners' colour shift
    // and vignetting make such scraps, and projected they reach far and
    // wide.  A line that crosses the image's corner (both ends on the
    // border, its middle inside) is a line: a box near the image corner.
    const bool near_a = nearBorder(ua), near_b = nearBorder(ub);
    const bool no_end = !(s.flags & msg::LineSegment::kValid1) && !(s.flags & msg::LineSegment::kValid2);
    const bool short_piece = (ub - ua).norm() < kShortScrapPx;
    if (near_a && near_b && ((ub - ua).norm() < kCornerLinePx || nearBorder(0.5 * (ua + ub)))) continue;
    if ((near_a || near_b) && no_end && short_piece) continue;
    const PlaneSegment p = camera_.projectSegmentToPlane(ego_from_cam, ua, ub, top_mm);
    if (p.status != ProjectStatus::kOk) continue;
    const double sigma_px = std::fmax(pixel_sigma_, s.residual_q8 / 256.0);
    auto sigmaAt = [&](double t) {
      const Eigen::Vector2d uv = ua + t * (ub - ua);
      const PlaneUncertainty u = camera_.planeUncertainty(ego_from_cam, uv, top_mm);
      return static_cast<float>(u.status == ProjectStatus::kOk ? u.max_mm_per_px * sigma_px : 100.0);
    };
    PlaneLine line;
    line.a = {static_cast<float>(p.a.x()), static_cast<float>(p.a.y())};
    line.b = {static_cast<float>(p.b.x()), static_cast<float>(p.b.y())};
    line.valid_a = (s.flags & msg::LineSegment::kValid1) && !p.clipped_a;
    line.valid_b = (s.flags & msg::LineSegment::kValid2) && !p.clipped_b;
    line.sigma_a_mm = sigmaAt(p.t_a);
    line.sigma_b_mm = sigmaAt(p.t_b);
    if (s.width_q8 > 0 && (ub - ua).norm() > 0.0) {
      const Eigen::Vector2d mid = 0.5 * (ua + ub), d = (ub - ua).normalized();
      const Eigen::Vector2d across = 0.5 * (s.width_q8 / 256.0) * Eigen::Vector2d(-d.y(), d.x());
      const PlanePoint w1 = camera_.projectToPlane(ego_from_cam, mid - across, top_mm);
      const PlanePoint w2 = camera_.projectToPlane(ego_from_cam, mid + across, top_mm);
      if (w1.status == ProjectStatus::kOk && w2.status == ProjectStatus::kOk)
        line.width_mm = static_cast<float>((w2.point - w1.point).head<2>().norm());
    }
    if (out->add(role, line)) ++added;
  }
  return added;
}

}  // namespace hakobu::vision
