#include "control/waypoint_executor.h"

#include <cmath>

namespace hakobu::control {
namespace {

double clampAbs(double v, double m) { return v > m ? m : (v < -m ? -m : v); }
double sign(double v) { return v < 0 ? -1.0 : 1.0; }
bool finite(float v) { return std::isfinite(v); }

// Rotates a direction by -theta: odometry frame to body frame.
Eigen::Vector2d toBody(const Eigen::Vector2d& v, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

constexpr double kMaxDistanceMm = 1e5;   // a waypoint further than 100 m is a mistake
constexpr double kMaxAngleRad = 100.0;

}  // namespace

WaypointExecutor::WaypointExecutor(const ExecutorLimits& limits) : limits_(limits) {}

bool WaypointExecutor::valid(const msg::Waypoint& w) const {
  if (w.kind > msg::Waypoint::kArc) return false;
  if (!finite(w.x_mm) || !finite(w.y_mm) || !finite(w.theta_rad) || !finite(w.arc_radius_mm) ||
      !finite(w.speed_mm_s) || !finite(w.turn_speed_rad_s))
    return false;
  if (std::fabs(w.x_mm) > kMaxDistanceMm || std::fabs(w.y_mm) > kMaxDistanceMm ||
      std::fabs(w.arc_radius_mm) > kMaxDistanceMm || std::fabs(w.theta_rad) > kMaxAngleRad)
    return false;
  return w.speed_mm_s >= 0 && w.turn_speed_rad_s >= 0;
}

void WaypointExecutor::clearPlan() {
  head_ = count_ = 0;
  active_ = false;
  progress_ = 0;
}

void WaypointExecutor::emergencyStop() {
  clearPlan();
  cmd_ = WalkVelocity{};
  state_ = msg::WaypointStatus::kStopped;
}

bool WaypointExecutor::apply(const msg::WaypointQueue& q, const Pose2D& now) {
  (void)now;
  const bool has_list = q.mode == msg::WaypointQueue::kAppend || q.mode == msg::WaypointQueue::kReplace;
  if (q.mode > msg::WaypointQueue::kEmergencyStop ||
      (has_list && q.num_waypoints > msg::WaypointQueue::kMaxWaypoints)) {
    ++rejected_;
    return false;
  }
  if (has_list) {
    for (std::uint32_t i = 0; i < q.num_waypoints; ++i)
      if (!valid(q.waypoints[i])) {
        ++rejected_;
        return false;
      }
  }
  switch (q.mode) {
    case msg::WaypointQueue::kEmergencyStop:
      emergencyStop();
      queue_id_ = q.queue_id;
      return true;
    case msg::WaypointQueue::kAbort:
      clearPlan();
      state_ = msg::WaypointStatus::kAborted;
      queue_id_ = q.queue_id;
      return true;
    case msg::WaypointQueue::kReplace:
      clearPlan();
      current_index_ = 0;
      break;
    default:   // kAppend
      if (count_ + q.num_waypoints > kCapacity) {
        ++rejected_;
        return false;
      }
      if (state_ != msg::WaypointStatus::kRunning) current_index_ = 0;
      break;
  }
  for (std::uint32_t i = 0; i < q.num_waypoints; ++i) plan_[(head_ + count_++) % kCapacity] = q.waypoints[i];
  queue_id_ = q.queue_id;
  if (remaining() > 0) state_ = msg::WaypointStatus::kRunning;
  else if (q.mode == msg::WaypointQueue::kReplace) state_ = msg::WaypointStatus::kDone;
  return true;
}

void WaypointExecutor::activate(const Pose2D& now) {
  wp_ = plan_[head_];
  head_ = (head_ + 1) % kCapacity;
  --count_;
  active_ = true;
  progress_ = 0;
  start_ = now;
  turned_ = 0;
  last_theta_ = now.theta;
  translation_done_ = false;
  const double vmax = limits_.max_vx_mm_s > limits_.max_vy_mm_s ? limits_.max_vx_mm_s : limits_.max_vy_mm_s;
  if (wp_.speed_mm_s == 0) wp_.speed_mm_s = static_cast<float>(vmax);
  if (wp_.speed_mm_s > vmax) {
    wp_.speed_mm_s = static_cast<float>(vmax);
    ++clipped_;
  }
  if (wp_.turn_speed_rad_s == 0) wp_.turn_speed_rad_s = static_cast<float>(limits_.max_omega_rad_s);
  if (wp_.turn_speed_rad_s > limits_.max_omega_rad_s) {
    wp_.turn_speed_rad_s = static_cast<float>(limits_.max_omega_rad_s);
    ++clipped_;
  }
  if (wp_.kind == msg::Waypoint::kArc && wp_.arc_radius_mm == 0) wp_.kind = msg::Waypoint::kTurn;
  const double x = wp_.x_mm, y = wp_.y_mm, th = wp_.theta_rad, r = wp_.arc_radius_mm;
  switch (wp_.kind) {
    case msg::Waypoint::kEgocentric: goal_ = now * Pose2D(x, y, th); break;
    case msg::Waypoint::kAbsolute: goal_ = Pose2D(x, y, th); break;
    case msg::Waypoint::kTurn: goal_ = now * Pose2D(0, 0, th); break;
    case msg::Waypoint::kSidestep: goal_ = now * Pose2D(0, y, 0); break;
    default: {   // kArc
      goal_ = now * Pose2D(r * std::sin(th), r * (1 - std::cos(th)), th);
      arc_centre_ = now.transform(Eigen::Vector2d(0, r));
      const Eigen::Vector2d d = now.translation() - arc_centre_;
      arc_last_bearing_ = std::atan2(d.y(), d.x());
      arc_swept_ = 0;
      break;
    }
  }
  metric0_ = 0;
  bool reached = false;
  track(now, &reached);   // sets metric0_ from the first distance-to-go
}

double WaypointExecutor::profile(double remaining, double max_speed, double accel, double gain) const {
  double v = max_speed;
  const double brake = std::sqrt(2.0 * 0.8 * accel * remaining);   // stop within the distance left
  if (brake < v) v = brake;
  if (gain * remaining < v) v = gain * remaining;
  return v;
}

WalkVelocity WaypointExecutor::pointControl(const Pose2D& now, const Eigen::Vector2d& target,
                                            double heading_error, double speed, double turn_speed) const {
  WalkVelocity v;
  const Eigen::Vector2d e = now.inverseTransform(target);
  const double d = e.norm();
  if (d > 1e-9) {
    const double s = profile(d, speed, limits_.accel_mm_s2, limits_.position_gain_per_s);
    double vx = e.x() / d * s, vy = e.y() / d * s;
    // Keep the direction inside the elliptical translation envelope.
    const double n = std::hypot(vx / limits_.max_vx_mm_s, vy / limits_.max_vy_mm_s);
    if (n > 1) {
      vx /= n;
      vy /= n;
    }
    v.vx_mm_s = vx;
    v.vy_mm_s = vy;
  }
  v.omega_rad_s = sign(heading_error) * profile(std::fabs(heading_error), turn_speed, limits_.accel_rad_s2,
                                                limits_.heading_gain_per_s);
  return v;
}

WalkVelocity WaypointExecutor::track(const Pose2D& now, bool* reached) {
  turned_ += angleDiff(now.theta, last_theta_);
  last_theta_ = now.theta;
  const double speed = wp_.speed_mm_s, turn_speed = wp_.turn_speed_rad_s;
  // Aim at half the tolerance: the stop after "reached" still drifts a little.
  const double tol = 0.5 * limits_.position_tolerance_mm, atol = 0.5 * limits_.heading_tolerance_rad;
  const double w = limits_.turn_weight_mm_per_rad;
  const double dist = (goal_.translation() - now.translation()).norm();
  double heading_error = 0;   // rad still to turn
  double metric = 0;          // distance-to-go for progress (mm)
  WalkVelocity v;
  switch (wp_.kind) {
    case msg::Waypoint::kAbsolute: {
      if (wp_.hold_heading && !translation_done_ && dist < tol) translation_done_ = true;
      const double final_error = angleDiff(goal_.theta, now.theta);
      heading_error = (wp_.hold_heading && !translation_done_) ? angleDiff(start_.theta, now.theta) : final_error;
      v = pointControl(now, goal_.translation(), heading_error, speed, turn_speed);
      metric = dist + w * std::fabs(final_error);
      *reached = dist < tol && std::fabs(final_error) < atol;
      break;
    }
    case msg::Waypoint::kArc: {
      const double r = wp_.arc_radius_mm;
      const Eigen::Vector2d d = now.translation() - arc_centre_;
      const double radius_now = d.norm();
      const double bearing = std::atan2(d.y(), d.x());
      arc_swept_ += angleDiff(bearing, arc_last_bearing_);   // equals the heading change along the arc
      arc_last_bearing_ = bearing;
      const double to_sweep = wp_.theta_rad - arc_swept_;
      heading_error = wp_.theta_rad - turned_;
      if (std::fabs(r * to_sweep) < 6 * tol || radius_now < 1e-6) {
        v = pointControl(now, goal_.translation(), heading_error, speed, turn_speed);
      } else {
        double vf = profile(std::fabs(r * to_sweep), speed, limits_.accel_mm_s2, limits_.position_gain_per_s);
        if (vf > limits_.max_vx_mm_s) vf = limits_.max_vx_mm_s;
        if (vf / std::fabs(r) > turn_speed) vf = turn_speed * std::fabs(r);
        vf *= sign(to_sweep) * sign(r);   // forward when r and the sweep agree
        const double eh = arc_swept_ - turned_;   // reference heading minus heading
        const Eigen::Vector2d radial = toBody(d / radius_now, now.theta) *
                                       (-limits_.position_gain_per_s * (radius_now - std::fabs(r)));
        v.vx_mm_s = vf * std::cos(eh) + radial.x();
        v.vy_mm_s = vf * std::sin(eh) + radial.y();
        v.omega_rad_s = vf / r + limits_.heading_gain_per_s * eh;
      }
      metric = std::fabs(r * to_sweep) + (std::fabs(r * to_sweep) < 6 * tol ? dist : 0) + w * std::fabs(heading_error);
      *reached = dist < tol && std::fabs(heading_error) < atol;
      break;
    }
    default: {   // egocentric, turn, sidestep: a point goal and a total turn
      const double total = wp_.kind == msg::Waypoint::kSidestep ? 0.0 : static_cast<double>(wp_.theta_rad);
      heading_error = total - turned_;
      v = pointControl(now, goal_.translation(), heading_error, speed, turn_speed);
      metric = dist + w * std::fabs(heading_error);
      *reached = dist < tol && std::fabs(heading_error) < atol;
      break;
    }
  }
  if (metric0_ <= 0) metric0_ = metric;
  const double p = metric0_ > 0 ? 1.0 - metric / metric0_ : 1.0;
  if (p > progress_) progress_ = p > 1 ? 1 : p;
  if (*reached) progress_ = 1;
  return v;
}

WalkVelocity WaypointExecutor::limit(const WalkVelocity& want, double dt_s) const {
  const double dv = limits_.accel_mm_s2 * dt_s, dw = limits_.accel_rad_s2 * dt_s;
  WalkVelocity w{clampAbs(want.vx_mm_s, limits_.max_vx_mm_s), clampAbs(want.vy_mm_s, limits_.max_vy_mm_s),
                 clampAbs(want.omega_rad_s, limits_.max_omega_rad_s)};
  if (envelope_) w = envelope_(envelope_ctx_, w);
  // Moving from one point of a convex envelope toward another stays inside it.
  WalkVelocity out;
  out.vx_mm_s = cmd_.vx_mm_s + clampAbs(w.vx_mm_s - cmd_.vx_mm_s, dv);
  out.vy_mm_s = cmd_.vy_mm_s + clampAbs(w.vy_mm_s - cmd_.vy_mm_s, dv);
  out.omega_rad_s = cmd_.omega_rad_s + clampAbs(w.omega_rad_s - cmd_.omega_rad_s, dw);
  return out;
}

WalkVelocity WaypointExecutor::step(const Pose2D& now, double dt_s) {
  if (state_ == msg::WaypointStatus::kStopped || !(dt_s > 0)) {
    if (state_ == msg::WaypointStatus::kStopped) cmd_ = WalkVelocity{};
    return cmd_;
  }
  WalkVelocity want;
  for (std::size_t guard = 0; guard <= kCapacity; ++guard) {
    if (!active_) {
      if (count_ == 0) break;
      activate(now);
    }
    bool reached = false;
    want = track(now, &reached);
    if (!reached) break;
    active_ = false;
    ++completed_;
    want = WalkVelocity{};
    if (count_ == 0) {
      state_ = msg::WaypointStatus::kDone;
      break;
    }
    ++current_index_;
  }
  cmd_ = limit(want, dt_s);
  return cmd_;
}

void WaypointExecutor::fillStatus(msg::WaypointStatus* out, std::uint64_t timestamp_us) const {
  *out = msg::WaypointStatus{};
  out->timestamp_us = timestamp_us;
  out->queue_id = queue_id_;
  out->state = state_;
  out->current = static_cast<std::uint8_t>(current_index_ > 255 ? 255 : current_index_);
  const std::size_t rem = remaining();
  out->remaining = static_cast<std::uint8_t>(rem > 255 ? 255 : rem);
  out->progress = static_cast<float>(active_ ? progress_ : (state_ == msg::WaypointStatus::kDone ? 1.0 : 0.0));
  out->completed = completed_;
  out->clipped = clipped_;
}

}  // namespace hakobu::control
