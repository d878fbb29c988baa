// The simulator's view of the ERS-7 geometry.  All kinematics and camera
// formulas are the project's own (control/head_kinematics.h,
// control/leg_kinematics.h, control/dh.h, vision/camera_model.h); this file
// only adds what the simulator needs on top: the stance it stands the body
// in and the default posture (host only).
#pragma once

#include <Eigen/Geometry>

#include "control/dh.h"
#include "control/head_kinematics.h"
#include "hal/ers7/robot.h"
#include "vision/camera_model.h"

namespace hakobu::sim {

using Pose3 = Eigen::Isometry3d;   // lengths in mm
using control::dhTransform;        // one standard DH link (MJCF generation)

// The camera's pose in the body frame (control::bodyFromCamera): z the
// optical axis, x image right, y image down.
inline Pose3 cameraInBody(double tilt, double pan, double nod) {
  return control::bodyFromCamera(control::HeadAngles{tilt, pan, nod});
}

// The ERS-7 camera model at 208x160 (vision::CameraModel, hakobu's pixel
// convention: origin at the top-left pixel's corner).
const vision::CameraModel& cameraModel();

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

}  // namespace hakobu::sim
