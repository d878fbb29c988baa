#include "tools/sim/world.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tools/sim/mjcf.h"
#include "tools/sim/robot_geometry.h"

namespace hakobu::sim {

World::World(const WorldSpec& spec) : spec_(spec), xml_(makeMjcf(spec)) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "hakobu_world.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml_.size())) != 0) throw std::runtime_error("MuJoCo VFS full");
  int f = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[f], xml_.data(), xml_.size());
  char err[1000] = "";
  m_ = mj_loadXML(name, &vfs, err, sizeof err);
  mj_deleteVFS(&vfs);
  if (!m_) throw std::runtime_error(std::string("MuJoCo rejected the generated model: ") + err);
  d_ = mj_makeData(m_);

  torso_ = mj_name2id(m_, mjOBJ_BODY, "torso");
  box_body_ = mj_name2id(m_, mjOBJ_BODY, "box");
  cam_id_ = mj_name2id(m_, mjOBJ_CAMERA, "head_cam");
  mocap_ = m_->body_mocapid[torso_];
  int occluder = mj_name2id(m_, mjOBJ_BODY, "occluder");
  if (occluder >= 0) occluder_mocap_ = m_->body_mocapid[occluder];
  if (box_body_ >= 0) {
    int j = mj_name2id(m_, mjOBJ_JOINT, "box_free");
    box_qpos_ = m_->jnt_qposadr[j];
    box_qvel_ = m_->jnt_dofadr[j];
  }
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    int id = mj_name2id(m_, mjOBJ_JOINT, ers7::kJoints[j].name);
    if (id < 0) throw std::runtime_error(std::string("model lacks joint ") + ers7::kJoints[j].name);
    joint_qpos_[j] = m_->jnt_qposadr[id];
    joint_qvel_[j] = m_->jnt_dofadr[id];
  }
  // Robot bodies: the torso and everything below it (MuJoCo numbers bodies depth first).
  robot_body_min_ = torso_;
  robot_body_max_ = torso_;
  for (int b = torso_ + 1; b < m_->nbody; ++b) {
    int p = b;
    while (p > 0 && p != torso_) p = m_->body_parentid[p];
    if (p == torso_) robot_body_max_ = b;
  }
  double j0[ers7::kNumJoints] = {};
  for (int i = 0; i < 12; ++i) j0[3 + i] = kDefaultStanceRad[i];
  placeRobot(PlanePose{}, j0);
  mj_forward(m_, d_);
}

World::~World() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void World::placeRobot(const PlanePose& ego, const double joints_rad[ers7::kNumJoints]) {
  Stance st = stanceFor(joints_rad + ers7::kLFRotator);
  robot_ = ego;
  body_height_mm_ = st.height_mm;
  body_pitch_rad_ = st.pitch_rad;
  const double dt = kPhysicsStepS;
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    double q = joints_rad[j];
    d_->qvel[joint_qvel_[j]] = (q - joints_[static_cast<std::size_t>(j)]) / dt;
    d_->qpos[joint_qpos_[j]] = q;
    joints_[static_cast<std::size_t>(j)] = q;
  }
  if (mocap_ >= 0) {
    d_->mocap_pos[3 * mocap_ + 0] = ego.x_mm * 0.001;
    d_->mocap_pos[3 * mocap_ + 1] = ego.y_mm * 0.001;
    d_->mocap_pos[3 * mocap_ + 2] = st.height_mm * 0.001;
    // Yaw about z, then pitch (nose up positive = negative rotation about body y).
    Eigen::Quaterniond q = Eigen::AngleAxisd(ego.theta_rad, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(-st.pitch_rad, Eigen::Vector3d::UnitY());
    d_->mocap_quat[4 * mocap_ + 0] = q.w();
    d_->mocap_quat[4 * mocap_ + 1] = q.x();
    d_->mocap_quat[4 * mocap_ + 2] = q.y();
    d_->mocap_quat[4 * mocap_ + 3] = q.z();
  }
}

void World::track(const PlanePose& ego, double height_mm, double pitch_rad, const double joints_rad[ers7::kNumJoints]) {
  robot_ = ego;
  body_height_mm_ = height_mm;
  body_pitch_rad_ = pitch_rad;
  for (int j = 0; j < ers7::kNumJoints; ++j) joints_[static_cast<std::size_t>(j)] = joints_rad[j];
}

void World::step() {
  // Joints follow their commands exactly in kinematic mode: restore them
  // after the step so contact forces do not bend the robot.
  mj_step(m_, d_);
  if (mocap_ >= 0) {
    for (int j = 0; j < ers7::kNumJoints; ++j) {
      d_->qpos[joint_qpos_[j]] = joints_[static_cast<std::size_t>(j)];
      d_->qvel[joint_qvel_[j]] = 0.0;
    }
  }
}

void World::placeOccluder(double x_mm, double y_mm) {
  if (occluder_mocap_ < 0) return;
  double* p = d_->mocap_pos + 3 * occluder_mocap_;
  p[0] = x_mm * 0.001;
  p[1] = y_mm * 0.001;
  p[2] = 0.0;
}

void World::parkOccluder() {
  if (occluder_mocap_ < 0) return;
  double* p = d_->mocap_pos + 3 * occluder_mocap_;
  p[0] = 0.0;
  p[1] = 0.0;
  p[2] = kOccluderParkedZ;
}

PlanePose World::boxPose() const {
  if (box_qpos_ < 0) return {};
  const double* q = d_->qpos + box_qpos_;
  Eigen::Quaterniond r(q[3], q[4], q[5], q[6]);
  Eigen::Vector3d fx = r * Eigen::Vector3d::UnitX();
  return {q[0] * 1000.0, q[1] * 1000.0, std::atan2(fx.y(), fx.x())};
}

double World::boxTilt() const {
  if (box_qpos_ < 0) return 0;
  const double* q = d_->qpos + box_qpos_;
  Eigen::Quaterniond r(q[3], q[4], q[5], q[6]);
  return std::acos(std::min(1.0, std::max(-1.0, (r * Eigen::Vector3d::UnitZ()).z())));
}

void World::setBoxPose(const PlanePose& p) {
  if (box_qpos_ < 0) return;
  double* q = d_->qpos + box_qpos_;
  q[0] = p.x_mm * 0.001;
  q[1] = p.y_mm * 0.001;
  q[2] = spec_.box.height_mm * 0.0005;
  Eigen::Quaterniond r(Eigen::AngleAxisd(p.theta_rad, Eigen::Vector3d::UnitZ()));
  q[3] = r.w(); q[4] = r.x(); q[5] = r.y(); q[6] = r.z();
  for (int i = 0; i < 6; ++i) d_->qvel[box_qvel_ + i] = 0;
  mj_forward(m_, d_);
}

void World::nudgeBox(double vx_mm_s, double vy_mm_s) {
  if (box_qvel_ < 0) return;
  d_->qvel[box_qvel_ + 0] += vx_mm_s * 0.001;
  d_->qvel[box_qvel_ + 1] += vy_mm_s * 0.001;
}

Eigen::Isometry3d World::bodyInWorld() const {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translate(Eigen::Vector3d(robot_.x_mm, robot_.y_mm, body_height_mm_));
  b.rotate(Eigen::AngleAxisd(robot_.theta_rad, Eigen::Vector3d::UnitZ()));
  b.rotate(Eigen::AngleAxisd(-body_pitch_rad_, Eigen::Vector3d::UnitY()));
  return b;
}

Eigen::Isometry3d World::cameraInWorld() const {
  return bodyInWorld() * cameraInBody(joints_[ers7::kHeadTilt], joints_[ers7::kHeadPan], joints_[ers7::kHeadNod]);
}

int World::robotBoxContacts() const {
  int n = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    int b1 = m_->geom_bodyid[d_->contact[i].geom1], b2 = m_->geom_bodyid[d_->contact[i].geom2];
    bool r1 = b1 >= robot_body_min_ && b1 <= robot_body_max_, r2 = b2 >= robot_body_min_ && b2 <= robot_body_max_;
    if ((r1 && b2 == box_body_) || (r2 && b1 == box_body_)) ++n;
  }
  return n;
}

}  // namespace hakobu::sim
