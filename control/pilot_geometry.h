// Planner geometry of the Pilot (thesis section III): the box outline, the
// safe circle around it, the bearing error, the line of action of a push and
// the sidestep that puts the robot on it.  Pure functions on plain values,
// all in one plane frame (the odometry/world frame unless a name says
// object-centric), lengths in mm, angles in rad, counter-clockwise.
//
// Delicate: the sidestep sign and the side-of-line test were both wrong in
// the thesis' first implementation for some push directions; they are
// derived here from one cross product each and checked in all directions by
// host-tests/pilot.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "control/pose2d.h"

namespace hakobu::control::pilot {

using Vec2 = Eigen::Vector2d;   // a floor point (mm)
using Pose = Pose2D;            // a floor pose (mm, rad)

// The box as a rectangle: centre, heading of its front (object-centric +x),
// length along its own x, width along its own y.
struct Box {
  Pose pose;              // world_from_object
  double size_x_mm = 0.0;   // extent along its own x (front-back: the TargetModel width) (mm)
  double size_y_mm = 0.0;   // extent along its own y (left-right: the TargetModel length) (mm)
};

// The robot's plan-view footprint relative to its egocentric origin, and the
// part of it that pushes (the chest).
struct Footprint {
  double front_mm;       // chest front ahead of the origin (mm)
  double rear_mm;        // rear behind the origin, positive (mm)
  double half_width_mm;  // (mm)
  double chest_half_width_mm;  // half width of the pushing face (mm)
  double chest_flat_half_width_mm;  // of its flat part, which holds a box square (mm)
};
Footprint defaultFootprint();

Vec2 toObject(const Box& box, const Vec2& world);      // world point -> object-centric
Vec2 fromObject(const Box& box, const Vec2& object);   // object-centric point -> world
double fromObjectAngle(const Box& box, double object_angle);

// Distance from a point to the box outline: positive outside, negative inside
// (minus the distance to the nearest face) (mm).
double outlineDistance(const Box& box, const Vec2& p);

// World bearing of p seen from the box centre (rad).
double bearingFromBox(const Box& box, const Vec2& p);

// The point at world bearing `bearing` from the box centre whose distance
// from the outline is `safe_mm` (the safe "circle" is the outline grown by
// safe_mm, so a long box keeps the same clearance along its sides).
Vec2 safeCirclePoint(const Box& box, double bearing, double safe_mm);

// Bearing error theta: bearing of the goal minus bearing of the robot, both
// seen from the box centre, wrapped: its sign is the shorter way round
// (positive: circle counter-clockwise).
double bearingError(const Box& box, const Vec2& robot, const Vec2& goal);

// Minimum outline distance along the segment a-b (sampled every <= 10 mm).
double segmentClearance(const Box& box, const Vec2& a, const Vec2& b);

// True when the robot footprint at pose overlaps the box outline.
bool footprintTouches(const Box& box, const Pose& robot, const Footprint& fp);

// The outline to plan around when the model has no depth (size_x_mm about
// 0: only one of the length-wise lines was seen, so the model's centre sits
// on that line's box edge).  The box lies behind a seen front line (toward
// its own -x) or ahead of a seen back line (toward +x): assume it depth_mm
// deep on that side.  seen_line: +1 the front line, -1 the back line, 0 not
// known (depth_mm on both sides).  A box with a depth is returned unchanged.
Box assumedOutline(const Box& seen, int seen_line, double depth_mm);

// ---- Approach (GotoTarget) --------------------------------------------------
struct GotoParams {
  Vec2 goal_object;        // positionRelativeToTarget, object-centric (mm)
  double goal_theta_object; // heading at the goal, object-centric; NaN: face the box (rad)
  double safe_distance_mm;  // from the outline
  double subtend_angle_rad;
  double approach_angle_rad;
  double max_walk_mm;       // per step before re-modelling
  double arrive_mm;         // position tolerance to call the goal reached
  double arrive_rad;        // heading tolerance
};

struct GotoStep {
  enum Phase : std::uint8_t { kBackOff, kCircle, kDirect, kArrived };
  Phase phase;
  Pose target;          // where this step ends (world)
  double bearing_error;  // theta (rad)
  int direction;        // +1 counter-clockwise, -1 clockwise, 0 none
};

// Goal pose in the world frame for the current box.
Pose gotoGoal(const Box& box, const GotoParams& p);

// One step of the approach from `robot`.  The step ends at most max_walk_mm
// away and faces the box (or the goal heading on the direct approach).
GotoStep planGotoStep(const Box& box, const Pose& robot, const GotoParams& p,
                      const Footprint& fp);

// ---- Push (PushTarget) ------------------------------------------------------
// The line of action: through the start position, along the push direction,
// both object-centric and carried with the box as it moves.
struct LineOfAction {
  Vec2 origin;    // world (mm)
  double heading;  // world (rad)
};
LineOfAction lineOfAction(const Box& box, const Vec2& start_object, double push_angle_object);

// Signed distance of p from the line: positive when p lies to the LEFT of
// the line looking along its heading (mm).
double sideOfLine(const LineOfAction& line, const Vec2& p);

// The body-frame sideways step (positive = robot's own left) that brings the
// robot, keeping its heading, onto the line.  Exact for any heading; `ok` is
// false when the body is nearly perpendicular to the line
// (|cos(heading - line heading)| < 0.2): turn first.
double sidestepOntoLine(const LineOfAction& line, const Pose& robot, bool* ok);

// Distance along the robot's heading from its chest to the box outline, or
// a negative value when a ray from the chest centre misses the box (mm).
double chestGap(const Box& box, const Pose& robot, const Footprint& fp);

}  // namespace hakobu::control::pilot
