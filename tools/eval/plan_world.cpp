#include "tools/eval/plan_world.h"

#include <algorithm>
#include <cmath>

#include "control/pilot_geometry.h"

namespace hakobu::eval {

using control::angleDiff;
using control::normalizeAngle;
using control::pilot::Footprint;
using control::pilot::Vec2;

namespace {
constexpr double kSpeedMmS = 150.0;      // executor default forward speed
constexpr double kSideSpeedMmS = 110.0;
constexpr double kTurnRadS = 1.0;
constexpr double kViewPeriodS = 0.25;

double clampd(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }
}  // namespace

PlanWorld::PlanWorld(const WorldConfig& c)
    : cfg_(c), rng_(c.seed), box_(c.box), robot_(c.robot), odo_(c.robot) {}

void PlanWorld::command(const msg::WaypointQueue& q) {
  switch (q.mode) {
    case msg::WaypointQueue::kAbort:
    case msg::WaypointQueue::kEmergencyStop:
      running_ = false;
      last_state_ = msg::WaypointStatus::kAborted;
      queue_.queue_id = q.queue_id;
      return;
    case msg::WaypointQueue::kAppend:
      if (running_) {
        for (std::uint32_t i = 0; i < q.num_waypoints && queue_.num_waypoints < msg::WaypointQueue::kMaxWaypoints; ++i)
          queue_.waypoints[queue_.num_waypoints++] = q.waypoints[i];
        queue_.queue_id = q.queue_id;
        return;
      }
      [[fallthrough]];
    default:
      queue_ = q;
      index_ = 0;
      wp_started_ = false;
      running_ = q.num_waypoints > 0;
      last_state_ = running_ ? msg::WaypointStatus::kRunning : msg::WaypointStatus::kDone;
  }
}

void PlanWorld::step(std::uint64_t now_us, double dt_s) {
  time_s_ += dt_s;
  if (!nudged_ && faults_allowed_ && cfg_.nudge_at_s >= 0.0 && time_s_ >= cfg_.nudge_at_s) {
    nudged_ = true;
    box_.pose = box_.pose * cfg_.nudge;
  }
  if (!slipped_ && faults_allowed_ && cfg_.slip_at_s >= 0.0 && time_s_ >= cfg_.slip_at_s) {
    slipped_ = true;
    robot_ = robot_ * cfg_.slip;
  }
  advanceExecutor(dt_s);
  const Footprint fp = control::pilot::defaultFootprint();
  touching_ = control::pilot::footprintTouches(box_, robot_, fp);
  maybeView(now_us);
}

void PlanWorld::advanceExecutor(double dt_s) {
  if (!running_) return;
  if (index_ >= queue_.num_waypoints) {
    running_ = false;
    last_state_ = msg::WaypointStatus::kDone;
    return;
  }
  const msg::Waypoint& w = queue_.waypoints[index_];
  if (!wp_started_) {
    wp_started_ = true;
    switch (w.kind) {
      case msg::Waypoint::kAbsolute: wp_target_ = Pose(w.x_mm, w.y_mm, w.theta_rad); break;
      case msg::Waypoint::kTurn: wp_target_ = odo_ * Pose(0.0, 0.0, w.theta_rad); break;
      case msg::Waypoint::kSidestep: wp_target_ = odo_ * Pose(0.0, w.y_mm, 0.0); break;
      default: wp_target_ = odo_ * Pose(w.x_mm, w.y_mm, w.theta_rad); break;   // egocentric, arcs as lines
    }
  }
  // Straight line in the start frame with the turn spread over it; the
  // slower of translation and rotation sets the pace.
  const Pose rel = odo_.inverse() * wp_target_;
  const double v = w.speed_mm_s > 0.0f ? w.speed_mm_s : kSpeedMmS;
  const double om = w.turn_speed_rad_s > 0.0f ? w.turn_speed_rad_s : kTurnRadS;
  const double dist = std::hypot(rel.x, rel.y);
  const double side_frac = dist > 1e-9 ? std::fabs(rel.y) / dist : 0.0;
  const double speed = v * (1.0 - side_frac) + std::min(v, kSideSpeedMmS) * side_frac;
  const double t_need = std::max(dist / speed, std::fabs(rel.theta) / om);
  if (t_need <= dt_s || (dist < 0.5 && std::fabs(rel.theta) < 0.002)) {
    moveBody(rel);
    ++index_;
    ++completed_;
    wp_started_ = false;
    if (index_ >= queue_.num_waypoints) {
      running_ = false;
      last_state_ = msg::WaypointStatus::kDone;
    }
    return;
  }
  const double f = dt_s / t_need;
  moveBody(Pose(rel.x * f, rel.y * f, rel.theta * f));
}

void PlanWorld::moveBody(const Pose& c) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double d = std::hypot(c.x, c.y);
  odo_ = odo_ * c;
  distance_mm_ += d;
  const double sq = std::sqrt(d);
  const Pose truth((c.x * (1.0 + cfg_.odo_scale_error)) + cfg_.odo_noise_mm_per_sqrt_mm * sq * n01(rng_),
                   (c.y * (1.0 + cfg_.odo_scale_error)) + cfg_.odo_noise_mm_per_sqrt_mm * sq * n01(rng_),
                   c.theta * (1.0 + cfg_.odo_turn_error) + cfg_.odo_drift_rad_per_mm * c.x +
                       cfg_.odo_noise_rad_per_sqrt_mm * (sq + 3.0 * std::sqrt(std::fabs(c.theta))) * n01(rng_));
  const Pose before = robot_;
  robot_ = robot_ * truth;
  resolveContact(before);
}

// The chest pushes the box out of itself (quasi-static pushing).  Delicate:
// its sign conventions are those of control/pilot_push_model.cpp, but the
// pressure distribution (push_c_scale), the friction bias and the slip are
// the world's own and unknown to the Pilot.
void PlanWorld::resolveContact(const Pose& before) {
  const Footprint fp = control::pilot::defaultFootprint();
  chest_contact_ = false;
  const double c = 0.27 * cfg_.push_c_scale *
                   std::sqrt(box_.size_x_mm * box_.size_x_mm + box_.size_y_mm * box_.size_y_mm);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int iter = 0; iter < 6; ++iter) {
    const Vec2 u(std::cos(robot_.theta), std::sin(robot_.theta));
    const Vec2 left(-u.y(), u.x());
    const Vec2 centre(box_.pose.x, box_.pose.y);
    // Chest samples inside the box and how deep (along the heading).
    double best_depth = 0.0, ymin = 1e30, ymax = -1e30;
    int inside = 0;
    Vec2 deepest(0.0, 0.0);
    double near_y = 0.0, near_dist = 1e30;
    const double yc = left.dot(centre - Vec2(robot_.x, robot_.y));   // box centre in the chest's y
    // The whole front edge pushes: chest and front legs.
    for (int k = 0; k <= 12; ++k) {
      const double y = -fp.half_width_mm + 2.0 * fp.half_width_mm * k / 12.0;
      const Vec2 p = Vec2(robot_.x, robot_.y) + fp.front_mm * u + y * left;
      const Vec2 l = box_.pose.inverseTransform(p);
      if (std::fabs(l.x()) >= 0.5 * box_.size_x_mm || std::fabs(l.y()) >= 0.5 * box_.size_y_mm) continue;
      // Depth: how far back along -u until the point leaves the box.
      double lo = 0.0, hi = box_.size_x_mm + box_.size_y_mm;
      for (int b = 0; b < 30; ++b) {
        const double mid = 0.5 * (lo + hi);
        const Vec2 q = box_.pose.inverseTransform(p - mid * u);
        if (std::fabs(q.x()) < 0.5 * box_.size_x_mm && std::fabs(q.y()) < 0.5 * box_.size_y_mm) lo = mid;
        else hi = mid;
      }
      ++inside;
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
      if (hi > best_depth) { best_depth = hi; deepest = p; }
      if (std::fabs(y - yc) < near_dist) { near_dist = std::fabs(y - yc); near_y = y; }
    }
    if (inside == 0 || best_depth < 0.05) break;
    chest_contact_ = true;
    if (cfg_.box_stuck) {   // the robot stalls against it; odometry keeps counting
      robot_ = before;
      return;
    }
    const double dpush = best_depth * (1.0 - cfg_.push_slip) + 0.02;
    if (cfg_.push_slip > 0.0) robot_ = robot_ * Pose(-best_depth * cfg_.push_slip, 0.0, 0.0);
    double vx, vy, om;
    if (yc >= ymin && yc <= ymax && inside >= 2) {   // line contact spanning the centre: stable pushing
      vx = dpush;
      vy = 0.0;
      om = 0.0;
    } else {
      const Vec2 p = Vec2(robot_.x, robot_.y) + fp.front_mm * u + near_y * left;
      const Vec2 r = p - centre;
      const double rx = u.dot(r), ry = left.dot(r);
      const double dd = c * c + rx * rx + ry * ry;
      vx = (c * c + rx * rx) * dpush / dd;
      vy = rx * ry * dpush / dd;
      om = (rx * vy - ry * vx) / (c * c);
    }
    (void)deepest;
    om += cfg_.push_rot_bias_rad_per_mm * dpush +
          cfg_.push_rot_noise_rad_per_sqrt_mm * std::sqrt(dpush) * n01(rng_);
    const Vec2 dc = vx * u + vy * left;
    box_.pose = Pose(box_.pose.x + dc.x(), box_.pose.y + dc.y(), box_.pose.theta + om);
  }
  // Any other overlap (a side or the rear brushing the box) shoves the box
  // along with the body's motion when the body moves toward it.
  if (!chest_contact_ && !cfg_.box_stuck && control::pilot::footprintTouches(box_, robot_, fp)) {
    const Vec2 d(robot_.x - before.x, robot_.y - before.y);
    const Vec2 to_box(box_.pose.x - robot_.x, box_.pose.y - robot_.y);
    if (d.dot(to_box) > 0.0) {
      const Vec2 step = 0.25 * d;
      for (int i = 0; i < 8 && control::pilot::footprintTouches(box_, robot_, fp); ++i)
        box_.pose = Pose(box_.pose.x + step.x(), box_.pose.y + step.y(), box_.pose.theta);
    }
  }
}

void PlanWorld::maybeView(std::uint64_t now_us) {
  have_view_ = false;
  if (time_s_ < next_view_s_) return;
  next_view_s_ = time_s_ + kViewPeriodS;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  if (cfg_.frame_drop > 0.0 && u01(rng_) < cfg_.frame_drop) return;
  if (cfg_.occlusion_from_s >= 0.0 && time_s_ >= cfg_.occlusion_from_s && time_s_ < cfg_.occlusion_to_s) return;
  if (cfg_.box_removed_at_s >= 0.0 && time_s_ >= cfg_.box_removed_at_s) return;
  // Field of regard: head pan +-93 deg plus half the field of view.
  const Vec2 rel = robot_.inverseTransform(Vec2(box_.pose.x, box_.pose.y));
  const double bearing = std::atan2(rel.y(), rel.x());
  const double dist = rel.norm();
  if (std::fabs(bearing) > 2.1 || dist > 2500.0) return;
  const double gap = control::pilot::outlineDistance(box_, Vec2(robot_.x, robot_.y));
  const double close = gap < 200.0 ? 1.6 : 1.0;   // the near line is hard to see up close
  const double sp = (cfg_.obs_sigma_mm + cfg_.obs_sigma_per_m * dist / 1000.0) * close;
  // The odometry frame differs from the world by the accumulated odometry error.
  const Pose odom_from_world = odo_ * robot_.inverse();
  const Pose seen = odom_from_world * box_.pose;
  view_ = msg::TargetModel{};
  view_.frame_number = ++views_;
  view_.views = views_;
  view_.timestamp_us = now_us;
  view_.present = 1;
  view_.resolved = 1;
  view_.x_mm = static_cast<float>(seen.x + sp * n01(rng_));
  view_.y_mm = static_cast<float>(seen.y + sp * n01(rng_));
  view_.orientation_rad = static_cast<float>(normalizeAngle(seen.theta + cfg_.obs_sigma_rad * close * n01(rng_)));
  view_.length_mm = static_cast<float>(box_.size_y_mm + cfg_.obs_size_bias_mm);   // along the box's y
  view_.width_mm = static_cast<float>(box_.size_x_mm + cfg_.obs_size_bias_mm);    // along its x
  view_.height_mm = static_cast<float>(cfg_.box_height_mm);
  view_.confidence = static_cast<float>(clampd(1.0 - dist / 3000.0, 0.1, 1.0));
  for (int i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    view_.points[i].valid = 1;
    view_.points[i].observations = 1;
    view_.points[i].sigma_mm = static_cast<float>(sp);
  }
  have_view_ = true;
}

msg::Odometry PlanWorld::odometry() const {
  msg::Odometry o{};
  o.timestamp_us = static_cast<std::uint64_t>(time_s_ * 1e6);
  o.x_mm = static_cast<float>(odo_.x);
  o.y_mm = static_cast<float>(odo_.y);
  o.theta_rad = static_cast<float>(odo_.theta);
  o.distance_mm = static_cast<float>(distance_mm_);
  o.body_height_mm = 110.0f;
  return o;
}

msg::WaypointStatus PlanWorld::status() const {
  msg::WaypointStatus s{};
  s.timestamp_us = static_cast<std::uint64_t>(time_s_ * 1e6);
  s.queue_id = queue_.queue_id;
  s.state = running_ ? static_cast<std::uint8_t>(msg::WaypointStatus::kRunning) : last_state_;
  s.current = static_cast<std::uint8_t>(index_);
  s.remaining = static_cast<std::uint8_t>(queue_.num_waypoints > index_ ? queue_.num_waypoints - index_ : 0);
  s.completed = completed_;
  return s;
}

bool PlanWorld::view(msg::TargetModel* out) const {
  if (!have_view_) return false;
  *out = view_;
  return true;
}

}  // namespace hakobu::eval
