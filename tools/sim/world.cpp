#include "tools/sim/world.h"

#include <algorithm>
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
  const int tk = mj_name2id(m_, mjOBJ_JOINT, "torso_kinematic");
  if (tk >= 0) {
    torso_qpos_ = m_->jnt_qposadr[tk];
    torso_qvel_ = m_->jnt_dofadr[tk];
  }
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
    joint_id_[j] = id;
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
  saved_qpos_.resize(static_cast<std::size_t>(m_->nq));
  saved_qvel_.resize(static_cast<std::size_t>(m_->nv));
  saved_warm_.resize(static_cast<std::size_t>(m_->nv));
  jac_.resize(static_cast<std::size_t>(3 * m_->nv));
  saved_contype_.assign(m_->geom_contype, m_->geom_contype + m_->ngeom);
  torso_set_[2] = -10.0;   // the first placement is a teleport
  torso_set_[3] = 1.0;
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
  const bool kinematic = torso_qpos_ >= 0;
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    double q = joints_rad[j];
    double w = (q - joints_[static_cast<std::size_t>(j)]) / dt;
    if (kinematic && std::abs(w) > kTeleportRadPerS) w = 0;   // (legged mode: as it always was)
    d_->qvel[joint_qvel_[j]] = w;
    d_->qpos[joint_qpos_[j]] = q;
    joints_[static_cast<std::size_t>(j)] = q;
  }
  if (!kinematic) return;
  // Yaw about z, then pitch (nose up positive = negative rotation about body y).
  const Eigen::Quaterniond q = Eigen::AngleAxisd(ego.theta_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-st.pitch_rad, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d p(ego.x_mm * 0.001, ego.y_mm * 0.001, st.height_mm * 0.001);
  const Eigen::Vector3d p0(torso_set_[0], torso_set_[1], torso_set_[2]);
  const Eigen::Quaterniond q0(torso_set_[3], torso_set_[4], torso_set_[5], torso_set_[6]);
  // Linear velocity in the world frame, angular in the body's own (MuJoCo's
  // free joint convention).
  Eigen::Vector3d v = (p - p0) / dt;
  const Eigen::AngleAxisd turn(q0.conjugate() * q);
  Eigen::Vector3d omega = turn.axis() * (turn.angle() / dt);
  if (v.norm() * 1000.0 > kTeleportMmPerS || omega.norm() > kTeleportRadPerS) {
    v.setZero();
    omega.setZero();
  }
  const double set[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 7; ++i) torso_set_[i] = d_->qpos[torso_qpos_ + i] = set[i];
  for (int i = 0; i < 3; ++i) {
    d_->qvel[torso_qvel_ + i] = v[i];
    d_->qvel[torso_qvel_ + 3 + i] = omega[i];
  }
}

void World::track(const PlanePose& ego, double height_mm, double pitch_rad, const double joints_rad[ers7::kNumJoints]) {
  robot_ = ego;
  body_height_mm_ = height_mm;
  body_pitch_rad_ = pitch_rad;
  for (int j = 0; j < ers7::kNumJoints; ++j) joints_[static_cast<std::size_t>(j)] = joints_rad[j];
}

void World::step() {
  if (torso_qpos_ < 0) {   // legged mode
    mj_step(m_, d_);
    return;
  }
  // Kinematic mode.  A step whose contacts would load a joint beyond its
  // servo's stall torque is taken again with the parts beyond that joint
  // passing through the box, which instead feels their contact forces
  // scaled down to the stall torque (a stalled servo pushes with that
  // much; the commanded motion stays exact).
  std::copy(d_->qpos, d_->qpos + m_->nq, saved_qpos_.begin());
  std::copy(d_->qvel, d_->qvel + m_->nv, saved_qvel_.begin());
  std::copy(d_->qacc_warmstart, d_->qacc_warmstart + m_->nv, saved_warm_.begin());
  const double t = d_->time;
  mj_step(m_, d_);
  stalled_contacts_ = 0;
  if (boundServoLoads()) {
    std::copy(saved_qpos_.begin(), saved_qpos_.end(), d_->qpos);
    std::copy(saved_qvel_.begin(), saved_qvel_.end(), d_->qvel);
    std::copy(saved_warm_.begin(), saved_warm_.end(), d_->qacc_warmstart);
    d_->time = t;
    for (int g : stalled_geoms_) m_->geom_contype[g] = 0;
    mj_step(m_, d_);
    for (int g : stalled_geoms_) m_->geom_contype[g] = saved_contype_[static_cast<std::size_t>(g)];
    for (int i = 0; i < 6; ++i) d_->xfrc_applied[6 * box_body_ + i] = 0;
    ++stats_.stalled_steps;
  }
  // The robot is where it was placed, whatever the contacts did to it; it
  // stands still until placed again.
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    d_->qpos[joint_qpos_[j]] = joints_[static_cast<std::size_t>(j)];
    d_->qvel[joint_qvel_[j]] = 0.0;
  }
  for (int i = 0; i < 7; ++i) d_->qpos[torso_qpos_ + i] = torso_set_[i];
  for (int i = 0; i < 6; ++i) d_->qvel[torso_qvel_ + i] = 0.0;
}

bool World::boundServoLoads() {
  if (box_body_ < 0) return false;
  // The torque each joint's servo holds against the box's contacts.
  double torque[ers7::kNumJoints] = {};
  Eigen::Vector3d force[ers7::kNumJoints];
  for (auto& f : force) f.setZero();
  contact_force_.clear();
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    const bool r1 = b1 >= robot_body_min_ && b1 <= robot_body_max_, r2 = b2 >= robot_body_min_ && b2 <= robot_body_max_;
    if (!((r1 && b2 == box_body_) || (r2 && b1 == box_body_))) continue;
    double f[6];
    mj_contactForce(m_, d_, i, f);
    // Force on geom2 in the world (the frame's rows are the contact axes,
    // the normal pointing from geom1 to geom2).
    Eigen::Vector3d on2 = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) on2[k] += f[a] * c.frame[3 * a + k];
    const Eigen::Vector3d on_box = r1 ? on2 : Eigen::Vector3d(-on2);
    const int body = r1 ? b1 : b2;
    mj_jac(m_, d_, jac_.data(), nullptr, c.pos, body);
    for (int j = 0; j < ers7::kNumJoints; ++j) {
      if (!bodyMovedBy(body, j)) continue;
      const int dof = joint_qvel_[j];
      double tj = 0;
      for (int k = 0; k < 3; ++k) tj -= jac_[static_cast<std::size_t>(k * m_->nv + dof)] * on_box[k];
      torque[j] += tj;
      force[j] += on_box;
    }
    // Separating at the step's start (the normal row's velocity, positive
    // apart): a passing-through part does not push the box away faster
    // than it moves itself, whatever its overlap.
    const bool separating = c.efc_address >= 0 && d_->efc_vel[c.efc_address] > 0;
    contact_force_.push_back({r1 ? c.geom1 : c.geom2, body, on_box, Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]),
                              separating});
  }
  double scale[ers7::kNumJoints];
  bool any = false;
  // A force through a joint's axis loads no servo but the body, which
  // cannot press harder than the robot weighs (it would lift off its paws
  // or slide on them): the parts a joint moves press with at most that.
  const double body_limit_n = ers7::kMassKg * 9.81;
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    scale[j] = std::abs(torque[j]) > ers7::kServoStallTorqueNm ? ers7::kServoStallTorqueNm / std::abs(torque[j]) : 1.0;
    const double f = force[j].norm();
    if (f > body_limit_n) scale[j] = std::min(scale[j], body_limit_n / f);
    any = any || scale[j] < 1.0;
  }
  if (!any) return false;
  // Each contact's force scaled by the most loaded joint it hangs from; a
  // geom with any scaled contact passes through the box in the retry.
  stalled_geoms_.clear();
  double* xf = d_->xfrc_applied + 6 * box_body_;
  for (int i = 0; i < 6; ++i) xf[i] = 0;
  const Eigen::Vector3d com(d_->xipos[3 * box_body_], d_->xipos[3 * box_body_ + 1], d_->xipos[3 * box_body_ + 2]);
  for (const ContactForce& cf : contact_force_) {
    double s = 1.0;
    for (int j = 0; j < ers7::kNumJoints; ++j)
      if (bodyMovedBy(cf.body, j)) s = std::min(s, scale[j]);
    if (s >= 1.0) continue;
    if (std::find(stalled_geoms_.begin(), stalled_geoms_.end(), cf.geom) == stalled_geoms_.end())
      stalled_geoms_.push_back(cf.geom);
  }
  for (const ContactForce& cf : contact_force_) {
    if (std::find(stalled_geoms_.begin(), stalled_geoms_.end(), cf.geom) == stalled_geoms_.end()) continue;
    double s = 1.0;
    for (int j = 0; j < ers7::kNumJoints; ++j)
      if (bodyMovedBy(cf.body, j)) s = std::min(s, scale[j]);
    ++stalled_contacts_;
    if (cf.separating) continue;
    const Eigen::Vector3d f = s * cf.on_box;
    const Eigen::Vector3d tq = (cf.at - com).cross(f);
    for (int k = 0; k < 3; ++k) {
      xf[k] += f[k];
      xf[3 + k] += tq[k];
    }
  }
  return true;
}

bool World::bodyMovedBy(int body, int joint) const {
  const int jb = m_->jnt_bodyid[joint_id_[joint]];
  for (int b = body; b > 0; b = m_->body_parentid[b])
    if (b == jb) return true;
  return false;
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
  return n + stalled_contacts_;
}

}  // namespace hakobu::sim
