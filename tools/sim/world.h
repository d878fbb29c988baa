// The MuJoCo world: model, state, and the few things the simulator asks of
// it (host only).  Kinematic mode: the torso (a free joint) and the joints
// are placed every physics step at the commanded pose and angles, with the
// velocities that motion has, so the free box is pushed by real contacts
// with the trunk, head and legs and moves with what pushes it (docs/sim.md,
// "Contact").
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "hal/ers7/robot.h"
#include "tools/sim/world_spec.h"

namespace hakobu::sim {

struct PlanePose {   // a pose on the floor, world frame
  double x_mm = 0, y_mm = 0, theta_rad = 0;
};

// Kinematic mode: faster placements than these are teleports (faults,
// the first placement), not motion.  The ERS-7 walks at most 0.3 m/s and
// its joints turn at most 10 rad/s.
constexpr double kTeleportMmPerS = 1000.0;
constexpr double kTeleportRadPerS = 20.0;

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
  // angles give.  Joint angles in ers7::Joint order (rad).  Called once per
  // physics step: the velocities for the next step are the change since the
  // previous placement over one step (a jump faster than kTeleportMmPerS or
  // kTeleportRadPerS is a teleport and carries no velocity).
  void placeRobot(const PlanePose& ego, const double joints_rad[ers7::kNumJoints]);
  // Legged mode: records where the physics put the robot (for robotPose(),
  // bodyInWorld(), cameraInWorld(), joints()); the state is not touched.
  void track(const PlanePose& ego, double height_mm, double pitch_rad, const double joints_rad[ers7::kNumJoints]);
  // The occluder (fault "occlude"): a leg standing on the floor at (x, y)
  // in the world (mm), or parked below the floor out of sight.
  void placeOccluder(double x_mm, double y_mm);
  void parkOccluder();
  // Advances physics by one step (kPhysicsStepS).  Kinematic mode: the
  // robot stays where it was placed; a step in which the box's contacts
  // would load a joint beyond ers7::kServoStallTorqueNm is taken again with
  // the parts that joint moves passing through the box, which feels their
  // contact forces scaled to the stall torque instead.
  void step();
  double timeS() const { return d_->time; }

  PlanePose robotPose() const { return robot_; }   // egocentric origin, world frame
  double bodyHeightMm() const { return body_height_mm_; }
  double bodyPitchRad() const { return body_pitch_rad_; }
  PlanePose boxPose() const;                     // box centre and heading of its front
  double boxTilt() const;                         // angle of the box's up axis from vertical (rad)
  void setBoxPose(const PlanePose& p);            // teleport (faults: "box nudged")
  void nudgeBox(double vx_mm_s, double vy_mm_s);  // give the box a velocity (faults)
  // Contacts between any robot geom and the box right now (count; a
  // stalled part's contacts count, see step()).
  int robotBoxContacts() const;
  struct ContactStats {
    long stalled_steps = 0;   // kinematic mode: steps in which a servo stalled against the box
  };
  const ContactStats& contactStats() const { return stats_; }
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
  int torso_ = -1, box_body_ = -1, box_qpos_ = -1, box_qvel_ = -1, cam_id_ = -1;
  int torso_qpos_ = -1, torso_qvel_ = -1;   // kinematic mode's free joint (-1 in legged mode)
  double torso_set_[7] = {};                // its placed position (m) and orientation
  int joint_id_[ers7::kNumJoints] = {};
  int joint_qpos_[ers7::kNumJoints] = {};
  int joint_qvel_[ers7::kNumJoints] = {};
  int robot_body_min_ = 0, robot_body_max_ = 0;   // robot bodies are a contiguous id range
  std::array<double, ers7::kNumJoints> joints_{};
  // Kinematic mode's servo bound (step()).
  struct ContactForce {
    int geom, body;
    Eigen::Vector3d on_box, at;   // N and m, world frame
    bool separating;
  };
  bool boundServoLoads();
  bool bodyMovedBy(int body, int joint) const;
  std::vector<double> saved_qpos_, saved_qvel_, saved_warm_, jac_;
  std::vector<int> saved_contype_, stalled_geoms_;
  std::vector<ContactForce> contact_force_;
  int stalled_contacts_ = 0;
  ContactStats stats_;
  PlanePose robot_;
  double body_height_mm_ = 0, body_pitch_rad_ = 0;
};

}  // namespace hakobu::sim
