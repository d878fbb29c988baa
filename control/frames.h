// hakobu's coordinate frames and the conversions between any two of them.
// The drawing and the sign conventions: docs/frames.md.
//
//   kCamera      origin at the camera's optical centre; z the optical axis
//                (out of the lens), x image right, y image down.
//   kBody        origin midway between the four shoulder/hip joints; x forward,
//                y left, z up, fixed to the trunk (pitches and rolls with it).
//   kEgocentric  the body origin dropped onto the floor along the floor's
//                normal; x the body's heading projected onto the floor, y left,
//                z up (the floor is z = 0).
//   kWorld       the odometry frame: on the floor (z = 0), z up; the robot's
//                egocentric frame moves in it as odometry says.
//   kObject      object-centric: origin on the floor below the box's centre,
//                x out of the box's front face, y the box's own left, z up
//                (the box's top face is z = its height).
//
// Egocentric, world and object frames share the floor as z = 0 and z up, so
// any two of them differ by a Pose2D; conversions involving camera or body
// are 3-D (Eigen::Isometry3d).  Naming: `a_from_b` maps coordinates in b to
// coordinates in a (`p_a = a_from_b * p_b`) and is b's pose in a.
//
// Robot-side: fixed-size Eigen types only, no heap, no exceptions.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "control/pose2d.h"

namespace hakobu::control {

enum class Frame : std::uint8_t { kCamera, kBody, kEgocentric, kWorld, kObject };
constexpr int kNumFrames = 5;
const char* frameName(Frame f);   // "camera", "body", ... ("?" if out of range)
// True for the floor frames (egocentric, world, object): z = 0 is the floor.
constexpr bool isPlanar(Frame f) {
  return f == Frame::kEgocentric || f == Frame::kWorld || f == Frame::kObject;
}

// The transform from the body frame to the egocentric frame for a body whose
// origin is height_mm above the floor, pitched nose-up by pitch_rad and
// rolled left-side-up by roll_rad (rotation Ry(-pitch) * Rx(roll), yaw 0).
// control/leg_kinematics.h computes these from the legs.
Eigen::Isometry3d egoFromBody(double height_mm, double pitch_rad, double roll_rad);

// One consistent snapshot of the frames (e.g. at a camera frame's exposure).
// Identity by default: camera at the body origin, body on the floor, robot
// and object at the world origin.
struct FrameSet {
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();  // head kinematics
  Eigen::Isometry3d ego_from_body = Eigen::Isometry3d::Identity();     // leg kinematics
  Pose2D world_from_ego;      // the robot's pose from odometry
  Pose2D world_from_object;   // the box's pose (centre, orientation) in the world

  // The transform taking coordinates in `from` to coordinates in `to`.
  Eigen::Isometry3d transform(Frame to, Frame from) const;
  // A point given in `from`, expressed in `to`.
  Eigen::Vector3d convert(const Eigen::Vector3d& p, Frame from, Frame to) const;
  // A direction (rotation only) given in `from`, expressed in `to`.
  Eigen::Vector3d convertDirection(const Eigen::Vector3d& v, Frame from, Frame to) const;
  // The planar transform between two floor frames; false (and *out untouched)
  // if either frame is not planar.
  bool planar(Frame to, Frame from, Pose2D* out) const;
  // A floor point (x, y) given in one floor frame, in another; false if
  // either frame is not planar.
  bool convert2d(const Eigen::Vector2d& p, Frame from, Frame to, Eigen::Vector2d* out) const;

 private:
  Eigen::Isometry3d worldFrom(Frame f) const;
  bool worldFrom2d(Frame f, Pose2D* out) const;
};

}  // namespace hakobu::control
