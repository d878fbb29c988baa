// The MuJoCo world: model, state, and the few things the simulator asks of
// it (host only).  Kinematic mode: the torso is a mocap body placed every
// physics step; the joints are set from the commanded angles, so the free box
// is pushed by real contacts with the trunk, head and legs.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <array>
#include <string>

#include "hal/ers7/robot.h"
#include "tools/sim/world_spec.h"

namespace hakobu::sim {

struct PlanePose {   // a pose on the floor, world frame
  double x_mm = 0, y_mm = 0, theta_rad = 0;
};

class World {
 public:
  explicit World(const WorldSpec& spec);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldSpec& spec() const { return spec_; }
  mjModel* model() { return m_; }
  mjData* data() { return d_; }
  const std::string& mjcf() const { return xml_; }

  // Kinematic mode: place the robot.  `ego` is the egocentric origin on the
  // floor; the body stands on its paws at the height and pitch the leg
  // angles give.  Joint angles in ers7::Joint order (rad).
  void placeRobot(const PlanePose& ego, const double joints_rad[ers7::kNumJoints]);
  // Legged mode: records where the physics put the robot (for robotPose(),
  // bodyInWorld(), cameraInWorld(), joints()); the state is not touched.
  void track(const PlanePose& ego, double height_mm, double pitch_rad, const double joints_rad[ers7::kNumJoints]);
  // The occluder (fault "occlude"): a leg standing on the floor at (x, y)
  // in the world (mm), or parked below the floor out of sight.
  void placeOccluder(double x_mm, double y_mm);
  void parkOccluder();
  // Advances physics by one step (kPhysicsStepS).
  void step();
  double timeS() const { return d_->time; }

  PlanePose robotPose() const { return robot_; }   // egocentric origin, world frame
  double bodyHeightMm() const { return body_height_mm_; }
  double bodyPitchRad() const { return body_pitch_rad_; }
  PlanePose boxPose() const;                     // box centre and heading of its front
  double boxTilt() const;                         // angle of the box's up axis from vertical (rad)
  void setBoxPose(const PlanePose& p);            // teleport (faults: "box nudged")
  void nudgeBox(double vx_mm_s, double vy_mm_s);  // give the box a velocity (faults)
  // Contacts between any robot geom and the box right now (count).
  int robotBoxContacts() const;
  const double* joints() const { return joints_.data(); }
  // The body frame and the DH camera frame (x image right, y image down, z
  // optical axis) in the world, in mm, from the geometry model (not from
  // MuJoCo): what the project's camera model says the camera sees.
  Eigen::Isometry3d bodyInWorld() const;
  Eigen::Isometry3d cameraInWorld() const;

  int cameraId() const { return cam_id_; }

 private:
  WorldSpec spec_;
  std::string xml_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int occluder_mocap_ = -1;
  int torso_ = -1, box_body_ = -1, box_qpos_ = -1, box_qvel_ = -1, cam_id_ = -1, mocap_ = -1;
  int joint_qpos_[ers7::kNumJoints] = {};
  int joint_qvel_[ers7::kNumJoints] = {};
  int robot_body_min_ = 0, robot_body_max_ = 0;   // robot bodies are a contiguous id range
  std::array<double, ers7::kNumJoints> joints_{};
  PlanePose robot_;
  double body_height_mm_ = 0, body_pitch_rad_ = 0;
};

}  // namespace hakobu::sim
