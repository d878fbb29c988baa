// Head motion: executes HeadCommands (angles, a point to look at, a scan)
// within the head's joint and speed limits, one motion frame at a time.
//
//   HeadMotion head;
//   head.command(cmd);   // false: refused (bad mode or number), counted
//   head.step(joints);   // every 8 ms: writes kHeadTilt, kHeadPan, kHeadNod
//
// Targets outside the joint limits are clamped and counted in clipped();
// a look-at point no head pose can centre goes to the nearest reachable
// pose (control/head_kinematics.h) and is counted in unreachable().  Each
// joint moves at most min(command speed, its speed limit * speed_margin).
// kScan sweeps the pan between +-scan_pan_rad at the command's tilt and nod,
// then one sweep in each of the lower rows (scan_rows: the near floor, where
// a horizontal row misses a low box: one 58 mm high 230 mm ahead lies below
// the view of a head at tilt 0), then the command's row again.
// The angles commanded here are what the effector receives; vision takes
// the angles the joints actually reached from the sensor frames.
#pragma once

#include <cstdint>

#include "control/head_kinematics.h"
#include "firmware/msg/HeadCommand.h"
#include "hal/ers7/robot.h"

namespace hakobu::control {

struct HeadMotionParams {
  double look_at_tilt_rad = -0.35;   // preferred neck tilt when looking at a point
  double scan_pan_rad = 1.4;         // kScan: pan amplitude (rad)
  // kScan's lower rows (tilt, nod; rad): their centres cross the floor about
  // 350 and 200 mm ahead of the body (box-top height, standing).
  static constexpr int kScanRows = 2;
  double scan_rows[kScanRows][2] = {{-0.35, -0.10}, {-0.70, -0.26}};
  double speed_margin = 0.95;        // fraction of each joint's speed limit used
};

class HeadMotion {
 public:
  explicit HeadMotion(const HeadMotionParams& params = HeadMotionParams{});

  void reset(const HeadAngles& measured);   // start from measured angles
  bool command(const msg::HeadCommand& c);
  void step(double joints_rad[ers7::kNumJoints]);
  void hold() { target_ = current_; scanning_ = false; }   // stop where the head is

  const HeadAngles& current() const { return current_; }
  const HeadAngles& target() const { return target_; }
  bool scanning() const { return scanning_; }
  std::uint32_t clipped() const { return clipped_; }
  std::uint32_t unreachable() const { return unreachable_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  HeadMotionParams p_;
  HeadAngles current_, target_;
  double speed_ = 0;        // commanded speed limit (rad/s), 0: the joints' own
  bool scanning_ = false;
  double scan_dir_ = 1;
  int scan_row_ = 0;            // 0: the command's row, i: scan_rows[i - 1]
  HeadAngles scan_top_;         // the command's row
  std::uint32_t clipped_ = 0, unreachable_ = 0, rejected_ = 0;
};

}  // namespace hakobu::control
