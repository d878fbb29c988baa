#include "control/pilot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hakobu::control {

using pilot::Box;
using pilot::GotoParams;
using pilot::GotoStep;
using pilot::LineOfAction;
using pilot::Pose;
using pilot::PushPrimitive;
using pilot::PushResponse;
using pilot::Vec2;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double clampd(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

bool finite(float v) { return std::isfinite(v); }

msg::Waypoint egocentric(const Pose& from, const Pose& to) {
  const Pose rel = from.inverse() * to;
  msg::Waypoint w{};
  w.kind = msg::Waypoint::kEgocentric;
  w.x_mm = static_cast<float>(rel.x);
  w.y_mm = static_cast<float>(rel.y);
  w.theta_rad = static_cast<float>(rel.theta);
  return w;
}

msg::Waypoint turn(double theta) {
  msg::Waypoint w{};
  w.kind = msg::Waypoint::kTurn;
  w.theta_rad = static_cast<float>(theta);
  return w;
}

msg::Waypoint sidestep(double y) {
  msg::Waypoint w{};
  w.kind = msg::Waypoint::kSidestep;
  w.y_mm = static_cast<float>(y);
  return w;
}

msg::Waypoint forward(double x) {
  msg::Waypoint w{};
  w.kind = msg::Waypoint::kEgocentric;
  w.x_mm = static_cast<float>(x);
  return w;
}

// Distance from the centre of the box to its outline along object-centric direction a.
double support(const Box& b, double a) {
  return std::fabs(0.5 * b.size_x_mm * std::cos(a)) + std::fabs(0.5 * b.size_y_mm * std::sin(a));
}

// Bounds of the odometry errors the Pilot learns from the box as a landmark:
// a fit beyond them is noise (the walk's heading error wanders, it is not a
// constant), and it is extrapolated over every stroke.  The walk
// calibration's residuals: about 8 % on turns and 0.13 mrad/mm of heading
// drift walking straight (0.02 rad/s at 150 mm/s).
constexpr double kMaxTurnScaleError = 0.1;
constexpr double kMaxDriftRadPerMm = 0.0002;
// A box this far beyond the modelling range is walked nearer, not away from,
// to model it again (mm).
constexpr double kFarBeyondRangeMm = 150.0;
constexpr double kPushCriterionFraction = 0.15;   // PushTarget's distance tolerance: 15 % of the request
// ... and its heading tolerance, 10 deg.  The Pilot pushes on while its
// belief is beyond push_rot_tolerance_rad; when it can push no more, a
// belief within this is the success the request asked for (MuJoCo push 200,
// seed 1: at 0.13 rad, 4 of 10 "cannot turn it back" failures believed
// 8-10 deg were within the tolerance in truth, 3 were not).
constexpr double kPushHeadingCriterionRad = 0.17453292519943295;
constexpr double kLastStrokeAimFraction = 0.8;   // of what is left, near the goal (pushStrokeAim)

}  // namespace

PushTermination pushTermination(double D, double R, double disp, double rot, double rot_tol) {
  PushTermination t;
  // The request's tolerance is 15 % and 10 deg; the Pilot's belief after
  // strokes carries the model's and the odometry's errors, so it stops
  // pushing within 10 % (at least 12 mm) of the requested distance, and
  // pushes on while it is more than 40 % of that short.  Beyond the band
  // but within the request's 15 % is not an overshoot: the belief is still
  // inside what was asked (MuJoCo push 200, seed 1: of 7 such "overshot"
  // failures 5 were within the tolerance in truth).
  t.band_mm = std::max(12.0, 0.10 * D);
  t.done_t = D <= 0.0 || disp >= D - 0.4 * t.band_mm;
  t.over = D > 0.0 && disp > D + std::max(t.band_mm, kPushCriterionFraction * D);
  t.done_r = R == 0.0 ? std::fabs(rot) <= rot_tol : (R > 0.0 ? rot >= R - 0.035 : rot <= R + 0.035);
  t.heading_met = std::fabs(rot - R) <= kPushHeadingCriterionRad;
  return t;
}

double pushStrokeAim(double remaining_mm, double stop_short_mm) {
  if (remaining_mm <= 0.0) return 0.0;
  // A long push stops short and finishes after a look: the box's travel
  // per stroke (the chest's gap, the box sliding on) is the least certain
  // number here, so the margin grows with what is left.
  if (remaining_mm > 3.0 * stop_short_mm) return remaining_mm - std::max(stop_short_mm, 0.2 * remaining_mm);
  // Near the goal too: the stroke's gap to the face is measured from a
  // model whose range error (some 15-20 mm) is the size of what is left,
  // and a short stroke that overshoots cannot be undone (MuJoCo faults
  // trial 12, seed 1: 31 mm aimed, the box moved 70).  Push 200: 87.5 ->
  // 88.0 % (seed 1), 86.5 -> 89.5 % (seed 2).
  return kLastStrokeAimFraction * remaining_mm;
}

Pose correctedForOdometry(const Pose& robot_before, const Pose& robot_now, double walked_mm, const Pose& seen,
                         double odo_scale, double turn_scale, double drift_rad_per_mm) {
  // The walk as odometry has it, in the frame of the robot before it.
  const Pose d = robot_before.inverse() * robot_now;
  // As it was: the turn scaled and drifted, the path's length scaled; the
  // direction of the path turned by half the heading error (the error grows
  // along the way).
  const double err = (turn_scale - 1.0) * d.theta + drift_rad_per_mm * walked_mm;
  const double c = std::cos(0.5 * err), s = std::sin(0.5 * err);
  const Pose d_true(odo_scale * (c * d.x - s * d.y), odo_scale * (s * d.x + c * d.y), d.theta + err);
  // The box was seen relative to the robot where it truly stood.
  return robot_before * d_true * (robot_now.inverse() * seen);
}

const char* pilotReasonName(std::uint8_t reason) {
  switch (reason) {
    case msg::PilotEvent::kNone: return "NONE";
    case msg::PilotEvent::kTargetLost: return "TARGET_LOST";
    case msg::PilotEvent::kRetriesExhausted: return "RETRIES_EXHAUSTED";
    case msg::PilotEvent::kTimeout: return "TIMEOUT";
    case msg::PilotEvent::kBoxStuck: return "BOX_STUCK";
    case msg::PilotEvent::kUnreachable: return "UNREACHABLE";
    case msg::PilotEvent::kStopped: return "STOPPED";
    case msg::PilotEvent::kBadRequest: return "BAD_REQUEST";
    case msg::PilotEvent::kModelIncomplete: return "MODEL_INCOMPLETE";
    default: return "UNKNOWN";
  }
}

msg::PilotRequest makePilotRequest(msg::PilotRequest::Kind kind, std::uint32_t request_id) {
  msg::PilotRequest r{};
  r.request_id = request_id;
  r.kind = kind;
  r.reacquire = msg::PilotRequest::kHeadScanThenTurn;
  r.points_needed = 0;
  r.max_retries = kDefaultMaxRetries;
  r.goal_x_mm = std::numeric_limits<float>::quiet_NaN();   // the back of the box
  r.goal_y_mm = 0.0f;
  r.goal_theta_rad = std::numeric_limits<float>::quiet_NaN();   // face the box
  r.safe_distance_mm = kDefaultSafeDistanceMm;
  r.subtend_angle_rad = kDefaultSubtendAngleRad;
  r.approach_angle_rad = kDefaultApproachAngleRad;
  r.push_angle_rad = 0.0f;
  r.max_walk_mm = kDefaultMaxWalkMm;
  return r;
}

float backGoalX(float box_depth_mm, float standoff_mm) {
  return -(0.5f * box_depth_mm + static_cast<float>(pilot::defaultFootprint().front_mm) + standoff_mm);
}

Pilot::Pilot(const PilotTuning& tuning) : tune_(tuning), fp_(pilot::defaultFootprint()) {
  for (auto& e : events_) e = msg::PilotEvent{};
}

// ---- inputs -----------------------------------------------------------------

bool Pilot::request(const msg::PilotRequest& r, std::uint64_t now_us) {
  if (r.kind == msg::PilotRequest::kStop) {
    stop(now_us);
    msg::PilotEvent e{};
    e.timestamp_us = now_us;
    e.request_id = r.request_id;
    e.result = msg::PilotEvent::kSuccess;
    msg::setText(e.text, "stopped");
    pushEvent(e);
    return true;
  }
  if (active_) {
    finish(msg::PilotEvent::kAborted, msg::PilotEvent::kStopped, "superseded by a new request", 0.0,
           0.0, now_us);
  }
  if (now_us < last_now_us_) now_us = last_now_us_;
  last_now_us_ = now_us;
  req_ = r;
  if (req_.safe_distance_mm == 0.0f) req_.safe_distance_mm = kDefaultSafeDistanceMm;
  if (req_.subtend_angle_rad == 0.0f) req_.subtend_angle_rad = kDefaultSubtendAngleRad;
  if (req_.approach_angle_rad == 0.0f) req_.approach_angle_rad = kDefaultApproachAngleRad;
  if (req_.max_walk_mm == 0.0f) req_.max_walk_mm = kDefaultMaxWalkMm;
  active_ = true;
  start_us_ = now_us;
  cycles_ = reacquire_attempts_ = strokes_ = stuck_ = retreats_ = 0;
  have_start_ = false;
  have_anchor_ = false;
  box_moving_ = false;
  box_motion_ready_ = false;
  contact_travel_mm_ = 0.0;
  jump_waits_ = 0;
  have_prev_goto_box_ = false;
  near_waits_ = 0;
  verify_armed_ = false;
  remeasure_ = false;
  relink_ = Relink{};
  verifications_ = 0;
  unresolved_backoffs_ = 0;
  lend_head_ = false;
  look_arounds_ = 0;
  have_rel_ = false;
  sxy_ = sxx_ = 0.0;
  h_aa_ = h_ad_ = h_dd_ = h_ae_ = h_de_ = 0.0;
  h_n_ = 0;
  drift_rad_per_mm_ = 0.0;
  odo_scale_ = turn_scale_ = 1.0;
  line_shift_mm_ = 0.0;
  last_turn_ratio_ = 1.0;
  pose_aligns_ = 0;
  corridor_steps_ = 0;
  complete_waits_ = 0;
  suspect_waits_ = 0;
  stroke_count_for_shift_ = 0;
  pushing_ = false;
  stroke_ = Stroke{};
  push_adapt_ = pilot::PushAdaptation{};
  for (auto& row : adapt_)
    for (auto& a : row) a = pilot::PushAdaptation{};
  pose_prim_face_ = pose_prim_off_ = -1;

  const char* bad = nullptr;
  if (r.kind > msg::PilotRequest::kLook) bad = "unknown request kind";
  else if (!(req_.safe_distance_mm > 0.0f) || !finite(req_.safe_distance_mm)) bad = "safe_distance_mm must be > 0";
  else if (!(req_.subtend_angle_rad > 0.0f && req_.subtend_angle_rad < 1.6f)) bad = "subtend_angle_rad must be in (0, 1.6)";
  else if (!(req_.approach_angle_rad > 0.0f && req_.approach_angle_rad < 1.6f)) bad = "approach_angle_rad must be in (0, 1.6)";
  else if (!(req_.max_walk_mm >= 20.0f) || !finite(req_.max_walk_mm)) bad = "max_walk_mm must be >= 20";
  else if (!(req_.time_limit_s >= 0.0f) || !finite(req_.time_limit_s)) bad = "time_limit_s must be >= 0";
  else if (!finite(req_.goal_y_mm) || std::isinf(req_.goal_x_mm)) bad = "goal_x_mm/goal_y_mm not finite";
  else if (r.kind == msg::PilotRequest::kPushTarget &&
           (!finite(req_.push_angle_rad) || !finite(req_.push_distance_mm) || !finite(req_.push_rotation_rad) ||
            req_.push_distance_mm < 0.0f || (req_.push_distance_mm == 0.0f && req_.push_rotation_rad == 0.0f)))
    bad = "push needs push_distance_mm > 0 and/or push_rotation_rad";
  else if (r.kind == msg::PilotRequest::kPushToPose &&
           (!finite(req_.world_x_mm) || !finite(req_.world_y_mm) || !finite(req_.world_theta_rad)))
    bad = "world goal pose not finite";
  if (bad) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kBadRequest, bad, 0.0, 0.0, now_us);
    return false;
  }
  phase_ = Phase::kModel;
  enterModel(now_us, now_us > 500000 ? now_us - 500000 : 0);
  return true;
}

void Pilot::stop(std::uint64_t now_us) {
  if (!active_) return;
  finish(msg::PilotEvent::kAborted, msg::PilotEvent::kStopped, "stop requested", 0.0, 0.0, now_us);
}

void Pilot::onOdometry(const msg::Odometry& o) {
  odom_ = o;
  have_odom_ = true;
}

void Pilot::onTarget(const msg::TargetModel& m) {
  model_ = m;
  have_model_ = true;
}

void Pilot::onLocalisation(const Pose& world_from_odom, double sigma_mm, double sigma_rad, std::uint64_t fix_us) {
  fix_.have = true;
  fix_.world_from_odom = world_from_odom;
  fix_.sigma_mm = sigma_mm;
  fix_.sigma_rad = sigma_rad;
  fix_.fix_us = fix_us;
  fix_.distance_mm = odom_.distance_mm;
  fix_.theta_rad = odom_.theta_rad;
}

bool Pilot::landmarkFixUsable(std::uint64_t now) const {
  return fix_.have && now >= fix_.fix_us && now - fix_.fix_us <= tune_.landmark_fresh_us &&
         fix_.sigma_mm <= tune_.landmark_sigma_mm && fix_.sigma_rad <= tune_.landmark_sigma_rad &&
         have_odom_ && odom_.distance_mm - fix_.distance_mm < 30.0 &&
         std::fabs(angleDiff(odom_.theta_rad, fix_.theta_rad)) < 0.1;
}

void Pilot::onWaypointStatus(const msg::WaypointStatus& s) {
  status_ = s;
  have_status_ = true;
}

// ---- outputs ----------------------------------------------------------------

bool Pilot::popWaypoints(msg::WaypointQueue* out) {
  if (!out_queue_ready_) return false;
  *out = out_queue_;
  out_queue_ready_ = false;
  return true;
}

bool Pilot::popBoxMotion(BoxMotion* out) {
  if (!box_motion_ready_) return false;
  *out = box_motion_;
  box_motion_ready_ = false;
  return true;
}

bool Pilot::popHead(msg::HeadCommand* out) {
  if (!out_head_ready_) return false;
  *out = out_head_;
  out_head_ready_ = false;
  return true;
}

bool Pilot::popEvent(msg::PilotEvent* out) {
  if (event_count_ == 0) return false;
  *out = events_[event_head_];
  event_head_ = (event_head_ + 1) % kEventSlots;
  --event_count_;
  return true;
}

void Pilot::pushEvent(const msg::PilotEvent& e) {
  if (event_count_ == kEventSlots) {   // the oldest is dropped: the host failed to poll
    event_head_ = (event_head_ + 1) % kEventSlots;
    --event_count_;
  }
  events_[(event_head_ + event_count_) % kEventSlots] = e;
  ++event_count_;
}

// ---- helpers ----------------------------------------------------------------

Pose Pilot::robotPose() const { return Pose(odom_.x_mm, odom_.y_mm, odom_.theta_rad); }

bool Pilot::modelFresh() const {
  // Cognition publishes its model with every camera frame, also when the
  // frame added no view (the box out of sight, views rejected): a model is
  // fresh only when views were merged since the walk ended (the count
  // changed, or the model was rebuilt).  views == 0: a source without counts.
  const bool new_views = model_.views == 0 || !have_views_mark_ || model_.views != views_mark_;
  return have_model_ && model_.present && model_.resolved && model_.timestamp_us >= views_after_us_ && new_views;
}

bool Pilot::modelComplete() const {
  for (int i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    if ((req_.points_needed >> i) & 1u) {
      if (!model_.points[i].valid) return false;
    }
  }
  return true;
}

GotoParams Pilot::gotoParams(const Vec2& goal_object, double goal_theta_object, double arrive_mm,
                             double arrive_rad) const {
  GotoParams gp;
  gp.goal_object = goal_object;
  gp.goal_theta_object = goal_theta_object;
  gp.safe_distance_mm = req_.safe_distance_mm;
  gp.subtend_angle_rad = req_.subtend_angle_rad;
  gp.approach_angle_rad = req_.approach_angle_rad;
  gp.max_walk_mm = req_.max_walk_mm;
  gp.arrive_mm = arrive_mm;
  gp.arrive_rad = arrive_rad;
  return gp;
}

void Pilot::sendWalk(const msg::Waypoint* w, std::uint32_t n, std::uint64_t now) {
  out_queue_ = msg::WaypointQueue{};
  out_queue_.queue_id = next_queue_id_++;
  out_queue_.mode = msg::WaypointQueue::kReplace;
  double expect_s = 0.0;
  for (std::uint32_t i = 0; i < n && i < msg::WaypointQueue::kMaxWaypoints; ++i) {
    out_queue_.waypoints[i] = w[i];
    expect_s += std::hypot(w[i].x_mm, w[i].y_mm) / tune_.speed_mm_s +
                std::fabs(w[i].theta_rad) / tune_.turn_rad_s;
  }
  out_queue_.num_waypoints = std::min<std::uint32_t>(n, msg::WaypointQueue::kMaxWaypoints);
  out_queue_ready_ = true;
  walking_queue_id_ = out_queue_.queue_id;
  walk_deadline_us_ = now + static_cast<std::uint64_t>((3.0 * expect_s + 4.0) * 1e6);
  state_ = State::kWalk;
  state_since_us_ = now;
}

void Pilot::lookAtBox() {
  if (!have_box_ || !have_odom_) return;
  const Vec2 p = robotPose().inverseTransform(Vec2(box_.pose.x, box_.pose.y));
  out_head_ = msg::HeadCommand{};
  out_head_.mode = msg::HeadCommand::kLookAtPoint;
  out_head_.sequence = ++head_seq_;
  out_head_.point_mm[0] = static_cast<float>(p.x());
  out_head_.point_mm[1] = static_cast<float>(p.y());
  out_head_.point_mm[2] = model_.height_mm - odom_.body_height_mm;
  out_head_ready_ = true;
}

void Pilot::headScan() {
  out_head_ = msg::HeadCommand{};
  out_head_.mode = msg::HeadCommand::kScan;
  out_head_.sequence = ++head_seq_;
  out_head_ready_ = true;
}

void Pilot::enterModel(std::uint64_t now, std::uint64_t views_after_us) {
  // After a walk, the views counted so far are from before it.
  have_views_mark_ = have_model_ && views_after_us > now;
  views_mark_ = have_model_ ? model_.views : 0;
  avg_last_views_ = views_mark_;
  avg_n_ = 0;
  avg_x_ = avg_y_ = avg_c_ = avg_s_ = 0.0;
  state_ = State::kModel;
  state_since_us_ = now;
  views_after_us_ = views_after_us;
  lookAtBox();
}

void Pilot::finish(std::uint8_t result, std::uint8_t reason, const char* text, double err_mm,
                   double err_rad, std::uint64_t now) {
  if (state_ == State::kWalk || result != msg::PilotEvent::kSuccess) {
    out_queue_ = msg::WaypointQueue{};
    out_queue_.queue_id = next_queue_id_++;
    out_queue_.mode = msg::WaypointQueue::kAbort;
    out_queue_ready_ = true;
  }
  msg::PilotEvent e{};
  e.timestamp_us = now;
  e.request_id = req_.request_id;
  e.result = result;
  e.reason = reason;
  e.cycles = static_cast<std::uint16_t>(std::min(cycles_, 65535));
  e.error_mm = static_cast<float>(err_mm);
  e.error_rad = static_cast<float>(err_rad);
  msg::setText(e.text, text);
  pushEvent(e);
  active_ = false;
  lend_head_ = false;
  state_ = State::kIdle;
  phase_ = Phase::kNone;
  // Ended mid-stroke: where the box stopped is for the views to tell.
  box_moving_ = false;
}

// ---- the state machine ------------------------------------------------------

void Pilot::tick(std::uint64_t now) {
  // Hosts call with different clocks' samples (odometry, exposure times):
  // never let time run backwards inside the state machine.
  if (now < last_now_us_) now = last_now_us_;
  last_now_us_ = now;
  if (!active_) return;
  // The request may carry a later clock sample than the ticks before it.
  const std::uint64_t elapsed = now > start_us_ ? now - start_us_ : 0;
  if (req_.time_limit_s > 0.0f &&
      elapsed > static_cast<std::uint64_t>(static_cast<double>(req_.time_limit_s) * 1e6)) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kTimeout, "time limit reached", 0.0, 0.0, now);
    return;
  }
  switch (state_) {
    case State::kIdle:
      return;
    case State::kWalk: {
      const bool ours = have_status_ && status_.queue_id == walking_queue_id_;
      const bool ended = ours && (status_.state == msg::WaypointStatus::kDone ||
                                  status_.state == msg::WaypointStatus::kAborted ||
                                  status_.state == msg::WaypointStatus::kStopped);
      if (ended || now > walk_deadline_us_) {
        if (!ended) {   // locomotion never finished: abort the queue, re-model anyway
          out_queue_ = msg::WaypointQueue{};
          out_queue_.queue_id = next_queue_id_++;
          out_queue_.mode = msg::WaypointQueue::kAbort;
          out_queue_ready_ = true;
        }
        if (box_moving_) {   // the stroke is over: the box stands again
          box_moving_ = false;
          box_motion_ready_ = true;
        }
        enterModel(now, now + tune_.settle_us);
      }
      return;
    }
    case State::kModel:
      if (lend_head_) {
        // View planning has the head.  Its status in the model is its own
        // once it has planned (give it a moment): complete or stuck ends
        // the look-around early.
        const bool planner_done = now - state_since_us_ > 1000000 &&
                                  (model_.view_status == 2 || model_.view_status == 3);
        if (now < lend_until_us_ && !planner_done) return;
        lend_head_ = false;
        // Back to the box: the decision averages views from here on.
        enterModel(now, now + tune_.settle_us);
        return;
      }
      if (modelFresh() && modelComplete()) {
        if (model_.timestamp_us != avg_last_us_ && (model_.views == 0 || model_.views != avg_last_views_)) {
          // a new view: average it in
          avg_last_us_ = model_.timestamp_us;
          avg_last_views_ = model_.views;
          ++avg_n_;
          avg_x_ += model_.x_mm;
          avg_y_ += model_.y_mm;
          avg_c_ += std::cos(model_.orientation_rad);
          avg_s_ += std::sin(model_.orientation_rad);
        }
        if (avg_n_ >= tune_.views_to_average || now - state_since_us_ > tune_.model_timeout_us / 2) {
          reacquire_attempts_ = 0;
          decide(now);
        }
        return;
      }
      if (now - state_since_us_ > tune_.model_timeout_us) {
        // Pushing, with the chest near the box: the camera sees too little
        // of it.  Step back to the modelling range before scanning.
        if (phase_ == Phase::kPush && have_box_ && have_odom_ && tooCloseToJudge() && retreats_ < 3) {
          ++retreats_;
          const Pose r = robotPose();
          const double back = tune_.model_range_mm - std::hypot(box_.pose.x - r.x, box_.pose.y - r.y);
          stepBack(clampd(back, 60.0, tune_.max_retreat_mm), now);
          return;
        }
        // Pushed far away by a long stroke: the views are too few and too
        // poor (MuJoCo push trial 188, seed 1: a box 586 mm away gave four
        // views in 10 s, the model 12-17 deg off).  Walk nearer first.
        if (phase_ == Phase::kPush && have_odom_ && retreats_ < 3 && walkToRange() > 0.0) {
          ++retreats_;
          stepBack(-walkToRange(), now);
          return;
        }
        // A box seen close by whose orientation stays unresolved (one face
        // seen, the far lines out of view or too foreshortened): step back
        // so the camera sees more of it, before scanning away from it.
        if (unresolvedNearby() && unresolved_backoffs_ < 2) {
          ++unresolved_backoffs_;
          const Pose r = robotPose();
          const double back = tune_.whole_view_range_mm - std::hypot(model_.x_mm - r.x, model_.y_mm - r.y);
          stepBack(clampd(back, 80.0, tune_.max_retreat_mm), now);
          return;
        }
        if (req_.reacquire == msg::PilotRequest::kNone || reacquire_attempts_ >= req_.max_retries) {
          const bool incomplete = modelFresh() && !modelComplete();
          finish(msg::PilotEvent::kFailure,
                 incomplete ? msg::PilotEvent::kModelIncomplete : msg::PilotEvent::kTargetLost,
                 incomplete ? "feature points still missing" : "target lost, not re-acquired", 0.0, 0.0,
                 now);
          return;
        }
        ++reacquire_attempts_;
        state_ = State::kReacquire;
        state_since_us_ = now;
        views_after_us_ = now;
        reacquire_step_ = 0;
        headScan();
      }
      return;
    case State::kReacquire:
      if (modelFresh() && modelComplete()) {
        reacquire_attempts_ = 0;
        decide(now);
        return;
      }
      if (now - state_since_us_ > tune_.scan_us) {
        if (req_.reacquire == msg::PilotRequest::kHeadScanThenTurn && have_odom_) {
          // Turn the body toward where the box was (or a quarter turn if
          // it was straight ahead), then model again.
          double a = 0.8;
          const bool seen = have_model_ && model_.present && finite(model_.x_mm) && finite(model_.y_mm);
          if (have_box_ || seen) {
            // Where the box was modelled, or the unresolved model's centre.
            const Vec2 at = have_box_ ? Vec2(box_.pose.x, box_.pose.y) : Vec2(model_.x_mm, model_.y_mm);
            const Vec2 p = robotPose().inverseTransform(at);
            const double bearing = std::atan2(p.y(), p.x());
            a = std::fabs(bearing) > 0.3 ? clampd(bearing, -1.2, 1.2) : (reacquire_attempts_ % 2 ? 0.8 : -0.8);
          }
          const msg::Waypoint w = turn(a);
          sendWalk(&w, 1, now);
        } else {
          enterModel(now, now);
          state_since_us_ = now;
        }
      }
      return;
  }
}

void Pilot::decide(std::uint64_t now) {
  ++cycles_;
  if (cycles_ > tune_.max_cycles) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kRetriesExhausted, "re-plan cycles exhausted", 0.0,
           0.0, now);
    return;
  }
  if (avg_n_ > 0) {
    const double n = static_cast<double>(avg_n_);
    box_.pose = Pose(avg_x_ / n, avg_y_ / n, std::atan2(avg_s_, avg_c_));
  } else {
    box_.pose = Pose(model_.x_mm, model_.y_mm, model_.orientation_rad);
  }
  avg_n_ = 0;
  avg_x_ = avg_y_ = avg_c_ = avg_s_ = 0.0;
  // After a stroke, with the chest still at the box: a close-range model
  // that does not fit the box as it was (size) or what the push can have
  // done to it (position, heading) is not believed.  Step back to the
  // modelling range and model again; the stroke is measured from there.
  if (stroke_.valid && !stroke_.retreated && have_odom_ && closeModelSuspect()) {
    stroke_.retreated = true;
    const Pose r = robotPose();
    const double back = tune_.model_range_mm - std::hypot(box_.pose.x - r.x, box_.pose.y - r.y);
    box_ = stroke_.box_before;
    stepBack(clampd(back, 60.0, tune_.max_retreat_mm), now);
    return;
  }
  // From the range too: a model a quarter turn off with its sides swapped
  // (cognition built it from one line seen edge-on; MuJoCo push trials 26,
  // 31 and 35, seed 1, believed such a model as a 90 degree turn) is looked
  // at again, twice at most, before the stroke is measured from it.
  // A model whose size does not fit the box's is looked at from 100 mm
  // farther back, twice more (trial 26: a 120 x 30 mm model of a 161 x
  // 111 mm box held for 15 s at the range); from nearer when a long stroke
  // left the box well beyond the range (trial 111: a 189 mm box modelled
  // 150 mm long from 715 mm; two steps back put it 1075 mm away, where the
  // model taken was 8 deg off).
  if (stroke_.valid && stroke_.retreated && have_odom_ && suspect_waits_ < 4 && strokeModelSuspect() &&
      (suspect_waits_ < 2 || sizeSuspect())) {
    ++suspect_waits_;
    --cycles_;
    const double nearer = walkToRange();
    box_ = stroke_.box_before;
    if (suspect_waits_ <= 2) modelAgain(now);
    else if (nearer > 0.0) stepBack(-nearer, now);
    else stepBack(std::min(100.0, tune_.max_retreat_mm), now);
    return;
  }
  if (stroke_.valid) suspect_waits_ = 0;
  // TargetModel: length along the box's own y (the length-wise lines), width along its x.
  box_.size_x_mm = model_.width_mm;
  box_.size_y_mm = model_.length_mm;
  have_box_ = true;
  // A stroke's end is measured from a complete model (as its start was):
  // the box's world pose carries whatever error this one has.
  if (stroke_.valid && model_.missing != 0 && complete_waits_ < 2) {
    ++complete_waits_;
    --cycles_;
    modelAgain(now);
    return;
  }
  if (stroke_.valid) complete_waits_ = 0;
  // The box as a landmark: while we have not pushed it, it stands still, so
  // its apparent motion in the odometry frame is odometry drift.  Keep a
  // smoothed correction world_from_odom (world = the odometry frame when the
  // request began) so that push progress and PushToPose goals are measured
  // against the world, not the drifting odometry.
  if (!have_anchor_) {
    world_from_odom_ = Pose();
    box_world_ = box_.pose;
    have_anchor_ = true;
  } else if (stroke_.valid) {
    // Moved by our push: the robot's odometry over the stroke, corrected
    // by the scale learnt while the box stood still, carries the box.
    const Pose corrected = correctedForOdometry(stroke_.robot_start, robotPose(),
                                                std::max(0.0, static_cast<double>(odom_.distance_mm) - stroke_.odo_start_mm),
                                                box_.pose, odo_scale_, turn_scale_, drift_rad_per_mm_);
    box_world_ = world_from_odom_ * corrected;
    world_from_odom_ = box_world_ * box_.pose.inverse();
    const Pose r = robotPose();
    relink_.pending = tune_.relink_weight > 0.0;
    relink_.robot = r;
    relink_.distance_mm = odom_.distance_mm;
    relink_.world_from_odom = world_from_odom_;
    relink_.range_mm = std::hypot(box_.pose.x - r.x, box_.pose.y - r.y);
  } else if (relinkReady()) {
    // The stroke's end seen again from nearer: the box has stood since, so
    // where this model puts it, through the odometry since (corrected), is
    // a second measurement of the same pose.
    const Pose corrected = correctedForOdometry(relink_.robot, robotPose(),
                                                std::max(0.0, static_cast<double>(odom_.distance_mm) - relink_.distance_mm),
                                                box_.pose, odo_scale_, turn_scale_, drift_rad_per_mm_);
    const Pose near = relink_.world_from_odom * corrected;
    const double w = tune_.relink_weight;
    box_world_.theta = normalizeAngle(box_world_.theta + w * angleDiff(near.theta, box_world_.theta));
    world_from_odom_ = box_world_ * box_.pose.inverse();
    relink_.pending = false;
    remeasure_ = false;
  } else if (remeasure_) {
    // A re-model to confirm a push's end, from the modelling range: the
    // box as seen now (the odometry since the stroke is short) replaces
    // the estimate made right after the stroke.
    box_world_ = world_from_odom_ * box_.pose;
  } else if (modelJumped()) {
    // A jump far beyond odometry drift (a flipped orientation rebuilt by
    // cognition, the box moved by someone): look again before believing it,
    // then take it as the box's change, not the odometry's.
    if (jump_waits_ < 2) {
      ++jump_waits_;
      enterModel(now, now + tune_.settle_us);
      return;
    }
    jump_waits_ = 0;
    box_world_ = world_from_odom_ * box_.pose;
  } else {
    jump_waits_ = 0;
    // Standing still: learn the odometry's scale from the robot's motion
    // relative to the box (what vision saw) against what odometry said.
    if (have_rel_) {
      const Pose rb = box_.pose.inverse() * robotPose();
      const double d_true = std::hypot(rb.x - rel_robot_.x, rb.y - rel_robot_.y);
      const double d_odo = std::hypot(odom_.x_mm - rel_odo_.x, odom_.y_mm - rel_odo_.y);
      if (d_odo > 60.0) {
        sxy_ += d_true * d_odo;
        sxx_ += d_odo * d_odo;
      }
      // Heading error = (turn scale - 1) * turned + drift * walked: a
      // two-parameter least-squares fit over the walks seen so far.
      const double t_true = angleDiff(rb.theta, rel_robot_.theta);
      const double t_odo = angleDiff(odom_.theta_rad, rel_odo_.theta);
      const double e = t_true - t_odo;
      // The drift grows with the path walked, not the net displacement (a
      // step forward and back drifts twice).
      const double walked = std::max(0.0, static_cast<double>(odom_.distance_mm) - rel_dist_);
      h_aa_ += t_odo * t_odo;
      h_ad_ += t_odo * walked;
      h_dd_ += walked * walked;
      h_ae_ += t_odo * e;
      h_de_ += walked * e;
      ++h_n_;
      if (sxx_ > 400.0 * 400.0) odo_scale_ = clampd(sxy_ / sxx_, 0.8, 1.25);
      const double det = h_aa_ * h_dd_ - h_ad_ * h_ad_;
      if (h_n_ >= 4 && h_aa_ > 1.0 && h_dd_ > 600.0 * 600.0 && det > 0.05 * h_aa_ * h_dd_) {
        turn_scale_ = 1.0 + clampd((h_ae_ * h_dd_ - h_de_ * h_ad_) / det, -kMaxTurnScaleError, kMaxTurnScaleError);
        drift_rad_per_mm_ = clampd((h_de_ * h_aa_ - h_ae_ * h_ad_) / det, -kMaxDriftRadPerMm, kMaxDriftRadPerMm);
      } else if (h_n_ >= 3 && h_dd_ > 500.0 * 500.0) {
        // Too little turning seen to tell the two apart: the drift alone,
        // with the turn scale as it stands.
        drift_rad_per_mm_ = clampd((h_de_ - (turn_scale_ - 1.0) * h_ad_) / h_dd_, -kMaxDriftRadPerMm, kMaxDriftRadPerMm);
      }
    }
    world_from_odom_ = box_world_ * box_.pose.inverse();
  }
  if (landmarkFixUsable(now)) {
    // The floor landmarks place the odometry frame in the world.  PushToPose
    // takes the fix as it is: its goal is in that world.  A push is measured
    // from where the box stood when it began, in the world the box then
    // gave (an absolute fix's heading differs from it by the first model's
    // error, MuJoCo push trial 6, seed 2: 12 deg), so over a stroke the box
    // moves by what the landmarks saw the odometry's error do: the robot is
    // back where the stroke began, the floor lines are seen as before and
    // their projection errors cancel.
    if (req_.kind == msg::PilotRequest::kPushToPose) {
      world_from_odom_ = fix_.world_from_odom;
      box_world_ = world_from_odom_ * box_.pose;
    } else if (stroke_.valid && fix_decided_.valid) {
      world_from_odom_ = fix_decided_.chain * (fix_decided_.fix.inverse() * fix_.world_from_odom);
      box_world_ = world_from_odom_ * box_.pose;
      relink_.world_from_odom = world_from_odom_;   // a nearer model re-measures from this
    }
    fix_decided_.valid = true;
    fix_decided_.fix = fix_.world_from_odom;
    fix_decided_.chain = world_from_odom_;
  } else {
    fix_decided_.valid = false;
  }
  remeasure_ = false;
  rel_robot_ = box_.pose.inverse() * robotPose();
  rel_odo_ = robotPose();
  rel_dist_ = odom_.distance_mm;
  have_rel_ = true;
  if (!have_odom_) {   // no pose yet: wait for one
    enterModel(now, now);
    return;
  }
  switch (req_.kind) {
    case msg::PilotRequest::kGotoTarget: decideGoto(now); break;
    case msg::PilotRequest::kPushTarget: decidePush(now); break;
    case msg::PilotRequest::kPushToPose: decidePushToPose(now); break;
    default: decideLook(now); break;
  }
}

bool Pilot::relinkReady() const {
  if (!relink_.pending || stroke_.valid || model_.missing != 0) return false;
  const Pose r = robotPose();
  const double range = std::hypot(box_.pose.x - r.x, box_.pose.y - r.y);
  return range <= relink_.range_mm - tune_.relink_nearer_mm && !tooCloseToJudge() && !modelJumped();
}

bool Pilot::modelJumped() const {
  const Pose expected = world_from_odom_.inverse() * box_world_;
  return std::fabs(angleDiff(box_.pose.theta, expected.theta)) > 0.6 ||
         std::hypot(box_.pose.x - expected.x, box_.pose.y - expected.y) > 150.0;
}

bool Pilot::confirmed(std::uint64_t now) {
  if (verify_armed_ && cycles_ == verify_cycle_ + 1) {
    const double d = std::hypot(box_.pose.x - verify_box_.pose.x, box_.pose.y - verify_box_.pose.y);
    const double dth = std::fabs(angleDiff(box_.pose.theta, verify_box_.pose.theta));
    if (d <= tune_.verify_agree_mm && dth <= tune_.verify_agree_rad) {
      verify_armed_ = false;
      return true;
    }
  }
  const bool pushing = req_.kind == msg::PilotRequest::kPushTarget || req_.kind == msg::PilotRequest::kPushToPose;
  if (pushing && have_odom_ && tooCloseToJudge() && retreats_ < 3) {
    // The chest at the box: models from here are poor; step back first,
    // the decision after it arms the confirmation.
    ++retreats_;
    verify_armed_ = false;
    remeasure_ = true;
    const Pose r = robotPose();
    stepBack(clampd(tune_.model_range_mm - std::hypot(box_.pose.x - r.x, box_.pose.y - r.y), 60.0,
                    tune_.max_retreat_mm),
             now);
    return false;
  }
  verify_armed_ = true;
  verify_cycle_ = cycles_;
  verify_box_ = box_;
  ++verifications_;
  remeasure_ = pushing;
  enterModel(now, now + tune_.settle_us);
  if (model_.missing != 0 && tune_.look_around_us > 0 && look_arounds_ < tune_.max_look_arounds) {
    // Points still missing: let view planning look for them from here
    // first (the look at the box waits until the head comes back).
    ++look_arounds_;
    lend_head_ = true;
    lend_until_us_ = now + tune_.look_around_us;
    out_head_ready_ = false;
  }
  return false;
}

void Pilot::decideLook(std::uint64_t now) {
  finish(msg::PilotEvent::kSuccess, msg::PilotEvent::kNone, "model complete", 0.0, 0.0, now);
}

bool Pilot::approachStep(const Box& box, const GotoParams& gp, std::uint64_t now) {
  const GotoStep step = pilot::planGotoStep(box, robotPose(), gp, fp_);
  if (step.phase == GotoStep::kArrived) return true;
  phase_ = Phase::kApproach;
  const msg::Waypoint w = egocentric(robotPose(), step.target);
  sendWalk(&w, 1, now);
  return false;
}

Box Pilot::gotoBox() const {
  const int seen_line = model_.front_line_mm > 0.0f && !(model_.back_line_mm > 0.0f)   ? 1
                        : model_.back_line_mm > 0.0f && !(model_.front_line_mm > 0.0f) ? -1
                                                                                     : 0;
  return pilot::assumedOutline(box_, seen_line, tune_.unmeasured_depth_mm);
}

void Pilot::decideGoto(std::uint64_t now) {
  const Box box = gotoBox();
  Vec2 goal(req_.goal_x_mm, req_.goal_y_mm);
  if (std::isnan(req_.goal_x_mm)) goal = Vec2(backGoalX(static_cast<float>(box.size_x_mm),
                                                        static_cast<float>(tune_.standoff_mm)), 0.0);
  // The robot's origin cannot stand closer to the outline than its half width.
  if (pilot::outlineDistance(box, pilot::fromObject(box, goal)) < fp_.half_width_mm) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kUnreachable, "goal overlaps the box", 0.0, 0.0, now);
    return;
  }
  const GotoParams gp = gotoParams(goal, std::isnan(req_.goal_theta_rad) ? kNaN : req_.goal_theta_rad,
                                   tune_.arrive_mm, tune_.arrive_rad);
  const bool had_prev = have_prev_goto_box_;
  const Box prev = prev_goto_box_;
  prev_goto_box_ = box;
  have_prev_goto_box_ = true;
  const Pose r = robotPose();
  const GotoStep step = pilot::planGotoStep(box, r, gp, fp_);
  if (step.phase != GotoStep::kArrived && had_prev && near_waits_ < tune_.near_waits) {
    const double chest_now = pilot::outlineDistance(box, Vec2(r.x, r.y)) - fp_.front_mm;
    const double chest_end = pilot::outlineDistance(box, Vec2(step.target.x, step.target.y)) - fp_.front_mm;
    const bool agree = std::hypot(box.pose.x - prev.pose.x, box.pose.y - prev.pose.y) <= tune_.verify_agree_mm &&
                       std::fabs(angleDiff(box.pose.theta, prev.pose.theta)) <= tune_.verify_agree_rad;
    if (chest_end < tune_.near_chest_mm && chest_end < chest_now - 5.0 && !agree) {
      ++near_waits_;
      enterModel(now, now + tune_.settle_us);
      return;
    }
  }
  near_waits_ = 0;
  if (approachStep(box, gp, now)) {
    if (!confirmed(now)) return;
    const Pose g = pilot::gotoGoal(box, gp);
    char text[48];
    const double e = std::hypot(g.x - r.x, g.y - r.y);
    const double et = angleDiff(g.theta, r.theta);
    std::snprintf(text, sizeof text, "at goal: %.0f mm %.1f deg", e, et * 57.29578);
    finish(msg::PilotEvent::kSuccess, msg::PilotEvent::kNone, text, e, et, now);
  }
}

// Updates the adaptation from the last stroke, if any, and the stuck count.
void Pilot::observeStroke() {
  if (!stroke_.valid) return;
  stroke_.valid = false;
  const double travel = stroke_.forward_mm - stroke_.gap_mm;   // pusher travel after contact (planned)
  const Pose rel = stroke_.box_before.pose.inverse() * box_.pose;   // motion in the old box frame
  PushResponse obs;
  obs.dx = rel.x;
  obs.dy = rel.y;
  obs.dtheta = rel.theta;
  const PushResponse pred = pilot::predictPush(stroke_.box_before, stroke_.prim, fp_);
  if (req_.kind == msg::PilotRequest::kPushToPose) {
    if (pose_prim_face_ >= 0) adapt_[pose_prim_face_][pose_prim_off_].update(pred, obs, travel);
  } else {
    push_adapt_.update(pred, obs, travel);
  }
  contact_travel_mm_ += std::max(0.0, travel);
  last_turn_ratio_ = std::fabs(pred.dtheta * travel) > 0.01 ? rel.theta / (pred.dtheta * travel) : 1.0;
  const double moved = std::hypot(rel.x, rel.y);
  if (travel >= 40.0 && moved < 0.15 * travel && std::fabs(rel.theta) < 0.03) ++stuck_;
  else if (travel >= 40.0) stuck_ = 0;
}

bool Pilot::closeModelSuspect() const {
  // A stroke that pushed ends with the chest at the face, whatever the
  // model (itself perhaps displaced) says; one that did not, only when near.
  const Pose r = robotPose();
  const double travel = std::max(0.0, stroke_.forward_mm - stroke_.gap_mm);
  if (travel < 5.0 && std::hypot(box_.pose.x - r.x, box_.pose.y - r.y) >= tune_.model_range_mm - 90.0) return false;
  return strokeModelSuspect();
}

bool Pilot::sizeSuspect() const {
  // Models up close, or built from one line seen edge-on, lose a line and
  // shrink or grow; the box does not.
  const Box& b0 = stroke_.box_before;
  return std::fabs(model_.width_mm - b0.size_x_mm) > 0.15 * b0.size_x_mm + 10.0 ||
         std::fabs(model_.length_mm - b0.size_y_mm) > 0.15 * b0.size_y_mm + 10.0;
}

bool Pilot::strokeModelSuspect() const {
  const double travel = std::max(0.0, stroke_.forward_mm - stroke_.gap_mm);
  const Box& b0 = stroke_.box_before;
  if (sizeSuspect()) return true;
  // The motion: at most the pusher's travel (plus the model's noise), and
  // a turn the pushing model allows.
  const Pose rel = b0.pose.inverse() * box_.pose;
  const PushResponse pr = pilot::predictPush(b0, stroke_.prim, fp_);
  const double moved = std::hypot(rel.x, rel.y);
  if (moved > 1.2 * travel + 40.0) return true;
  if (std::fabs(rel.theta) > std::fabs(pr.dtheta) * travel * 2.0 + 0.15) return true;
  return false;
}

bool Pilot::unresolvedNearby() const {
  if (!have_model_ || !have_odom_ || !model_.present || model_.resolved) return false;
  if (!finite(model_.x_mm) || !finite(model_.y_mm)) return false;
  const Pose r = robotPose();
  return std::hypot(model_.x_mm - r.x, model_.y_mm - r.y) < tune_.whole_view_range_mm - 50.0;
}

double Pilot::walkToRange() const {
  // After a stroke the box is where the pushing model expects it (the
  // tracker's model is moved there too; views may not have come since).
  Vec2 at;
  if (stroke_.valid) {
    const Pose e = box_motion_.moved * stroke_.box_before.pose;
    at = Vec2(e.x, e.y);
  } else if (have_model_ && model_.present && finite(model_.x_mm) && finite(model_.y_mm)) {
    at = Vec2(model_.x_mm, model_.y_mm);
  } else {
    return 0.0;
  }
  const Pose r = robotPose();
  const double range = std::hypot(at.x() - r.x, at.y() - r.y);
  if (range <= tune_.model_range_mm + kFarBeyondRangeMm) return 0.0;
  return std::min(range - tune_.model_range_mm, tune_.max_retreat_mm);
}

bool Pilot::tooCloseToJudge() const {
  // The box centre nearer than the modelling range (less a margin for the
  // walk's own error): its model is one of the poor close-range ones.
  const Pose r = robotPose();
  return std::hypot(box_.pose.x - r.x, box_.pose.y - r.y) < tune_.model_range_mm - 90.0;
}

void Pilot::modelAgain(std::uint64_t now) {
  enterModel(now, now + tune_.settle_us);
  if (tune_.look_around_us > 0) {   // view planning looks for the missing points first
    lend_head_ = true;
    lend_until_us_ = now + tune_.look_around_us;
    out_head_ready_ = false;
  }
}

void Pilot::stepBack(double mm, std::uint64_t now) {
  const msg::Waypoint w = forward(-mm);
  sendWalk(&w, 1, now);
}

double Pilot::rotationOffset(const PushPrimitive& base, double travel_mm, double want_rad) const {
  // The line offset (left of the centre, along the face) whose predicted
  // turn over travel_mm is nearest to want_rad; among equals the nearest
  // to the base line.  Scanned in 5 mm steps over the face and past its
  // ends while edge_overlap_mm of the chest still meets it.
  const double limit = std::max(0.0, pilot::faceHalfLength(box_, base.face) +
                                         std::max(-10.0, fp_.chest_half_width_mm - tune_.edge_overlap_mm));
  double best = base.offset_mm, best_cost = 1e30;
  for (double off = -limit; off <= limit + 1e-9; off += 5.0) {
    PushPrimitive p = base;
    p.offset_mm = off;
    const PushResponse r = push_adapt_.apply(pilot::predictPush(box_, p, fp_));
    const double cost = std::fabs(r.dtheta * travel_mm - want_rad) + 1e-4 * std::fabs(off - base.offset_mm);
    if (cost < best_cost) {
      best_cost = cost;
      best = off;
    }
  }
  return best;
}

void Pilot::decidePush(std::uint64_t now) {
  observeStroke();
  if (stuck_ >= 3) {
    finish(msg::PilotEvent::kFailure, msg::PilotEvent::kBoxStuck, "box does not move when pushed", 0.0, 0.0, now);
    return;
  }
  const double alpha = req_.push_angle_rad;
  const double D = req_.push_distance_mm, R = req_.push_rotation_rad;
  const int face = pilot::faceForAngle(alpha);   // the face the line of action meets
  // Progress since the first stroke, in the drift-corrected world.
  const Pose now_w = world_from_odom_ * box_.pose;
  const double disp = have_start_ ? std::hypot(now_w.x - start_box_.pose.x, now_w.y - start_box_.pose.y) : 0.0;
  const double rot = have_start_ ? angleDiff(now_w.theta, start_box_.pose.theta) : 0.0;
  // The pushing model's prior for this push, to budget the pusher's travel:
  // a box that does not respond as planned must not be pushed for ever.
  {
    PushPrimitive prior;
    prior.face = face;
    prior.offset_mm = std::isnan(req_.goal_x_mm) ? 0.0 : pilot::faceOffset(face, Vec2(req_.goal_x_mm, req_.goal_y_mm));
    const PushResponse pr = pilot::predictPush(box_, prior, fp_);
    double expect = D;
    if (R != 0.0f) expect += std::fabs(R) / std::max(std::fabs(pr.dtheta), 5e-4);
    if (contact_travel_mm_ > 2.5 * expect + 200.0) {
      finish(msg::PilotEvent::kFailure, msg::PilotEvent::kRetriesExhausted,
             R != 0.0f ? "box does not turn as planned" : "box does not move as planned", 0.0, 0.0, now);
      return;
    }
  }
  retreats_ = 0;
  const PushTermination term = pushTermination(D, R, disp, rot, tune_.push_rot_tolerance_rad);
  const double over_t = term.band_mm;
  const bool done_t = term.done_t, over = term.over, done_r = term.done_r;
  const double tol_r = tune_.push_rot_tolerance_rad;
  const double rot_err = rot - R;
  if (pushing_ && done_t && (done_r || over)) {
    if (!confirmed(now)) return;
    char text[48];
    const bool ok = !over && (R == 0.0f || term.heading_met);
    if (ok) {
      std::snprintf(text, sizeof text, "pushed %.0f mm, turned %.1f deg", disp, rot * 57.29578);
      finish(msg::PilotEvent::kSuccess, msg::PilotEvent::kNone, text, std::fabs(disp - D), rot_err, now);
    } else {
      std::snprintf(text, sizeof text, "overshot: %.0f mm, turned %.1f deg", disp, rot * 57.29578);
      finish(msg::PilotEvent::kFailure, msg::PilotEvent::kUnreachable, text, std::fabs(disp - D), rot_err, now);
    }
    return;
  }
  // The line of action, object-centric: through the requested start
  // position (or through the centre when none is given) along alpha.
  Vec2 start_obj(req_.goal_x_mm, req_.goal_y_mm);
  if (std::isnan(req_.goal_x_mm)) {
    const double back = support(box_, alpha) + fp_.front_mm + tune_.standoff_mm;
    start_obj = Vec2(-back * std::cos(alpha), -back * std::sin(alpha));
  }
  // A turning push that does not turn: move the line of action outward
  // along the face (more lever), as far as the face allows.
  if (R != 0.0f && stroke_count_for_shift_ < strokes_ && last_turn_ratio_ < 0.3) {
    stroke_count_for_shift_ = strokes_;
    const double sign = R > 0.0f ? -1.0 : 1.0;   // turning left needs contact right of the centre
    line_shift_mm_ += 25.0 * sign;
  }
  const Vec2 left(-std::sin(alpha), std::cos(alpha));
  const double face_limit = pilot::faceHalfLength(box_, face) - 5.0;
  if (line_shift_mm_ != 0.0) {
    const double off = left.dot(start_obj) + line_shift_mm_;
    const double clamped = std::max(-face_limit, std::min(face_limit, off));
    start_obj += (clamped - left.dot(start_obj)) * left;
  }
  // The nearest face-normal primitive gives the prior for this line.
  PushPrimitive prim;
  prim.face = face;
  prim.offset_mm = pilot::faceOffset(face, start_obj);
  // Travel after contact still needed, scaled by how the box responded so far.
  PushResponse resp = push_adapt_.apply(pilot::predictPush(box_, prim, fp_));
  double travel = 1e9;
  const double max_contact = static_cast<double>(req_.max_walk_mm);
  if (!done_t) {
    travel = std::min(travel, pushStrokeAim(D - disp, tune_.stop_short_mm) /
                                  std::max(0.2, std::hypot(resp.dx, resp.dy)));
  } else if (R == 0.0f) {
    // Distance reached, heading not: a short turning push within the
    // overshoot the tolerance leaves, if it leaves enough for one.
    travel = std::max(0.0, D + 0.5 * over_t - disp) / std::max(0.2, std::hypot(resp.dx, resp.dy));
    if (travel < 20.0) {
      if (!confirmed(now)) return;
      char text[48];
      const bool ok = term.heading_met;
      std::snprintf(text, sizeof text, "pushed %.0f mm, turned %.1f deg", disp, rot * 57.29578);
      finish(ok ? msg::PilotEvent::kSuccess : msg::PilotEvent::kFailure,
             ok ? msg::PilotEvent::kNone : msg::PilotEvent::kUnreachable, text, std::fabs(disp - D), rot_err, now);
      return;
    }
  }
  if (R != 0.0f && !done_r) {
    const double k = std::fabs(resp.dtheta) > 1e-4 ? std::fabs(resp.dtheta) : 5e-4;
    // Approach the requested rotation from below: the box's turn rate is
    // the least certain part of the pushing model.
    travel = std::min(travel, std::min(0.8 * std::fabs(R - rot), 0.2) / k);
  }
  travel = clampd(travel, 5.0, max_contact);
  // A translation push holds the box's heading: when it has turned (the
  // walk's heading drift carries the box with the chest), push off the
  // centre line to turn it back over this stroke (a short one).
  if (R == 0.0f && std::fabs(rot) > tol_r) {
    travel = std::min(travel, std::max(5.0, tune_.correct_travel_mm));
    prim.offset_mm = rotationOffset(prim, travel, -rot);
    start_obj += (prim.offset_mm - left.dot(start_obj)) * left;
    resp = push_adapt_.apply(pilot::predictPush(box_, prim, fp_));
  }
  push_prim_ = prim;
  pushStroke(prim, travel, resp, now);
}

void Pilot::pushStroke(const PushPrimitive& prim, double travel_mm, const PushResponse& expected, std::uint64_t now) {
  const double alpha = pilot::faceAngle(prim.face);
  // The stroke starts from the modelling range (at least the standoff):
  // the models before and after it see the whole box (a long face's far
  // end is out of view with the chest at it), and the head never scans
  // with the chest at the box (it kicked the box in MuJoCo push trial 19).
  const double at_face = pilot::faceDepth(box_, prim.face) + fp_.front_mm;   // centre to the robot at contact
  const double standoff = std::max(tune_.stroke_gap_min_mm, tune_.model_range_mm - at_face);
  const Vec2 start = pilot::pushStart(box_, prim, fp_, standoff);
  const LineOfAction line = pilot::lineOfAction(box_, start, alpha);
  const Pose r = robotPose();
  const Vec2 u(std::cos(line.heading), std::sin(line.heading));
  const double along = u.dot(Vec2(r.x - box_.pose.x, r.y - box_.pose.y));
  const double lateral = pilot::sideOfLine(line, Vec2(r.x, r.y));
  const double heading_err = angleDiff(line.heading, r.theta);
  // Behind the face on its line, roughly: a short placing walk does the rest.
  const bool corridor = along < -(at_face + 20.0) && along > -(at_face + standoff + 150.0) &&
                        std::fabs(lateral) < 100.0 && std::fabs(heading_err) < 0.35;
  // A push start in its corridor that the approach does not reach in a few
  // steps is a model that moves with the viewpoint: seen from beyond a short
  // face's end, a step of 55 mm to one side turned it 8 deg the other way
  // (MuJoCo push trial 194, seed 1, --walk-noise 0: the robot walked to and
  // fro for 180 s and never pushed; trial 105 likewise for 150 s).  The
  // placing walks, twice at most, take it from here.
  if (!pushing_ && corridor && corridor_steps_ >= tune_.corridor_steps) pushing_ = true;
  if (!pushing_ || !corridor) {
    pushing_ = false;
    pose_aligns_ = 0;
    corridor_steps_ = corridor ? corridor_steps_ + 1 : 0;
    const pilot::GotoParams gp = gotoParams(start, alpha, tune_.push_start_mm, tune_.push_start_rad);
    if (!approachStep(box_, gp, now)) return;
    pushing_ = true;
  }
  corridor_steps_ = 0;
  // Placed exactly (heading, line, standoff) by a walk of its own while the
  // box still stands: its error is the landmark's to correct, not the
  // stroke's.  Twice at most in a row; the stroke takes what is left.
  bool ok = true;
  Pose p(r.x, r.y, line.heading);
  const double s = pilot::sidestepOntoLine(line, p, &ok);
  p = p * Pose(0.0, s, 0.0);
  const double gap = pilot::chestGap(box_, p, fp_);
  if (gap < 0.0) {   // the line misses the box (it turned too far): approach again
    pushing_ = false;
    enterModel(now, now);
    return;
  }
  const double closer = gap - standoff;
  msg::Waypoint w[5];
  std::uint32_t n = 0;
  if (std::fabs(heading_err) > 0.02) w[n++] = turn(heading_err);
  if (std::fabs(s) > 4.0) w[n++] = sidestep(s);
  if ((std::fabs(heading_err) > 0.04 || std::fabs(s) > 10.0 || std::fabs(closer) > 40.0) && pose_aligns_ < 2) {
    ++pose_aligns_;
    if (std::fabs(closer) > 10.0) w[n++] = forward(closer);
    phase_ = Phase::kApproach;
    sendWalk(w, n, now);
    return;
  }
  pose_aligns_ = 0;
  // The stroke is measured from this model: one still missing points (a
  // far end cut, the box half out of view) places the box tens of mm off
  // (MuJoCo push trial 44, seed 1: the first stroke from a 421 x 94 mm
  // model of a 274 x 100 mm box).  Look again first, from the modelling
  // range; then from farther back, where a long face fits the view (trial
  // 14: a 299 mm face 370 mm away stayed cut at both ends; from 450 mm it
  // was whole).
  if (model_.missing != 0 && complete_waits_ < 3) {
    ++complete_waits_;
    const double dist = std::hypot(box_.pose.x - r.x, box_.pose.y - r.y);
    if (complete_waits_ == 2)
      stepBack(clampd(tune_.whole_view_range_mm - dist, 40.0, tune_.max_retreat_mm), now);
    else if (dist < tune_.model_range_mm - 40.0)
      stepBack(clampd(tune_.model_range_mm - dist, 40.0, tune_.max_retreat_mm), now);
    else
      modelAgain(now);
    return;
  }
  complete_waits_ = 0;
  if (!have_start_) {   // the push begins here
    start_box_ = box_;
    start_box_.pose = world_from_odom_ * box_.pose;
    have_start_ = true;
  }
  // To the face, through it by travel_mm, and back the same way.
  const double fwd = gap + travel_mm;
  w[n++] = forward(fwd);
  w[n++] = forward(-fwd);
  phase_ = Phase::kPush;
  stroke_.valid = true;
  stroke_.retreated = true;   // the model after it is taken from the push start
  stroke_.prim = prim;
  stroke_.box_before = box_;
  stroke_.gap_mm = gap;
  stroke_.forward_mm = fwd;
  // The odometry's heading drift is learnt per mm walked (pilot.cpp,
  // correctedForOdometry); out and back along one line the walk's gain
  // error cancels instead of adding, so the stroke's straight walk is not
  // counted: only the placing turn and sidestep are.
  stroke_.odo_start_mm = odom_.distance_mm + 2.0 * fwd;
  stroke_.robot_start = r;
  ++strokes_;
  sendWalk(w, n, now);
  // What the pushing model expects of the box: the tracker predicts with it
  // when the walk ends (a box pushed along its own length otherwise slides
  // along its lines and merges with its old views: MuJoCo push trial 112,
  // seed 1, a 323 mm box modelled 357 mm long after the first stroke).
  const Pose after =
      box_.pose * Pose(expected.dx * travel_mm, expected.dy * travel_mm, expected.dtheta * travel_mm);
  box_motion_.moved = after * box_.pose.inverse();
  box_motion_.sigma_mm = tune_.stroke_motion_sigma_mm + tune_.stroke_motion_sigma_fraction * travel_mm;
  box_motion_.sigma_rad = tune_.stroke_motion_sigma_rad + 0.5 * std::fabs(expected.dtheta * travel_mm);
  box_moving_ = true;
  box_motion_ready_ = false;
}

}  // namespace hakobu::control
