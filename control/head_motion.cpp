#include "control/head_motion.h"

#include <cmath>

namespace hakobu::control {
namespace {

bool finite(float v) { return std::isfinite(v); }

double moveToward(double from, double to, double max_step) {
  const double d = to - from;
  return d > max_step ? from + max_step : (d < -max_step ? from - max_step : to);
}

}  // namespace

HeadMotion::HeadMotion(const HeadMotionParams& params) : p_(params) {}

void HeadMotion::reset(const HeadAngles& measured) {
  current_ = target_ = clampHead(measured);
  scanning_ = false;
}

bool HeadMotion::command(const msg::HeadCommand& c) {
  if (c.mode > msg::HeadCommand::kScan || !finite(c.speed_rad_s) || c.speed_rad_s < 0) {
    ++rejected_;
    return false;
  }
  HeadAngles want;
  if (c.mode == msg::HeadCommand::kLookAtPoint) {
    if (!finite(c.point_mm[0]) || !finite(c.point_mm[1]) || !finite(c.point_mm[2])) {
      ++rejected_;
      return false;
    }
    const HeadIkResult r = lookAt(Eigen::Vector3d(c.point_mm[0], c.point_mm[1], c.point_mm[2]), p_.look_at_tilt_rad);
    if (r.status != HeadIkStatus::kOk) ++unreachable_;
    want = r.angles;
  } else {
    if (!finite(c.tilt_rad) || !finite(c.pan_rad) || !finite(c.nod_rad)) {
      ++rejected_;
      return false;
    }
    want.tilt = c.tilt_rad;
    want.pan = c.mode == msg::HeadCommand::kScan ? current_.pan : static_cast<double>(c.pan_rad);
    want.nod = c.nod_rad;
    if (!headWithinLimits(want)) {
      ++clipped_;
      want = clampHead(want);
    }
  }
  scanning_ = c.mode == msg::HeadCommand::kScan;
  scan_row_ = 0;
  scan_top_ = want;
  target_ = want;
  speed_ = c.speed_rad_s;
  return true;
}

void HeadMotion::step(double joints[ers7::kNumJoints]) {
  if (scanning_) {
    const double amp = std::fmin(p_.scan_pan_rad, ers7::kJoints[ers7::kHeadPan].max_rad);
    const double dir = current_.pan >= amp - 1e-9 ? -1 : (current_.pan <= -amp + 1e-9 ? 1 : scan_dir_);
    if (dir != scan_dir_) {   // a sweep ended: the next row
      scan_dir_ = dir;
      scan_row_ = (scan_row_ + 1) % (HeadMotionParams::kScanRows + 1);
      HeadAngles row = scan_top_;
      if (scan_row_ > 0) {
        row.tilt = p_.scan_rows[scan_row_ - 1][0];
        row.nod = p_.scan_rows[scan_row_ - 1][1];
      }
      row = clampHead(row);
      target_.tilt = row.tilt;
      target_.nod = row.nod;
    }
    // Each row sweeps the whole pan: at a sweep's end the pan waits for
    // the tilt and nod to reach the next row.
    const bool in_row = current_.tilt == target_.tilt && current_.nod == target_.nod;
    target_.pan = in_row ? scan_dir_ * amp : current_.pan;
  }
  const double dt = ers7::kMotionFramePeriodUs * 1e-6;
  auto limit = [&](ers7::Joint j) {
    double s = ers7::kJoints[j].max_speed_rad_s * p_.speed_margin;
    if (speed_ > 0 && speed_ < s) s = speed_;
    return s * dt;
  };
  current_.tilt = moveToward(current_.tilt, target_.tilt, limit(ers7::kHeadTilt));
  current_.pan = moveToward(current_.pan, target_.pan, limit(ers7::kHeadPan));
  current_.nod = moveToward(current_.nod, target_.nod, limit(ers7::kHeadNod));
  joints[ers7::kHeadTilt] = current_.tilt;
  joints[ers7::kHeadPan] = current_.pan;
  joints[ers7::kHeadNod] = current_.nod;
}

}  // namespace hakobu::control
