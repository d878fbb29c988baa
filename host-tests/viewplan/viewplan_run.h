// View planning in the MuJoCo closed loop: the robot stands at a start where
// only part of the box is in view; the Cognition object's view planning
// moves the head (HeadCommand -> Locomotion's head motion -> simulated
// joints -> camera -> Vision -> Cognition) until all six feature points are
// valid or the planner stops and says which points cannot be seen and why.
//
// Shared by the test (test_viewplan) and the bench (bench_viewplan).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vision/target_view.h"

namespace hakobu::viewplan {

struct Start {
  std::string name;
  double box_x_mm = 600, box_y_mm = 0, box_theta_deg = 0;
  double box_length_mm = 300, box_width_mm = 200;
  double head_deg[3] = {-20, 0, 0};   // tilt, pan, nod at the start
  double robot_x_mm = 0, robot_y_mm = 0, robot_theta_deg = 0;
  bool shadows = false;
};

struct RunOptions {
  double max_s = 12;        // simulated seconds at most
  std::uint64_t seed = 1;
  bool render = true;
  double tape_top_mm = 0;   // the simulator's tape surface above the box top (0.3 mm thin tape: none; see run())
};

// What one run showed, scored against the simulator's ground truth.
struct Outcome {
  bool model = false;                // a model exists at the end
  vision::ViewPlan::Status status = vision::ViewPlan::Status::kNoModel;   // final plan
  std::uint8_t valid = 0;            // bit per FeatureId valid at the end
  std::uint8_t unseeable = 0;        // bit per FeatureId the planner gave up on
  vision::Unseeable reason[vision::kNumFeatures] = {};
  double complete_s = -1;            // simulated time all six became valid (-1: never)
  double stopped_s = -1;             // time the planner first said complete/stuck (-1: never)
  std::uint32_t head_commands = 0;   // HeadCommands Cognition sent (looks)
  std::uint32_t views = 0, merged = 0, unsettled = 0;   // views seen / merged / skipped (head moving)
  // Head joints: every 8 ms sample in the sensor frames against the limits
  // of hal/ers7/robot.h (rad beyond the nearest limit; 0 = always inside).
  double worst_limit_excess_rad = 0;
  std::uint32_t joint_samples = 0;
  double max_head_speed_rad_s = 0;   // fastest head joint between samples
  // The head angles each LineSet carries (what the projection uses)
  // against the head the camera really had at that exposure (the
  // simulator's joints): the largest difference over all LineSets and over
  // those whose view was merged, and how many LineSets were off by more
  // than 0.01 rad (taken while the head moved, with angles not yet updated).
  double exposure_err_rad = 0, merged_exposure_err_rad = 0;
  std::uint32_t line_sets = 0, stale_line_sets = 0, merged_checked = 0;
  std::uint8_t first_valid = 0;      // bit per FeatureId valid in the first model
  bool first_partial = false;        // the first model lacked some valid point
  // Final model against the truth (world frame; the robot stands at its start).
  double length_err_mm = 0, width_err_mm = 0, heading_err_deg = 0, centre_err_mm = 0;
  double point_err_mm[vision::kNumFeatures] = {};   // valid points only (else 0)
  bool resolved = false;
  // Points whose true position the head kinematics cannot centre (lookAt
  // not kOk), for checking the planner's "out of the head's range".
  std::uint8_t truly_unreachable = 0;
  std::string text;   // a one-line account for failure messages
};

Outcome run(const Start& s, const RunOptions& o = {});

// True feature points of a start's box (world frame, mm), FeatureId order.
void truePoints(const Start& s, double out[vision::kNumFeatures][2]);

// The partial-view starts the test and the bench use; `seed` draws the
// bench's random starts (one end out of the image, box close and wide,
// box off to one side near the pan limit).
std::vector<Start> fixedStarts();
Start randomStart(std::uint64_t seed, int kind);

}  // namespace hakobu::viewplan
