// View planning in the MuJoCo closed loop with the real head kinematics:
// HeadCommand -> Locomotion's head motion -> simulated joints -> camera ->
// Vision (joint angles at exposure from the sensor frames) -> Cognition.
// From starts where only part of the box is in view, the head's looks
// complete the model within a bounded time, inside the joint limits, and the
// model is accurate; where points lie beyond the head's reach the planner
// stops and names them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hal/ers7/robot.h"
#include "host-tests/viewplan/viewplan_run.h"

namespace {

using namespace hakobu;
using viewplan::Outcome;
using viewplan::Start;

constexpr std::uint8_t kAll = (1u << vision::kNumFeatures) - 1;

class PartialStart : public ::testing::TestWithParam<int> {};

TEST_P(PartialStart, ViewPlanningCompletesAnAccurateModelWithinTheHeadsLimits) {
  const Start s = viewplan::fixedStarts()[static_cast<std::size_t>(GetParam())];
  viewplan::RunOptions o;
  o.max_s = 12;
  const Outcome r = viewplan::run(s, o);
  std::printf("%s\n", r.text.c_str());
  ASSERT_TRUE(r.model) << r.text;
  // It started from a partial view and the head had to move to finish.
  EXPECT_TRUE(r.first_partial) << r.text;
  EXPECT_GE(r.head_commands, 1u) << r.text;
  // Complete, within the bound.
  EXPECT_EQ(r.valid, kAll) << r.text;
  EXPECT_EQ(r.status, vision::ViewPlan::Status::kComplete) << r.text;
  EXPECT_GT(r.complete_s, 0) << r.text;
  EXPECT_LT(r.complete_s, 10.0) << r.text;
  // Every 8 ms head sample within the joint limits of hal/ers7/robot.h
  // (1 urad: the sensor frames' resolution).
  EXPECT_GT(r.joint_samples, 100u);
  EXPECT_LE(r.worst_limit_excess_rad, 1e-6) << r.text;
  // Accurate against the truth.
  EXPECT_TRUE(r.resolved) << r.text;
  EXPECT_LT(std::fabs(r.length_err_mm), 10.0) << r.text;
  EXPECT_LT(std::fabs(r.width_err_mm), 10.0) << r.text;
  EXPECT_LT(std::fabs(r.heading_err_deg), 4.0) << r.text;
  EXPECT_LT(r.centre_err_mm, 15.0) << r.text;
  for (int i = 0; i < vision::kNumFeatures; ++i) EXPECT_LT(r.point_err_mm[i], 25.0) << "point " << i << ": " << r.text;
}

INSTANTIATE_TEST_SUITE_P(Starts, PartialStart, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return viewplan::fixedStarts()[static_cast<std::size_t>(i.param)].name;
                         });

// The box behind the robot's left shoulder: its near line can be looked at,
// its far line lies beyond what the head can turn to.  The planner stops,
// names every point it cannot see and why, and those are the points the
// head truly cannot reach; the others are valid.
TEST(ViewPlanning, StopsAndNamesThePointsBeyondThePanLimit) {
  Start s;
  s.name = "beyond_pan_limit";
  s.box_x_mm = -80;
  s.box_y_mm = 430;
  s.box_theta_deg = 0;
  s.box_length_mm = 250;
  s.box_width_mm = 200;
  s.head_deg[0] = 0;
  s.head_deg[1] = 88;
  s.head_deg[2] = -10;
  viewplan::RunOptions o;
  o.max_s = 10;
  const Outcome r = viewplan::run(s, o);
  std::printf("%s\n", r.text.c_str());
  ASSERT_TRUE(r.model) << r.text;
  EXPECT_EQ(r.status, vision::ViewPlan::Status::kStuck) << r.text;
  EXPECT_GT(r.stopped_s, 0) << r.text;
  EXPECT_NE(r.truly_unreachable, 0) << r.text;   // the start is built so
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    const bool valid = r.valid & (1u << i), given_up = r.unseeable & (1u << i);
    EXPECT_TRUE(valid != given_up) << "point " << i << " is neither valid nor reported: " << r.text;
    if (given_up) {
      EXPECT_EQ(r.reason[i], vision::Unseeable::kOutOfHeadRange) << "point " << i << ": " << r.text;
      EXPECT_TRUE(r.truly_unreachable & (1u << i)) << "point " << i << " was reachable: " << r.text;
    }
  }
  EXPECT_LE(r.worst_limit_excess_rad, 1e-6) << r.text;
}

// The projection is given the measured head at exposure, never the
// commanded one, and a moving head does not smear the model: the LineSets
// taken while the head moved can carry angles up to a sensor frame old
// (the Vision object uses the newest sample when the exposure is newer),
// but every view merged was taken with the head where its angles say.
TEST(ViewPlanning, MergesOnlyViewsWhoseHeadAnglesAreThoseAtExposure) {
  const Start s = viewplan::fixedStarts()[1];
  viewplan::RunOptions o;
  o.max_s = 8;
  const Outcome r = viewplan::run(s, o);
  std::printf("%s\n  exposure: %u LineSets, %u off by > 0.01 rad (worst %.4f rad); %u merged views checked, worst %.5f rad\n",
              r.text.c_str(), r.line_sets, r.stale_line_sets, r.exposure_err_rad, r.merged_checked,
              r.merged_exposure_err_rad);
  EXPECT_GT(r.line_sets, 30u);
  EXPECT_GE(r.head_commands, 1u) << r.text;   // the head did move during the run
  EXPECT_GT(r.merged_checked, 10u) << r.text;
  EXPECT_LT(r.merged_exposure_err_rad, 2e-3) << r.text;
  EXPECT_GT(r.unsettled, 0u) << r.text;       // views were held back while the head moved
  EXPECT_LE(r.merged + r.unsettled, r.views) << r.text;
}

}  // namespace

// The simulator renders through OSMesa, whose own allocations outlive the
// test (as in host-tests/sim/test_camera.cpp).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa\n"; }
