#include "tools/sim/mjcf.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "hal/ers7/robot.h"
#include "tools/sim/legged.h"
#include "tools/sim/robot_geometry.h"

namespace hakobu::sim {
namespace {

constexpr double kM = 0.001;   // mm -> m

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
std::string vec(const Eigen::Vector3d& v, double scale = 1.0) {
  return num(v.x() * scale) + " " + num(v.y() * scale) + " " + num(v.z() * scale);
}
std::string quat(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string rgba(const Rgb& c, double a = 1.0) {
  return num(c.r) + " " + num(c.g) + " " + num(c.b) + " " + num(a);
}
std::string placement(const Pose3& p) {
  return "pos=\"" + vec(p.translation(), kM) + "\" quat=\"" + quat(p.linear()) + "\"";
}

// A body for DH link `link` below a parent frame, with its hinge joint about
// the parent's z axis through the parent's origin.
// Legged mode (legged_mass_kg >= 0): the link's mass at the middle of its
// segment, rod inertia, and the servo's damping and armature (legged.h).
std::string openJointBody(const std::string& name, const ers7::DHLink& link, const ers7::JointInfo& j,
                          int robot_contype, int robot_conaffinity, double legged_mass_kg = -1) {
  (void)robot_contype;
  (void)robot_conaffinity;
  Pose3 a = dhTransform(link, 0.0);
  Eigen::Vector3d jpos = a.inverse() * Eigen::Vector3d::Zero();
  Eigen::Vector3d jaxis = a.linear().transpose() * Eigen::Vector3d::UnitZ();
  const bool legged = legged_mass_kg >= 0;
  std::ostringstream o;
  o << "<body name=\"" << name << "\" " << placement(a) << ">\n"
    << "<joint name=\"" << j.name << "\" type=\"hinge\" pos=\"" << vec(jpos, kM) << "\" axis=\""
    << vec(jaxis) << "\" range=\"" << num(j.min_rad) << " " << num(j.max_rad) << "\" limited=\"true\" damping=\""
    << (legged ? num(LeggedParams::kJointDamping) : "0") << "\" armature=\""
    << (legged ? num(LeggedParams::kJointArmature) : num(kKinematicArmature)) << "\"/>\n";
  if (legged) {
    const double len = std::max(jpos.norm() * kM, 0.02);
    const double i = std::max(legged_mass_kg * len * len / 12.0, 1e-6);
    o << "<inertial pos=\"" << vec(0.5 * jpos, kM) << "\" mass=\"" << num(legged_mass_kg) << "\" diaginertia=\""
      << num(i) << " " << num(i) << " " << num(i) << "\"/>\n";
  } else {
    o << "<inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"2e-5 2e-5 2e-5\"/>\n";
  }
  return o.str();
}

// A capsule from the parent link's origin (the joint) to this link's origin.
std::string linkCapsule(const ers7::DHLink& link, double radius_mm, const std::string& cls) {
  Pose3 a = dhTransform(link, 0.0);
  Eigen::Vector3d from = a.inverse() * Eigen::Vector3d::Zero();
  if (from.norm() < 1.0) return "";
  return "<geom class=\"" + cls + "\" type=\"capsule\" fromto=\"" + vec(from, kM) + " 0 0 0\" size=\"" +
         num(radius_mm * kM) + "\"/>\n";
}

}  // namespace

Rgb tapeColour(const std::string& n) {
  // Reflectances under the default lighting; see host-tests/sim for the
  // check that they land in the named class of the real colour table.
  if (n == "pink") return {0.83, 0.28, 0.53};
  if (n == "blue") return {0.28, 0.31, 0.80};
  if (n == "yellow") return {0.70, 0.58, 0.21};
  if (n == "orange") return {0.85, 0.36, 0.08};
  if (n == "green") return {0.16, 0.28, 0.165};
  throw std::runtime_error("unknown tape colour \"" + n + "\" (pink, blue, yellow, orange, green)");
}

std::string makeMjcf(const WorldSpec& spec) {
  const int rc = 2, ra = spec.legged ? 1 : 0;   // robot contype / conaffinity
  std::ostringstream x;
  x << "<mujoco model=\"hakobu\">\n"
    << "<compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "<option timestep=\"" << kPhysicsStepS << "\" gravity=\"0 0 -9.81\" cone=\"elliptic\""
    << (spec.legged ? leggedOptionAttributes() : std::string()) << "/>\n"
    << "<statistic extent=\"1\" center=\"0 0 0.1\"/>\n"
    << "<visual>\n"
    << "<global offwidth=\"" << std::max(spec.render_width, 64) << "\" offheight=\""
    << std::max(spec.render_height, 64) << "\"/>\n"
    << "<quality shadowsize=\"" << (spec.light.shadows ? spec.light.shadow_map_px : 0) << "\" offsamples=\"0\" numslices=\"8\" numstacks=\"4\" numquads=\"1\"/>\n"
    << "<map znear=\"0.05\" zfar=\"14\" shadowclip=\"" << num(spec.light.shadow_clip_m) << "\" shadowscale=\"0.6\"/>\n"
    << "<headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>\n"
    << "</visual>\n";

  // Render cost on llvmpipe is mostly triangles: 8 slices per quadric (the
  // limbs' outline at 208x160 does not need more), the floor one quad per
  // 6 m (its third size is only the rendering grid; flat lighting needs no
  // subdivision, shadows are per fragment).
  // Materials: matte everything.  (A textured carpet doubles the render
  // time on llvmpipe; the sensor noise gives the floor its grain.)
  x << "<asset>\n"
    << "<material name=\"matte\" specular=\"0\" shininess=\"0\" reflectance=\"0\"/>\n"
    << "<material name=\"robot\" specular=\"0.2\" shininess=\"0.3\" reflectance=\"0\"/>\n"
    << "</asset>\n";

  x << "<default>\n"
    << "<default class=\"robot\"><geom contype=\"" << rc << "\" conaffinity=\"" << ra
    << "\" material=\"robot\" rgba=\"0.82 0.82 0.85 1\" friction=\"0.3 0.005 0.0001\" density=\"300\"/></default>\n"
    << "<default class=\"visual\"><geom contype=\"0\" conaffinity=\"0\" material=\"matte\" mass=\"0\"/></default>\n"
    << "</default>\n";

  x << "<worldbody>\n"
    << "<geom name=\"floor\" type=\"plane\" size=\"6 6 6\" rgba=\"" << rgba(spec.carpet) << "\" material=\"matte\" contype=\"1\" conaffinity=\"1\" "
       "friction=\"0.1 0.005 0.0001\"/>\n";
  // The room: walls 4 m away so the far view is not black.
  for (int i = 0; i < 4; ++i) {
    double a = i * ers7::kPi / 2;
    x << "<geom name=\"wall" << i << "\" class=\"visual\" type=\"box\" pos=\"" << num(4.0 * std::cos(a)) << " "
      << num(4.0 * std::sin(a)) << " 0.6\" size=\"" << num(std::abs(std::sin(a)) * 4 + 0.05) << " "
      << num(std::abs(std::cos(a)) * 4 + 0.05) << " 0.6\" rgba=\"0.66 0.66 0.66 1\"/>\n";
  }
  // Landmark tape on the floor: seen, not felt (the box slides over it).
  for (std::size_t i = 0; i < spec.floor_tapes.size(); ++i) {
    const FloorTape& t = spec.floor_tapes[i];
    const double cx = 0.5 * (t.x1_mm + t.x2_mm), cy = 0.5 * (t.y1_mm + t.y2_mm);
    const double len = std::hypot(t.x2_mm - t.x1_mm, t.y2_mm - t.y1_mm);
    const double yaw = std::atan2(t.y2_mm - t.y1_mm, t.x2_mm - t.x1_mm);
    x << "<geom name=\"floor_tape" << i << "\" class=\"visual\" type=\"box\" pos=\"" << num(cx * kM) << " "
      << num(cy * kM) << " 0.0005\" euler=\"0 0 " << num(yaw) << "\" size=\"" << num(0.5 * len * kM) << " "
      << num(0.5 * t.width_mm * kM) << " 0.0005\" rgba=\"" << rgba(tapeColour(t.colour)) << "\"/>\n";
  }
  for (std::size_t i = 0; i < spec.markers.size(); ++i) {
    const Marker& m = spec.markers[i];
    x << "<geom name=\"marker" << i << "\" class=\"visual\" type=\"sphere\" pos=\"" << num(m.x_mm * kM) << " "
      << num(m.y_mm * kM) << " " << num(m.z_mm * kM) << "\" size=\"" << num(m.radius_mm * kM) << "\" rgba=\""
      << rgba(m.colour) << "\"/>\n";
  }

  // The occluder (fault "occlude"): a person's leg, a mocap body parked
  // below the floor until the fault stands it between the camera and the
  // box (World::placeOccluder).  Seen, not felt: no contacts.
  x << "<body name=\"occluder\" mocap=\"true\" pos=\"0 0 " << num(kOccluderParkedZ) << "\">\n"
    << "<inertial pos=\"0 0 0.4\" mass=\"1\" diaginertia=\"0.01 0.01 0.01\"/>\n"
    << "<geom name=\"occluder_leg\" class=\"visual\" type=\"capsule\" fromto=\"0 0 0.05 0 0 0.75\" size=\"0.055\" "
       "rgba=\"0.34 0.31 0.27 1\"/>\n"
    << "<geom name=\"occluder_shoe\" class=\"visual\" type=\"box\" pos=\"0.04 0 0.03\" size=\"0.12 0.05 0.03\" "
       "rgba=\"0.12 0.1 0.09 1\"/>\n"
    << "</body>\n";

  // ---- the robot -------------------------------------------------------
  double stance[12];
  for (int i = 0; i < 12; ++i) stance[i] = kDefaultStanceRad[i];
  Stance st = stanceFor(stance);
  x << "<body name=\"torso\" pos=\"0 0 " << num(st.height_mm * kM) << "\">\n";
  if (spec.legged) x << "<freejoint name=\"torso_free\"/>\n";
  // Kinematic mode: a free joint whose position and velocity World sets
  // every step (a mocap body would meet the box with zero velocity); its
  // armature makes the body immovable by the box within a step.
  else x << "<joint name=\"torso_kinematic\" type=\"free\" armature=\"" << num(kKinematicArmature) << "\"/>\n";
  // The sun follows the robot so its shadow map always covers the robot's
  // surroundings; its direction stays fixed in the world.
  Eigen::Vector3d dir(-std::cos(spec.light.sun_elevation_rad) * std::cos(spec.light.sun_azimuth_rad),
                      -std::cos(spec.light.sun_elevation_rad) * std::sin(spec.light.sun_azimuth_rad),
                      -std::sin(spec.light.sun_elevation_rad));
  const double si = spec.light.sun_intensity, am = spec.light.ambient;
  x << "<light name=\"sun\" mode=\"track\" directional=\"true\" castshadow=\"" << (spec.light.shadows ? "true" : "false")
    << "\" pos=\"" << vec(-1.0 * dir) << "\" dir=\"" << vec(dir) << "\" diffuse=\"" << num(si) << " " << num(si) << " "
    << num(si) << "\" ambient=\"0 0 0\" specular=\"0.1 0.1 0.1\"/>\n";
  // Ambient light on its own: a shadow removes all of a light's terms, and
  // the shade of the robot on the box must stay lit by the room.
  x << "<light name=\"room\" directional=\"true\" castshadow=\"false\" pos=\"0 0 3\" dir=\"0 0 -1\" "
       "diffuse=\"0 0 0\" specular=\"0 0 0\" ambient=\""
    << num(am) << " " << num(am) << " " << num(am) << "\"/>\n";
  // Trunk: the chest reaches ahead of the front shoulders; the legs attach outside it.
  // The trunk is deep (belly about 50 mm above the floor in the stance) so
  // that a box of usual height meets the chest, not the belly.
  x << "<geom name=\"trunk\" class=\"robot\" type=\"box\" pos=\"0.008 0 -0.008\" size=\"0.105 0.05 0.056\" mass=\""
    << num(spec.legged ? LeggedParams::kTrunkMassKg : ers7::kMassKg * 0.6) << "\"/>\n"
    << "<geom name=\"chest\" class=\"robot\" type=\"capsule\" fromto=\"0.1 -0.035 -0.025 0.1 0.035 -0.025\" "
       "size=\"0.03\" mass=\"" << num(spec.legged ? LeggedParams::kChestMassKg : 0.05) << "\"/>\n";

  // Head chain: fixed link to the tilt axis, then tilt, pan, nod, camera.
  x << "<body name=\"neck_base\" " << placement(dhTransform(ers7::kHeadChainFixed)) << ">\n"
    << "<inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\"1e-6 1e-6 1e-6\"/>\n";
  const char* head_names[3] = {"neck_tilt_link", "neck_pan_link", "head_nod_link"};
  for (int j = 0; j < 3; ++j) {
    x << openJointBody(head_names[j], ers7::kHeadChainJoints[j], ers7::kJoints[ers7::kHeadTilt + j], rc, ra,
                       spec.legged ? leggedLinkMassKg(ers7::kHeadTilt + j) : -1);
    if (j == 1) x << linkCapsule(ers7::kHeadChainJoints[j], 14, "robot");
  }
  {
    // Head: an ellipsoid around the nod->camera segment, ending just behind
    // the lens so it never shows in the picture.
    Pose3 cam = dhTransform(ers7::kCameraLink);
    Eigen::Vector3d axis = cam.linear().col(2);
    Eigen::Vector3d centre = cam.translation() - axis * 48.0;
    Eigen::Matrix3d r;
    Eigen::Vector3d side = axis.unitOrthogonal();
    r.col(2) = axis;
    r.col(0) = side;
    r.col(1) = axis.cross(side);
    x << "<geom name=\"head\" class=\"robot\" type=\"ellipsoid\" pos=\"" << vec(centre, kM) << "\" quat=\""
      << quat(r) << "\" size=\"0.034 0.034 0.045\" mass=\"0.25\"/>\n";
    // MuJoCo cameras look along -z with y up: image right = DH x, image down = DH y.
    Eigen::Matrix3d mj;
    mj.col(0) = cam.linear().col(0);
    mj.col(1) = -cam.linear().col(1);
    mj.col(2) = -cam.linear().col(2);
    x << "<camera name=\"head_cam\" pos=\"" << vec(cam.translation(), kM) << "\" quat=\"" << quat(mj)
      << "\" fovy=\"50\"/>\n";
  }
  x << "</body></body></body></body>\n";

  // Legs.
  const char* leg_prefix[4] = {"lf", "rf", "lr", "rr"};
  for (int l = 0; l < 4; ++l) {
    const ers7::LegChain& ch = ers7::kLegChains[l];
    std::string p = leg_prefix[l];
    x << "<body name=\"" << p << "_shoulder\" " << placement(dhTransform(ch.fixed)) << ">\n"
      << "<inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\"1e-6 1e-6 1e-6\"/>\n";
    const char* seg[3] = {"_rotator_link", "_thigh", "_shin"};
    for (int j = 0; j < 3; ++j) {
      const int joint = ers7::legJoint(static_cast<ers7::Leg>(l), static_cast<std::size_t>(j));
      x << openJointBody(p + seg[j], ch.joints[j], ers7::kJoints[joint], rc, ra,
                         spec.legged ? leggedLinkMassKg(joint) : -1);
      if (j == 1) x << linkCapsule(ch.joints[j], 16, "robot");
      if (j == 2) {
        if (!spec.legged) x << linkCapsule(ch.joints[j], 12, "robot");
        if (spec.legged) {
          // The ball raised by its radius along the shin: a standing paw
          // touches the floor at the chain end (legged.h).
          Pose3 a = dhTransform(ch.joints[j], 0.0);
          Eigen::Vector3d knee = a.inverse() * Eigen::Vector3d::Zero();
          Eigen::Vector3d c = knee.normalized() * LeggedParams::kPawRadiusMm;
          // The shin ends inside the ball, thinner than it: only the ball meets the floor.
          Eigen::Vector3d shin_end = c + knee.normalized() * 8.0;
          x << "<geom name=\"" << p << "_shin_geom\" class=\"robot\" type=\"capsule\" fromto=\"" << vec(knee, kM) << " "
            << vec(shin_end, kM) << "\" size=\"0.01\"/>\n";
          x << "<geom name=\"" << p << "_paw\" class=\"robot\" type=\"sphere\" pos=\"" << vec(c, kM) << "\" size=\""
            << num(LeggedParams::kPawRadiusMm * kM) << "\" friction=\"" << num(LeggedParams::kPawFriction)
            << " 0.005 0.0001\"/>\n";
        } else {
          x << "<geom name=\"" << p << "_paw\" class=\"robot\" type=\"sphere\" size=\"0.014\" friction=\"0.9 0.005 0.0001\"/>\n";
        }
      }
    }
    x << "</body></body></body></body>\n";
  }
  x << "</body>\n";

  // ---- the box ---------------------------------------------------------
  if (spec.has_box) {
    const BoxSpec& b = spec.box;
    const TapeLayout& t = b.tape;
    if (b.length_mm <= 0 || b.width_mm <= 0 || b.height_mm <= 0) throw std::runtime_error("box size must be positive");
    if (2 * (t.edge_inset_mm + t.tape_width_mm) > b.width_mm)
      throw std::runtime_error("box width too small for two tape lines and their insets");
    if (b.mass_kg <= 0) throw std::runtime_error("box mass must be positive");
    const double hl = b.length_mm / 2, hw = b.width_mm / 2, hh = b.height_mm / 2;
    x << "<body name=\"box\" pos=\"" << num(b.x_mm * kM) << " " << num(b.y_mm * kM) << " " << num(hh * kM)
      << "\" quat=\"" << quat(Eigen::AngleAxisd(b.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix())
      << "\">\n"
      << "<freejoint name=\"box_free\"/>\n"
      << "<geom name=\"box_geom\" type=\"box\" size=\"" << num(hw * kM) << " " << num(hl * kM) << " " << num(hh * kM)
      << "\" mass=\"" << num(b.mass_kg) << "\" rgba=\"" << rgba(b.body) << "\" material=\"matte\" contype=\"1\" "
      << "conaffinity=\"3\" friction=\"" << num(b.friction) << " 0.005 0.0001\"/>\n";
    const double tape_half_mm = kTapeThicknessMm / 2;
    const double tw = t.tape_width_mm / 2, z = hh + tape_half_mm;
    const double line_half = hl - t.end_inset_mm;
    const double lx = hw - t.edge_inset_mm - tw;
    double side_y = -hl + (t.side_from_right_mm >= 0 ? t.side_from_right_mm : b.length_mm / 4);
    auto tape = [&](const char* name, double cx, double cy, double sx, double sy, const std::string& colour, double dz) {
      x << "<geom name=\"" << name << "\" class=\"visual\" type=\"box\" pos=\"" << num(cx * kM) << " " << num(cy * kM)
        << " " << num((z + dz) * kM) << "\" size=\"" << num(sx * kM) << " " << num(sy * kM) << " "
        << num(tape_half_mm * kM) << "\" rgba=\""
        << rgba(tapeColour(colour)) << "\"/>\n";
    };
    tape("tape_front", lx, 0, tw, line_half, t.front, 0.0);
    tape("tape_back", -lx, 0, tw, line_half, t.back, 0.0);
    // The width-wise line lies on top where it crosses the others.
    tape("tape_side", 0, side_y, hw - t.edge_inset_mm, tw, t.side, kSideTapeRaiseMm);
    x << "</body>\n";
  }
  x << "</worldbody>\n";
  if (spec.legged) x << leggedActuatorsMjcf();
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace hakobu::sim
