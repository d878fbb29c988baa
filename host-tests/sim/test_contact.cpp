// Contact between the kinematic robot and the free box (kinematic mode):
// the box moves with what pushes it and stops when that stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "tools/sim/mjcf.h"
#include "tools/sim/robot_geometry.h"
#include "tools/sim/world.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {

constexpr double kDeg = 180.0 / ers7::kPi;

// Drives the robot as the simulator does: each 8 ms motion frame takes new
// joint angles, which the four physics steps reach linearly, while the
// body moves at (vx, omega) in its own frame.
struct Drive {
  World& w;
  PlanePose pose;
  double joints[ers7::kNumJoints] = {};
  double max_contact_n = 0;   // largest total normal force of the robot on the box in one step
  int contact_steps = 0;

  Drive(World& world, const PlanePose& start, double tilt) : w(world), pose(start) {
    joints[ers7::kHeadTilt] = tilt;
    for (int i = 0; i < 12; ++i) joints[3 + i] = kDefaultStanceRad[i];
    w.placeRobot(pose, joints);
    w.placeRobot(pose, joints);
  }
  double robotBoxNormalN() {
    mjModel* m = w.model();
    mjData* d = w.data();
    const int box = mj_name2id(m, mjOBJ_BODY, "box");
    double sum = 0;
    for (int i = 0; i < d->ncon; ++i) {
      const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
      if ((b1 == box) == (b2 == box)) continue;
      const int other = b1 == box ? b2 : b1;
      if (other == 0) continue;   // the floor
      double f[6];
      mj_contactForce(m, d, i, f);
      sum += f[0];
    }
    return sum;
  }
  // `frame(t, joints)` may change the joints each motion frame.
  void run(double seconds, double vx_mm_s, double omega_rad_s,
           const std::function<void(double, double*)>& frame = nullptr) {
    const int frames = static_cast<int>(std::lround(seconds / 0.008));
    for (int f = 0; f < frames; ++f) {
      double from[ers7::kNumJoints], to[ers7::kNumJoints];
      std::copy(joints, joints + ers7::kNumJoints, from);
      std::copy(joints, joints + ers7::kNumJoints, to);
      if (frame) frame(w.timeS(), to);
      for (int k = 1; k <= 4; ++k) {
        pose.theta_rad += omega_rad_s * kPhysicsStepS;
        pose.x_mm += std::cos(pose.theta_rad) * vx_mm_s * kPhysicsStepS;
        pose.y_mm += std::sin(pose.theta_rad) * vx_mm_s * kPhysicsStepS;
        for (int j = 0; j < ers7::kNumJoints; ++j) joints[j] = from[j] + (to[j] - from[j]) * k / 4.0;
        w.placeRobot(pose, joints);
        w.step();
        const double n = robotBoxNormalN();
        max_contact_n = std::max(max_contact_n, n);
        contact_steps += w.robotBoxContacts() > 0;
      }
    }
  }
};

// A trot-like leg motion: the diagonal pairs swing their rotators and lift
// their knees in opposition at 1.8 Hz (the kinematic legs move while the
// body glides, as in the simulator).
void trot(double t, double* j) {
  const double ph = 2 * ers7::kPi * 1.8 * t;
  for (int l = 0; l < 4; ++l) {
    const double s = (l == 0 || l == 3) ? std::sin(ph) : -std::sin(ph);
    j[3 + 3 * l + 0] = kDefaultStanceRad[3 * l + 0] + 0.15 * s;
    j[3 + 3 * l + 2] = kDefaultStanceRad[3 * l + 2] + 0.15 * std::max(0.0, s);
  }
}

struct BoxCase {
  double mass_kg, friction;
};

}  // namespace

// The robot walks into the box at 100 mm/s, pushes it about 200 mm and
// stops.  On a floor with friction 0.35-0.65 a box moving at 0.1 m/s
// stops within v^2 / (2 mu g) = 1.5 mm once its pusher stops.
TEST(SimContact, PushedBoxStopsWhenThePusherStops) {
  for (BoxCase c : {BoxCase{0.2, 0.35}, BoxCase{0.4, 0.5}, BoxCase{0.6, 0.65}}) {
    for (bool legs : {false, true}) {
      WorldSpec spec;
      spec.box.x_mm = 320;
      spec.box.theta_rad = ers7::kPi;
      spec.box.mass_kg = c.mass_kg;
      spec.box.friction = c.friction;
      World w(spec);
      Drive d(w, PlanePose{}, -0.3);
      const PlanePose b0 = w.boxPose();
      d.run(3.0, 100.0, 0.0, legs ? trot : nullptr);   // contact after about 0.9 s
      const PlanePose at_stop = w.boxPose();
      d.run(1.5, 0.0, 0.0);
      const PlanePose end = w.boxPose();
      const double pushed = at_stop.x_mm - b0.x_mm;
      const double slide = std::hypot(end.x_mm - at_stop.x_mm, end.y_mm - at_stop.y_mm);
      const double turn = std::abs(std::remainder(end.theta_rad - at_stop.theta_rad, 2 * ers7::kPi)) * kDeg;
      std::printf("box %.1f kg mu %.2f legs %s: pushed %.1f mm, after the stop %.2f mm %.2f deg; "
                  "largest push %.1f N\n", c.mass_kg, c.friction, legs ? "trotting" : "still", pushed, slide, turn,
                  d.max_contact_n);
      EXPECT_GT(pushed, 150.0);
      EXPECT_LT(slide, 3.0) << c.mass_kg << " kg, mu " << c.friction << (legs ? ", trotting" : "");
      EXPECT_LT(turn, 1.0) << c.mass_kg << " kg, mu " << c.friction << (legs ? ", trotting" : "");
    }
  }
}

// The head scans, tilting down onto a tall box whose face the chest
// touches: the kinematic head would drive into a box the floor holds up.
// Its servos stall instead (ers7::kServoStallTorqueNm): the box feels
// bounded forces, is not thrown, and stops when the head does.
TEST(SimContact, HeadPressingOnTheBoxIsBoundedByItsServos) {
  for (double tilt_end : {-0.8, -1.2}) {
    WorldSpec spec;
    spec.box.x_mm = 100 + 130 + 2;   // the near face 2 mm ahead of the chest
    spec.box.theta_rad = ers7::kPi;
    spec.box.height_mm = 150;
    World w(spec);
    Drive d(w, PlanePose{}, 0.0);
    const PlanePose b0 = w.boxPose();
    const double t0 = w.timeS();
    double peak_mm_s = 0;
    PlanePose prev = b0;
    d.run(3.0, 0, 0, [&](double t, double* j) {
      const double u = t - t0;
      j[ers7::kHeadTilt] = std::max(tilt_end, -1.0 * u);
      j[ers7::kHeadPan] = 1.2 * std::sin(2.5 * u);
      j[ers7::kHeadNod] = 0.4 * std::sin(1.3 * u);
      const PlanePose b = w.boxPose();
      peak_mm_s = std::max(peak_mm_s, std::hypot(b.x_mm - prev.x_mm, b.y_mm - prev.y_mm) / 0.008);
      prev = b;
    });
    // The head comes back up, off the box, and stays there.
    d.run(1.0, 0, 0, [](double, double* j) {
      j[ers7::kHeadTilt] = std::min(0.0, j[ers7::kHeadTilt] + 0.02);
      j[ers7::kHeadPan] *= 0.9;
      j[ers7::kHeadNod] *= 0.9;
    });
    const PlanePose b1 = w.boxPose();
    d.run(1.0, 0, 0);
    const PlanePose b2 = w.boxPose();
    const double during = std::hypot(b1.x_mm - b0.x_mm, b1.y_mm - b0.y_mm);
    const double after = std::hypot(b2.x_mm - b1.x_mm, b2.y_mm - b1.y_mm);
    std::printf("head tilting to %.1f rad: box moved %.1f mm, turned %.1f deg, peak %.0f mm/s, %.2f mm after; "
                "%d contact steps, %ld stalled\n", tilt_end, during,
                std::remainder(b1.theta_rad - b0.theta_rad, 2 * ers7::kPi) * kDeg, peak_mm_s, after, d.contact_steps,
                w.contactStats().stalled_steps);
    EXPECT_GT(d.contact_steps, 100);
    // Kinematic heads with unbounded force threw this box at 875 mm/s and
    // 316 mm (tilt -1.2); pressing with the stall torque, 55 mm/s and 15 mm.
    EXPECT_LT(peak_mm_s, 150.0);
    EXPECT_LT(during, 40.0);
    EXPECT_LT(after, 1.0);
    EXPECT_LT(w.boxTilt(), 0.1);
  }
}
