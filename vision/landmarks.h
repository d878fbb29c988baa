// Floor landmarks: straight tape lines laid on the floor at known places,
// and the localiser that keeps the odometry frame tied to them.
//
// The box is the robot's only reference while it stands still; once pushed,
// only odometry carries the robot (and the box's world pose) from stroke to
// stroke, and the walk's heading error grows with every stroke.  A tape line
// on the floor seen in a frame gives the robot's heading (its direction) and
// its distance from the line (its offset), whatever the box does.  This is
// the thesis' future work ("looking at markers and localizing") with the
// AIBO world's own landmark: field lines, on the floor of the room.
//
// The map file (LANDMARK.CFG on the Memory Stick), OPEN-R config style: one
// record per line, fields separated by blanks, '#' starts a comment.
//
//   # colour   x1_mm  y1_mm   x2_mm  y2_mm     (world frame)
//   line  orange   -1000  -500    1000  -500
//   width 20                                   # tape width (mm)
//   start 0 0 0                                # robot's start pose: x_mm y_mm theta_deg
//
// Colours are .col class names.  The world frame is the map's; the robot
// starts at `start` in it (the odometry's origin).
//
// The localiser is an extended Kalman filter over the robot's pose in the
// world (x, y, heading): odometry moves it and widens its uncertainty, each
// seen floor segment corrects it through the perpendicular offsets of its
// two ends from the map line it is matched to.  worldFromOdom() is the
// correction the rest of the stack applies to odometry poses.
//
// Robot-side: no exceptions, no heap; fixed capacities.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/pose2d.h"
#include "hal/ers7/robot.h"
#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

struct FloorLine {
  std::uint8_t colour = 0;   // .col class index
  Vec2 a, b;                 // ends, world frame (mm)
};

struct LandmarkMap {
  static constexpr std::size_t kMaxLines = 16;
  FloorLine line[kMaxLines];
  std::size_t count = 0;
  float tape_width_mm = 20;
  control::Pose2D start;         // the robot's start pose in the map (the odometry origin)
  std::uint32_t colour_mask = 0; // bit c: some line has class c
  bool empty() const { return count == 0; }
};

// Parses the map text; `names` are the .col class names by index.  Errors
// name the file, the line and the field at fault.
bool parseLandmarkMap(const char* text, std::size_t len, const char* file, const char* const* names,
                      std::size_t num_names, LandmarkMap* out, SpecError* err);
// Reads and parses the map file at `path` (at most 4 KB).
bool loadLandmarkMap(const char* path, const char* const* names, std::size_t num_names, LandmarkMap* out,
                     SpecError* err);

struct LocaliserParams {
  // Uncertainty the odometry adds (1 sigma).  The walk's gain errors
  // persist over a walk (hal/ers7/robot.h kWalkGainError, from the walkcal
  // runs), so since the last accepted segment the heading's error grows in
  // proportion to the distance walked forward and sideways and the angle
  // turned, and the position's with the distance; a random walk per
  // sqrt(mm) walked is added on top.  (The earlier random walk alone, 2 deg
  // over 300 mm, took a 24 deg turn with sideways steps in MuJoCo pushto
  // trial 14, seed 1, 19 deg off as sure to 2 deg: the lines then pulled it
  // onto the wrong grid line, 500 mm away.)
  double heading_per_mm_forward = ers7::kWalkGainError[2][0];
  double heading_per_mm_sideways = ers7::kWalkGainError[2][1];
  double heading_per_rad = ers7::kWalkGainError[2][2];
  double position_per_mm_forward = ers7::kWalkGainError[0][0];
  double position_per_mm_sideways = ers7::kWalkGainError[1][1];
  double heading_per_sqrt_mm = 0.001;
  double position_per_sqrt_mm = 0.4;
  // A seen end's perpendicular offset: its projection's sigma, this added,
  // and a term growing with the square of its range (a small error in the
  // body's pitch moves far floor points most; MuJoCo push trial 3, seed 1:
  // ends 1 m away 40 mm off, the same in frame after frame).  The errors of
  // one standing pose repeat from frame to frame, so the estimate is never
  // taken as surer than min_sigma_* either.
  double end_floor_mm = 8.0;
  double range_sigma_mm_per_m2 = 40.0;
  double max_range_mm = 1500.0;    // ends farther than this are not used
  double min_sigma_mm = 8.0;
  double min_sigma_rad = 0.01;
  double min_segment_mm = 60.0;    // shorter segments carry too little heading
  double max_angle_rad = 0.35;     // a segment this far from a line's direction is not it
  double along_margin_mm = 150.0;  // how far past a line's ends a segment may lie
  double gate_chi2 = 13.8;         // 2 dof, 0.999
  // A segment that a second line within the gate explains nearly as well
  // (its chi-square less than this above the best's: a likelihood ratio
  // under e^3, 20) is not used.  MuJoCo pushto trial 16, seed 1: with the
  // estimate unsure across a 500 mm grid (95-135 mm, 6 deg), segments 1.4 m
  // away were matched to the neighbour of their line, and the estimate
  // jumped 500 mm.
  double ambiguity_chi2 = 6.0;
  // After this many segments in a row that no map line explains, the
  // estimate is taken as lost by that much more (a slip, a kick: the robot
  // is not where odometry carried it) so that the lines can catch it again.
  int lost_after_rejects = 12;
  double lost_sigma_mm = 50.0;
  double lost_sigma_rad = 0.1;
  // A fix counts as current this long after the last accepted segment (us).
  std::uint64_t fresh_us = 6000000;
};

struct LocaliserCounters {
  std::uint32_t segments = 0;   // floor segments offered
  std::uint32_t accepted = 0;   // matched to a map line and merged
  std::uint32_t rejected = 0;   // no map line within the gate
  std::uint32_t ambiguous = 0;  // two map lines within it, neither much better
  std::uint32_t short_ = 0;     // too short to use
  std::uint32_t far = 0;        // an end beyond max_range_mm
  std::uint32_t widened = 0;    // times lost_after_rejects widened the estimate
};

// The latest segment the localiser merged: what was seen and what it matched.
struct LandmarkObservation {
  PlaneLine seg;                 // ego frame, as offered
  control::Pose2D odom_from_ego;  // the body at the exposure (odometry frame)
  int line = -1;                 // map line it was matched to
  float d2 = 0;                  // its Mahalanobis distance squared
  float offset_a_mm = 0, offset_b_mm = 0;   // the ends' offsets from the line before the update (mm)
};

class Localiser {
 public:
  explicit Localiser(const LocaliserParams& p = {}) : p_(p) {}
  // The map, and the robot at map.start with the given 1-sigma uncertainty.
  void setMap(const LandmarkMap& map, double sigma_mm = 20.0, double sigma_rad = 0.03);
  bool active() const { return !map_.empty(); }
  const LandmarkMap& map() const { return map_; }
  // The robot starts again at `world_pose` (odometry pose `odom_pose`).
  void reset(const control::Pose2D& world_pose, const control::Pose2D& odom_pose, double sigma_mm,
             double sigma_rad);

  // The odometry's latest pose (odometry frame) and the path walked so far
  // (mm, never decreasing): moves the estimate and widens it.
  void onOdometry(const control::Pose2D& odom_pose, double distance_mm);
  // A floor segment (ego frame, projected onto z = 0) of colour class
  // `colour`, seen with the body at odom_from_ego (odometry frame, at the
  // exposure; the estimate's own pose is the latest odometry's).  Returns
  // true when it was matched to a map line and merged.
  bool observe(const PlaneLine& seg, std::uint8_t colour, const control::Pose2D& odom_from_ego,
               std::uint64_t t_us);

  // The odometry frame in the world: world_pose = worldFromOdom() * odom_pose.
  control::Pose2D worldFromOdom() const;
  control::Pose2D robot() const { return x_; }   // at the latest odometry pose
  double positionSigma() const;                  // mm (largest axis)
  double headingSigma() const;                   // rad
  // An accepted segment within fresh_us before now.
  bool fresh(std::uint64_t now_us) const { return have_fix_ && now_us - last_fix_us_ <= p_.fresh_us; }
  std::uint64_t lastFixUs() const { return last_fix_us_; }
  const LocaliserCounters& counters() const { return counters_; }
  const LocaliserParams& params() const { return p_; }
  const LandmarkObservation& lastObservation() const { return last_; }

 private:
  LocaliserParams p_;
  LandmarkMap map_;
  control::Pose2D x_;      // robot in the world at odom_
  control::Pose2D odom_;   // the latest odometry pose
  double dist_ = 0.0;      // path walked at odom_
  bool have_odom_ = false;
  double P_[3][3] = {};    // covariance of x_ (mm, mm, rad)
  // The gain errors' share since the last accepted segment (1 sigma, rad
  // and mm): they add to P_ as a sum, not as a sum of squares.
  double drift_rad_ = 0.0, drift_mm_ = 0.0;
  bool have_fix_ = false;
  std::uint64_t last_fix_us_ = 0;
  LocaliserCounters counters_;
  LandmarkObservation last_;
  int rejects_in_row_ = 0;
};

}  // namespace hakobu::vision
