// A request to the Pilot (hosted by the cognition object), with the thesis'
// fields.  Positions in the object-centric frame are relative to the box
// centre, +x out of its front face, +y its own left.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

// The defaults of the thesis' first implementation, for fields given as 0
// (control::makePilotRequest fills them in, the console starts from them,
// and `hakobu eval` measures with them).
constexpr float kPilotDefaultSafeDistanceMm = 300.0f;    // clearance from the box OUTLINE while circling
constexpr float kPilotDefaultSubtendAngleRad = 0.2f;     // step around the box per move
constexpr float kPilotDefaultApproachAngleRad = 0.1f;    // walk straight to the goal below this bearing error
constexpr float kPilotDefaultMaxWalkMm = 200.0f;         // walked before re-modelling
constexpr std::uint8_t kPilotDefaultMaxRetries = 3;
constexpr float kPilotDefaultStandoffMm = 60.0f;         // chest to face at a goal beside a face

struct PilotRequest {
  enum Kind : std::uint8_t { kGotoTarget = 0, kPushTarget = 1, kPushToPose = 2, kStop = 3, kLook = 4 };
  enum Reacquire : std::uint8_t { kHeadScan = 0, kHeadScanThenTurn = 1, kNone = 2 };
  std::uint32_t request_id;        // chosen by the sender, echoed in PilotEvent (count)
  std::uint8_t kind;               // Kind
  std::uint8_t reacquire;          // Reacquire: how to find the box again after moving
  std::uint8_t points_needed;      // bit per TargetModel::Point to complete before moving
  std::uint8_t max_retries;        // re-acquisition / push retries (count)
  float goal_x_mm, goal_y_mm;      // positionRelativeToTarget, object-centric (mm)
  float goal_theta_rad;            // heading at the goal, object-centric (rad); NaN: face the box
  float safe_distance_mm;          // safeDistanceAroundTarget, from the box outline (mm)
  float subtend_angle_rad;         // subtendAngle (rad)
  float approach_angle_rad;        // approachAngle (rad)
  float push_angle_rad;            // angleToPushTarget, object-centric (rad)
  float push_distance_mm;          // requested box displacement, 0 none (mm)
  float push_rotation_rad;         // requested box rotation, 0 none (rad)
  float world_x_mm, world_y_mm;    // kPushToPose: goal pose of the box, world frame (mm)
  float world_theta_rad;           // (rad)
  float max_walk_mm;               // walked before re-modelling (mm)
  float time_limit_s;              // (s), 0 none
};
HAKOBU_MESSAGE_TRAITS(PilotRequest, 1, 8 + 14 * 4);

}  // namespace hakobu::msg
