// Leg kinematics of the ERS-7: paw positions from the rotator, elevator and
// knee angles and back, and the body's posture above the ground from the four
// legs.
//
// Frames (docs/frames.md): the body frame (x forward, y left, z up, origin
// midway between the four shoulder/hip joints) and the egocentric frame (that
// origin dropped onto the floor, z up).  The chain end is the point where the
// paw touches the floor.  Signs (from the DH tables): positive rotator swings
// the paw out along x, away from the body's middle (forward for the front
// legs, backward for the rear legs); positive elevator lifts it out sideways;
// positive knee bends it (raising the paw).  DH tables
// and limits: hal/ers7/robot.h.  At all-zero angles the front paws are at
// (69.0, +-67.2, -139.5) and the rear paws at (-55.5, +-67.2, -137.2).
//
// Robot-side: no heap, no exceptions.  Costs on the host (x86, -O2): pawInBody
// 0.6 us, legIk 6 us when reachable; when not, up to ~0.2 ms (a search for the
// nearest reachable pose; tens of times more on the ERS-7's MIPS), except
// points merely too far, answered exactly by stretching the leg.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "hal/ers7/robot.h"

namespace hakobu::control {

struct LegAngles {
  double rotator = 0.0;    // J1 (rad)
  double elevator = 0.0;   // J2 (rad)
  double knee = 0.0;       // J3 (rad)
};

// All three angles inside the leg's joint limits, allowing tol_rad outside.
bool legWithinLimits(ers7::Leg leg, const LegAngles& a, double tol_rad = 1e-9);
LegAngles clampLeg(ers7::Leg leg, const LegAngles& a);

// Forward kinematics: the paw's floor contact point in the body frame (mm).
Eigen::Vector3d pawInBody(ers7::Leg leg, const LegAngles& a);
// The frame after link `link` of the leg chain in the body frame: 0 the fixed
// shoulder/hip frame (rotator axis = its z), 1 after the rotator (elevator
// axis = z), 2 after the elevator (the knee; knee axis = z), 3 the paw.
Eigen::Isometry3d bodyFromLegLink(ers7::Leg leg, const LegAngles& a, int link);

enum class LegIkStatus : std::uint8_t {
  kOk,             // angles put the paw on the point (within 1e-6 mm)
  kOutOfReach,     // the point is farther from (or nearer to) the shoulder than the leg can be
  kJointLimits,    // the leg could reach it, but not within the joint limits
};
const char* legIkStatusName(LegIkStatus s);

struct LegIkResult {
  LegIkStatus status = LegIkStatus::kOutOfReach;
  LegAngles angles;        // within the joint limits, always
  double error_mm = 0.0;   // |pawInBody(angles) - point|: ~0 when kOk
};

// Inverse kinematics: angles within the joint limits that put the paw at
// paw_body (body frame, mm).  Up to four exact solutions exist (knee bent
// either way, elevator mirrored).  Without a seed the bent-knee branch (knee
// beyond the straight-leg angle, as when standing and walking) nearest the
// zero pose is returned; with a seed, the solution nearest the seed in joint
// space (pass the current angles for continuity).  When no exact solution is
// within the limits the result says why and carries the reachable angles
// whose paw is nearest the point (found by search).
LegIkResult legIk(ers7::Leg leg, const Eigen::Vector3d& paw_body);
LegIkResult legIk(ers7::Leg leg, const Eigen::Vector3d& paw_body, const LegAngles& seed);

// The 12 leg joints in ers7::Joint order (kLFRotator .. kRRKnee), taken from
// a full joint vector indexed by ers7::Joint.
struct LegSet {
  LegAngles legs[ers7::kNumLegs];   // indexed by ers7::Leg
  static LegSet fromJoints(const double joints_rad[ers7::kNumJoints]);
};

enum class PostureStatus : std::uint8_t {
  kOk,               // a support plane under the body was found
  kTooFewContacts,   // fewer than three feet in contact: no plane
  kDegenerate,       // the feet in contact are (nearly) collinear
};
const char* postureStatusName(PostureStatus s);

// The body's height and attitude above the ground.
struct BodyPosture {
  PostureStatus status = PostureStatus::kTooFewContacts;
  double height_mm = 0.0;     // body origin above the ground plane, along its normal
  double pitch_rad = 0.0;     // nose up positive
  double roll_rad = 0.0;      // left side up positive
  Eigen::Vector3d ground_normal_body = Eigen::Vector3d::UnitZ();   // unit, body frame, pointing up
  std::uint8_t support_mask = 0;   // bit per ers7::Leg: contact feet on the plane (3 or 4)
  Eigen::Vector3d paws_body[ers7::kNumLegs];   // paw contact points, body frame
};

// The ground plane from the feet: with contact_mask selecting exactly three
// feet, the plane through them; with all four, the supporting plane the body
// rests on: a plane through three feet with the fourth on or above it, whose
// support triangle contains the body origin seen from above (body x-y; the
// centre of mass is taken to be over the body origin), else the one whose
// triangle lies nearest it.  Bits of contact_mask: 1 << ers7::Leg.
BodyPosture bodyPosture(const LegSet& legs, std::uint8_t contact_mask = 0x0f);

// The transform from the body frame to the egocentric frame for a posture
// (identity rotation and zero height when status != kOk).
Eigen::Isometry3d egoFromBody(const BodyPosture& p);

}  // namespace hakobu::control
