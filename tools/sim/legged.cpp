#include "tools/sim/legged.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "tools/sim/robot_geometry.h"

namespace hakobu::sim {

double leggedLinkMassKg(int joint) {
  switch (joint) {
    case ers7::kHeadTilt: return 0.02;
    case ers7::kHeadPan: return 0.03;
    case ers7::kHeadNod: return 0.16;   // the head: camera, speakers, its servo
    default: break;
  }
  switch ((joint - ers7::kLFRotator) % 3) {
    case 0: return 0.02;   // rotator housing
    case 1: return 0.07;   // thigh with the elevator and knee servos
    default: return 0.04;  // shin and paw
  }
}

std::string leggedOptionAttributes() {
  char buf[80];
  std::snprintf(buf, sizeof buf, " impratio=\"%g\" noslip_iterations=\"%d\"", LeggedParams::kImpRatio,
                LeggedParams::kNoSlipIterations);
  return buf;
}

std::string leggedActuatorsMjcf() {
  std::ostringstream o;
  char buf[320];
  o << "<actuator>\n";
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    const ers7::JointInfo& ji = ers7::kJoints[j];
    std::snprintf(buf, sizeof buf,
                  "<position name=\"%s\" joint=\"%s\" kp=\"%g\" ctrllimited=\"true\" ctrlrange=\"%.6g %.6g\" "
                  "forcelimited=\"true\" forcerange=\"%g %g\"/>\n",
                  ji.name, ji.name, LeggedParams::kServoKpNmPerRad, ji.min_rad, ji.max_rad,
                  -LeggedParams::kServoTorqueNm, LeggedParams::kServoTorqueNm);
    o << buf;
  }
  o << "</actuator>\n";
  return o.str();
}

LeggedBody::LeggedBody(World& world) : w_(world) {
  const mjModel* m = w_.model();
  const int j = mj_name2id(m, mjOBJ_JOINT, "torso_free");
  if (j < 0) throw std::runtime_error("legged mode: the world has no free torso (WorldSpec.legged not set)");
  torso_qpos_ = m->jnt_qposadr[j];
  torso_qvel_ = m->jnt_dofadr[j];
  torso_body_ = mj_name2id(m, mjOBJ_BODY, "torso");
  floor_ = mj_name2id(m, mjOBJ_GEOM, "floor");
  const char* paw[ers7::kNumLegs] = {"lf_paw", "rf_paw", "lr_paw", "rr_paw"};
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    paw_geom_[l] = mj_name2id(m, mjOBJ_GEOM, paw[l]);
    if (paw_geom_[l] < 0) throw std::runtime_error(std::string("legged mode: the model lacks geom ") + paw[l]);
  }
  for (int k = 0; k < ers7::kNumJoints; ++k) {
    const int id = mj_name2id(m, mjOBJ_JOINT, ers7::kJoints[k].name);
    act_[k] = mj_name2id(m, mjOBJ_ACTUATOR, ers7::kJoints[k].name);
    if (id < 0 || act_[k] < 0)
      throw std::runtime_error(std::string("legged mode: no joint/servo ") + ers7::kJoints[k].name);
    qpos_[k] = m->jnt_qposadr[id];
    qvel_[k] = m->jnt_dofadr[id];
  }
  robot_body_min_ = robot_body_max_ = torso_body_;
  for (int b = torso_body_ + 1; b < m->nbody; ++b) {
    int p = b;
    while (p > 0 && p != torso_body_) p = m->body_parentid[p];
    if (p == torso_body_) robot_body_max_ = b;
  }
}

void LeggedBody::place(const PlanePose& ego, const double joints[ers7::kNumJoints]) {
  mjModel* m = w_.model();
  mjData* d = w_.data();
  const Stance st = stanceFor(joints + ers7::kLFRotator);
  double* q = d->qpos + torso_qpos_;
  q[0] = ego.x_mm * 1e-3;
  q[1] = ego.y_mm * 1e-3;
  q[2] = st.height_mm * 1e-3 + 0.0005;   // half a millimetre of clearance: no initial penetration
  const Eigen::Quaterniond r = Eigen::AngleAxisd(ego.theta_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-st.pitch_rad, Eigen::Vector3d::UnitY());
  q[3] = r.w(); q[4] = r.x(); q[5] = r.y(); q[6] = r.z();
  for (int i = 0; i < 6; ++i) d->qvel[torso_qvel_ + i] = 0;
  for (int k = 0; k < ers7::kNumJoints; ++k) {
    d->qpos[qpos_[k]] = joints[k];
    d->qvel[qvel_[k]] = 0;
  }
  command(joints);
  mj_forward(m, d);
}

void LeggedBody::command(const double joints[ers7::kNumJoints]) {
  mjData* d = w_.data();
  for (int k = 0; k < ers7::kNumJoints; ++k) {
    const ers7::JointInfo& ji = ers7::kJoints[k];
    double v = std::isfinite(joints[k]) ? joints[k] : d->ctrl[act_[k]];
    d->ctrl[act_[k]] = v < ji.min_rad ? ji.min_rad : (v > ji.max_rad ? ji.max_rad : v);
  }
}

void LeggedBody::slide(double dx_mm, double dy_mm, double dtheta_rad) {
  mjData* d = w_.data();
  double* q = d->qpos + torso_qpos_;
  const double th = egoPose().theta_rad;
  q[0] += (std::cos(th) * dx_mm - std::sin(th) * dy_mm) * 1e-3;
  q[1] += (std::sin(th) * dx_mm + std::cos(th) * dy_mm) * 1e-3;
  const Eigen::Quaterniond r =
      Eigen::Quaterniond(Eigen::AngleAxisd(dtheta_rad, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
  q[3] = r.w(); q[4] = r.x(); q[5] = r.y(); q[6] = r.z();
  mj_forward(w_.model(), d);
}

void LeggedBody::read(double joints[ers7::kNumJoints]) const {
  const mjData* d = w_.data();
  for (int k = 0; k < ers7::kNumJoints; ++k) joints[k] = d->qpos[qpos_[k]];
}

Eigen::Isometry3d LeggedBody::bodyInWorld() const {
  const double* q = w_.data()->qpos + torso_qpos_;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(q[0], q[1], q[2]) * 1000.0);
  t.rotate(Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized());
  return t;
}

PlanePose LeggedBody::egoPose() const {
  const Eigen::Isometry3d b = bodyInWorld();
  const Eigen::Matrix3d r = b.linear();
  return {b.translation().x(), b.translation().y(), std::atan2(r(1, 0), r(0, 0))};
}

double LeggedBody::heightMm() const { return w_.data()->qpos[torso_qpos_ + 2] * 1000.0; }

double LeggedBody::pitchRad() const {
  const Eigen::Matrix3d r = bodyInWorld().linear();
  return std::asin(std::fmax(-1.0, std::fmin(1.0, r(2, 0))));
}

double LeggedBody::rollRad() const {
  const Eigen::Matrix3d r = bodyInWorld().linear();
  return std::atan2(r(2, 1), r(2, 2));
}

Eigen::Vector3d LeggedBody::gravityInBody() const {
  // An accelerometer at rest reads the reaction to gravity: up, +9810 along
  // world z; the ERS-7 convention (and the kinematic mode's) reports -z.
  return bodyInWorld().linear().transpose() * Eigen::Vector3d(0, 0, -9810.0);
}

Eigen::Vector3d LeggedBody::centreOfMassInBody() const {
  const double* c = w_.data()->subtree_com + 3 * torso_body_;
  return bodyInWorld().inverse() * (Eigen::Vector3d(c[0], c[1], c[2]) * 1000.0);
}

double LeggedBody::massKg() const { return w_.model()->body_subtreemass[torso_body_]; }

int LeggedBody::nonPawFloorGeom(int contact) const {
  const mjContact& c = w_.data()->contact[contact];
  int g1 = c.geom1, g2 = c.geom2;
  if (g2 == floor_) std::swap(g1, g2);
  if (g1 != floor_) return -1;
  const int b = w_.model()->geom_bodyid[g2];
  if (b < robot_body_min_ || b > robot_body_max_) return -1;
  for (int l : paw_geom_)
    if (g2 == l) return -1;
  return g2;
}

int LeggedBody::nonPawFloorContacts() const {
  int n = 0;
  for (int i = 0; i < w_.data()->ncon; ++i) n += nonPawFloorGeom(i) >= 0;
  return n;
}

std::string LeggedBody::nonPawFloorGeoms() const {
  const mjModel* m = w_.model();
  std::string out;
  for (int i = 0; i < w_.data()->ncon; ++i) {
    const int g = nonPawFloorGeom(i);
    if (g < 0) continue;
    const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
    const char* bn = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    out += std::string(out.empty() ? "" : ",") + (gn ? gn : "?") + "@" + (bn ? bn : "?");
  }
  return out;
}

unsigned LeggedBody::pawContacts() const {
  const mjData* d = w_.data();
  unsigned mask = 0;
  for (int i = 0; i < d->ncon; ++i) {
    int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    if (g2 == floor_) std::swap(g1, g2);
    if (g1 != floor_) continue;
    for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l)
      if (g2 == paw_geom_[l]) mask |= 1u << l;
  }
  return mask;
}

bool LeggedBody::fallen(std::string* why) const {
  char buf[120];
  const double roll = rollRad(), pitch = pitchRad(), h = heightMm();
  const int other = nonPawFloorContacts();
  if (std::fabs(roll) > kFallTiltRad || std::fabs(pitch) > kFallTiltRad)
    std::snprintf(buf, sizeof buf, "tilted: roll %.1f deg, pitch %.1f deg", roll * 180 / ers7::kPi,
                  pitch * 180 / ers7::kPi);
  else if (h < kFallHeightMm)
    std::snprintf(buf, sizeof buf, "body down: origin %.1f mm above the floor", h);
  else if (other > 0)
    std::snprintf(buf, sizeof buf, "%d non-paw contact(s) with the floor (%s)", other, nonPawFloorGeoms().c_str());
  else
    return false;
  if (why) *why = buf;
  return true;
}

}  // namespace hakobu::sim
