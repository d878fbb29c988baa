// ERS-7 forward kinematics from the DH tables in hal/ers7/robot.h, for the
// simulator's model generation, leg animation and stance (host only).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "hal/ers7/robot.h"

namespace hakobu::sim {

using Pose3 = Eigen::Isometry3d;   // lengths in mm

// One standard DH link: Rz(theta + q) Tz(d) Tx(a) Rx(alpha).
Pose3 dhTransform(const ers7::DHLink& l, double q = 0.0);

// Frames of the head chain in the body frame: [0] after the fixed link (tilt
// axis), [1] tilt, [2] pan, [3] nod, [4] camera (z the optical axis).
std::array<Pose3, 5> headFrames(double tilt, double pan, double nod);
inline Pose3 cameraInBody(double tilt, double pan, double nod) { return headFrames(tilt, pan, nod)[4]; }

// Frames of one leg in the body frame: [0] fixed (shoulder), [1] rotator,
// [2] elevator (knee), [3] knee link end (paw contact point).
std::array<Pose3, 4> legFrames(ers7::Leg leg, const double q[3]);

// How the body stands on its paws for these leg angles (all 12, ers7 leg
// order): height of the body origin above the floor and pitch (nose up
// positive), taking the lowest front and the lowest rear paw as the
// contacts, and the x offset of the egocentric origin is zero by definition.
struct Stance {
  double height_mm;
  double pitch_rad;
};
Stance stanceFor(const double legs_rad[12]);

// The default standing posture the simulator and the importers assume when
// nothing else is known (rotator, elevator, knee per leg, radians).
extern const double kDefaultStanceRad[12];

// Pinhole + radial-tangential model at 208x160 with hakobu's pixel
// convention (origin at the top-left pixel's corner).  Normalised
// coordinates are x = X/Z, y = Y/Z in the camera frame (x image right,
// y image down, z optical axis).
Eigen::Vector2d distortNormalised(const Eigen::Vector2d& n);
Eigen::Vector2d undistortNormalised(const Eigen::Vector2d& d);
Eigen::Vector2d normalisedToPixel(const Eigen::Vector2d& n);   // distorts
Eigen::Vector2d pixelToNormalised(const Eigen::Vector2d& px);  // undistorts

// Camera-frame axes in terms of the DH camera frame: which DH axis is image
// right and which is image down (checked in the tests against robot.h's words).
Eigen::Matrix3d imageAxesInDhCamera();

}  // namespace hakobu::sim
