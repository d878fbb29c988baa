// Head kinematics of the ERS-7: where the camera is for given neck tilt, pan
// and head nod, and the head angles that look at a point.
//
// Frames (docs/frames.md): the body frame (x forward, y left, z up, origin
// midway between the shoulders and hips) and the camera frame: origin at the
// optical centre, z the optical axis (out of the lens), x image right, y
// image down.  At tilt = pan = nod = 0 the camera sits at (148.56, 0, 84.9)
// in the body frame looking along body +x with image right = body -y.
// Signs: positive tilt and nod look up, positive pan looks left.  The chain
// (DH table) and the limits are in hal/ers7/robot.h.
//
// Robot-side: no heap, no exceptions.  lookAt() costs a few hundred
// transcendental calls in the worst (unreachable) case; callers should run it
// per head command, not per pixel.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

namespace hakobu::control {

struct HeadAngles {
  double tilt = 0.0;   // neck tilt (rad), positive looks up, -1.309 .. 0
  double pan = 0.0;    // neck pan (rad), positive looks left, -1.536 .. 1.536
  double nod = 0.0;    // head nod (rad), positive looks up, -0.262 .. 0.785
};

// All three angles inside their joint limits, allowing tol_rad outside.
bool headWithinLimits(const HeadAngles& a, double tol_rad = 1e-9);
// Each angle clamped into its joint limits.
HeadAngles clampHead(const HeadAngles& a);

// The camera's pose in the body frame (body_from_camera).
Eigen::Isometry3d bodyFromCamera(const HeadAngles& a);
// The frame after link `link` of the head chain in the body frame: 0 the
// fixed neck base (tilt axis = its z), 1 after tilt (pan axis = z), 2 after
// pan (nod axis = z), 3 after nod, 4 the camera (= bodyFromCamera).  For
// drawing and the simulator; out-of-range links give the camera.
Eigen::Isometry3d bodyFromHeadLink(const HeadAngles& a, int link);

// Angle between the optical axis and the direction from the camera to
// point_body (rad, 0 .. pi): 0 means the point is on the image's principal
// point (cx, cy), in front of the camera.
double pointingError(const HeadAngles& a, const Eigen::Vector3d& point_body);

enum class HeadIkStatus : std::uint8_t {
  kOk,            // angles put the point on the optical axis, in front of the camera
  kUnreachable,   // no angles within the joint limits can; angles = nearest reachable
  kTooClose,      // the point is inside the head (nearer the nod axis than the
                  // camera's 14.6 mm offset, or not in front of the lens for any
                  // angles); angles = nearest reachable
};
const char* headIkStatusName(HeadIkStatus s);

struct HeadIkResult {
  HeadIkStatus status = HeadIkStatus::kUnreachable;
  HeadAngles angles;        // within the joint limits, always
  double error_rad = 0.0;   // pointingError(angles, point): ~0 when kOk
};

// Head angles, within the joint limits, that centre point_body (body frame,
// mm) on the optical axis.  The head has one angle to spare: the neck tilt is
// held at preferred_tilt_rad (clamped into its range) when possible,
// otherwise the feasible tilt nearest to it is used.  When no angles can
// centre the point, the result says why and carries the reachable angles that
// point nearest to it (smallest pointingError, found by search: within about
// 1e-4 rad of the best).
HeadIkResult lookAt(const Eigen::Vector3d& point_body, double preferred_tilt_rad = 0.0);

}  // namespace hakobu::control
