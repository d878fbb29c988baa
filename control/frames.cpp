#include "control/frames.h"

namespace hakobu::control {

const char* frameName(Frame f) {
  switch (f) {
    case Frame::kCamera: return "camera";
    case Frame::kBody: return "body";
    case Frame::kEgocentric: return "egocentric";
    case Frame::kWorld: return "world";
    case Frame::kObject: return "object";
  }
  return "?";
}

Eigen::Isometry3d egoFromBody(double height_mm, double pitch_rad, double roll_rad) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.0, 0.0, height_mm);
  return t;
}

Eigen::Isometry3d FrameSet::worldFrom(Frame f) const {
  const Eigen::Isometry3d world_from_ego3 = world_from_ego.toIsometry3d();
  switch (f) {
    case Frame::kCamera: return world_from_ego3 * ego_from_body * body_from_camera;
    case Frame::kBody: return world_from_ego3 * ego_from_body;
    case Frame::kEgocentric: return world_from_ego3;
    case Frame::kWorld: return Eigen::Isometry3d::Identity();
    case Frame::kObject: return world_from_object.toIsometry3d();
  }
  return Eigen::Isometry3d::Identity();
}

Eigen::Isometry3d FrameSet::transform(Frame to, Frame from) const {
  if (to == from) return Eigen::Isometry3d::Identity();
  // Short paths first: fewer products, less rounding on the common cases.
  if (to == Frame::kBody && from == Frame::kCamera) return body_from_camera;
  if (to == Frame::kCamera && from == Frame::kBody) return body_from_camera.inverse();
  if (to == Frame::kEgocentric && from == Frame::kBody) return ego_from_body;
  if (to == Frame::kBody && from == Frame::kEgocentric) return ego_from_body.inverse();
  if (to == Frame::kEgocentric && from == Frame::kCamera) return ego_from_body * body_from_camera;
  if (to == Frame::kCamera && from == Frame::kEgocentric)
    return (ego_from_body * body_from_camera).inverse();
  return worldFrom(to).inverse() * worldFrom(from);
}

Eigen::Vector3d FrameSet::convert(const Eigen::Vector3d& p, Frame from, Frame to) const {
  return transform(to, from) * p;
}

Eigen::Vector3d FrameSet::convertDirection(const Eigen::Vector3d& v, Frame from,
                                           Frame to) const {
  return transform(to, from).linear() * v;
}

bool FrameSet::worldFrom2d(Frame f, Pose2D* out) const {
  switch (f) {
    case Frame::kEgocentric: *out = world_from_ego; return true;
    case Frame::kWorld: *out = Pose2D(); return true;
    case Frame::kObject: *out = world_from_object; return true;
    default: return false;
  }
}

bool FrameSet::planar(Frame to, Frame from, Pose2D* out) const {
  Pose2D world_from_to, world_from_from;
  if (!worldFrom2d(to, &world_from_to) || !worldFrom2d(from, &world_from_from)) return false;
  *out = world_from_to.inverse() * world_from_from;
  return true;
}

bool FrameSet::convert2d(const Eigen::Vector2d& p, Frame from, Frame to,
                         Eigen::Vector2d* out) const {
  Pose2D t;
  if (!planar(to, from, &t)) return false;
  *out = t * p;
  return true;
}

}  // namespace hakobu::control
