#include "firmware/cognition/CognitionObject.h"

#include <cmath>

#include "control/head_kinematics.h"
#include "control/head_motion.h"
#include "vision/target_infer.h"

namespace hakobu::cognition {

msg::TargetModel toMessage(const vision::TargetEstimate& m, const vision::TargetSpec& spec) {
  msg::TargetModel t{};
  t.present = m.present ? 1 : 0;
  t.resolved = m.orientation == vision::OrientationState::kResolved ? 1 : 0;
  t.measured = static_cast<std::uint8_t>((m.length_known ? msg::TargetModel::kLengthMeasured : 0) |
                                         (m.width_known ? msg::TargetModel::kWidthMeasured : 0) |
                                         (m.centre_known ? msg::TargetModel::kCentreLocated : 0));
  t.x_mm = m.centre.x;
  t.y_mm = m.centre.y;
  t.orientation_rad = m.heading_rad;
  t.length_mm = m.length_mm;
  t.width_mm = m.width_mm;
  t.height_mm = spec.height_mm;
  t.front_line_mm = m.line_mm[0];
  t.back_line_mm = m.line_mm[1];
  t.cues = m.cues;
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    const vision::Feature& f = m.points[i];
    msg::FeaturePoint& p = t.points[i];
    p.x_mm = f.p.x;
    p.y_mm = f.p.y;
    p.sigma_mm = f.sigma_mm;
    p.observations = f.observations;
    p.valid = f.valid ? 1 : 0;
    p.seen_as = f.seen_as;
    if (!f.valid) t.missing = static_cast<std::uint8_t>(t.missing | (1u << i));
  }
  return t;
}

CognitionObject::CognitionObject()
    : hal::Object(kName), spec_(vision::defaultTargetSpec()), tracker_(spec_), planner_(spec_) {}

void CognitionObject::setTarget(const vision::TargetSpec& spec, const vision::RoleTable& roles) {
  spec_ = spec;
  roles_ = roles;
  have_target_ = true;
  tracker_ = vision::TargetTracker(spec_);
  planner_ = vision::ViewPlanner(spec_);
  looking_ = false;
}

void CognitionObject::setLandmarks(const vision::LandmarkMap& map) {
  localiser_.setMap(map);
  landmark_colours_ = 0;
  for (std::uint32_t c = 1; c < 32 && landmark_colours_ < kMaxLandmarkColours; ++c) {
    if (!(map.colour_mask & (1u << c))) continue;
    vision::RoleTable& t = landmark_roles_[landmark_colours_];
    for (vision::LineRole& r : t.role) r = vision::LineRole::kNone;
    t.role[c] = vision::LineRole::kFront;
    t.colour[0] = static_cast<std::uint8_t>(c);
    t.colour[1] = t.colour[2] = 0;
    ++landmark_colours_;
  }
  if (odo_count_) {
    const msg::Odometry& o = odo_[(odo_next_ - 1 + kOdoHistory) % kOdoHistory];
    localiser_.onOdometry(control::Pose2D(o.x_mm, o.y_mm, o.theta_rad), o.distance_mm);
  }
}

void CognitionObject::localise(const msg::LineSet& m) {
  // The map's tape lies on the floor: its colours' segments onto z = 0.
  const control::Pose2D pose = poseAt(m.timestamp_us);
  bool used = false;
  for (int k = 0; k < landmark_colours_; ++k) {
    vision::PlaneView floor;
    if (projector_->project(m, landmark_roles_[k], 0.0f, &floor) == 0) continue;
    const std::size_t n = floor.count[static_cast<std::size_t>(vision::LineRole::kFront)];
    for (std::size_t i = 0; i < n; ++i) {
      used |= localiser_.observe(floor.seg[static_cast<std::size_t>(vision::LineRole::kFront)][i],
                                 landmark_roles_[k].colour[0], pose, m.timestamp_us);
    }
  }
  if (!used) return;
  ++counters_.landmark_frames;
  if (pilot_) {
    pilot_->onLocalisation(localiser_.worldFromOdom(), static_cast<float>(localiser_.positionSigma()),
                           static_cast<float>(localiser_.headingSigma()), localiser_.lastFixUs());
  }
}

control::Pose2D CognitionObject::poseAt(std::uint64_t t_us, vision::PoseSigma* sigma) const {
  if (sigma) *sigma = vision::PoseSigma{};
  if (odo_count_ == 0) return control::Pose2D();
  auto setSigma = [&](const msg::Odometry& o) {
    if (sigma) *sigma = vision::PoseSigma{o.sigma_xy_mm, o.sigma_theta_rad};
  };
  // Oldest to newest: entries odo_next_ - odo_count_ .. odo_next_ - 1.
  const msg::Odometry* prev = nullptr;
  for (int k = odo_count_; k >= 1; --k) {
    const msg::Odometry& o = odo_[(odo_next_ - k + kOdoHistory) % kOdoHistory];
    if (o.timestamp_us >= t_us) {
      if (!prev || o.timestamp_us == prev->timestamp_us) {
        setSigma(o);
        return control::Pose2D(o.x_mm, o.y_mm, o.theta_rad);
      }
      const double a = double(t_us - prev->timestamp_us) / double(o.timestamp_us - prev->timestamp_us);
      const double dth = control::angleDiff(o.theta_rad, prev->theta_rad);
      if (sigma) {
        sigma->xy_mm = static_cast<float>(prev->sigma_xy_mm + a * (o.sigma_xy_mm - prev->sigma_xy_mm));
        sigma->theta_rad = static_cast<float>(prev->sigma_theta_rad + a * (o.sigma_theta_rad - prev->sigma_theta_rad));
      }
      return control::Pose2D(prev->x_mm + a * (o.x_mm - prev->x_mm), prev->y_mm + a * (o.y_mm - prev->y_mm),
                             prev->theta_rad + a * dth);
    }
    prev = &o;
  }
  setSigma(*prev);
  return control::Pose2D(prev->x_mm, prev->y_mm, prev->theta_rad);   // newer than all: the latest
}

void CognitionObject::onOdometry(const msg::Odometry& m) {
  odo_[odo_next_] = m;
  odo_next_ = (odo_next_ + 1) % kOdoHistory;
  if (odo_count_ < kOdoHistory) ++odo_count_;
  if (m.body_height_mm > 0) kinematic_aimer_.setBody(m.body_height_mm, m.body_pitch_rad, m.body_roll_rad);
  if (localiser_.active()) localiser_.onOdometry(control::Pose2D(m.x_mm, m.y_mm, m.theta_rad), m.distance_mm);
  if (pilot_) {
    pilot_->onOdometry(m);
    pilot_->tick(m.timestamp_us);
    drainPilot();
  }
}

void CognitionObject::onStatus(const msg::WaypointStatus& m) {
  if (pilot_) {
    pilot_->onWaypointStatus(m);
    pilot_->tick(m.timestamp_us);
    drainPilot();
  }
}

void CognitionObject::onRequest(const msg::PilotRequest& m) {
  const std::uint64_t now = nowUs();
  if (pilot_) {
    if (m.kind == msg::PilotRequest::kStop) pilot_->stop(now);
    else pilot_->request(m, now);
    drainPilot();
    return;
  }
  msg::PilotEvent e{};
  e.timestamp_us = now;
  e.request_id = m.request_id;
  e.result = msg::PilotEvent::kFailure;
  e.reason = msg::PilotEvent::kBadRequest;
  msg::setText(e.text, "no pilot in this cognition object");
  if (!event_.send(e)) ++counters_.send_failures;
}

void CognitionObject::drainPilot() {
  if (!pilot_) return;
  msg::WaypointQueue q;
  while (pilot_->popWaypoints(&q)) {
    if (!waypoints_.send(q)) ++counters_.send_failures;
  }
  msg::HeadCommand h;
  while (pilot_->popHead(&h)) {
    if (!head_.send(h)) {
      ++counters_.send_failures;
    } else {
      ++counters_.head_commands;
      expectHead(h);
    }
  }
  // A push stroke ended: the model goes where the pushing model expects
  // the box, for the next views to correct.
  control::Pose2D moved;
  float sigma_mm = 0, sigma_rad = 0;
  while (pilot_->popBoxMotion(&moved, &sigma_mm, &sigma_rad)) {
    tracker_.expectMoved(moved, sigma_mm, sigma_rad);
    planner_.reset();
    ++counters_.box_motions;
  }
  msg::PilotEvent e;
  while (pilot_->popEvent(&e)) {
    if (!event_.send(e)) ++counters_.send_failures;
  }
}

void CognitionObject::onLines(const msg::LineSet& m) {
  ++counters_.lines;
  // Walking: the legs' angles change from frame to frame, and the body's
  // height and pitch taken from them (hence the projection) are unreliable.
  std::int32_t change = 0;
  for (std::size_t j = 0; j < ers7::kNumLegs * ers7::kJointsPerLeg; ++j) {
    const std::int32_t d = m.leg_urad[j] - last_legs_urad_[j];
    change = d > change ? d : (-d > change ? -d : change);
    last_legs_urad_[j] = m.leg_urad[j];
  }
  const bool walking = have_legs_ && change > kStillLegsUrad;
  have_legs_ = true;
  // The head at exposure: the measured angles the LineSet carries (never the
  // commanded ones), and how fast they changed since the previous LineSet.
  std::int32_t head_change = 0;
  for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) {
    const std::int32_t d = m.head_urad[j] - head_urad_[j];
    head_change = d > head_change ? d : (-d > head_change ? -d : head_change);
  }
  const bool have_prev_head = have_head_ && m.timestamp_us > head_t_us_;
  const std::uint64_t prev_head_t = head_t_us_;
  if (have_prev_head) {
    const float dt_s = static_cast<float>(m.timestamp_us - head_t_us_) * 1e-6f;
    head_settled_ = static_cast<float>(head_change) * 1e-6f <= gating_.settled_head_rad_s * dt_s;
  } else {
    head_settled_ = !have_head_ || head_change == 0;
  }
  for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) head_urad_[j] = m.head_urad[j];
  head_t_us_ = m.timestamp_us;
  have_head_ = true;
  // After a head command, the head's pose is known again only once the
  // measured angles have reached the commanded ones, settled.
  bool head_known = head_settled_;
  if (head_expected_) {
    ++expected_frames_;
    float err = 0;
    for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) {
      err = std::fmax(err, std::fabs(static_cast<float>(head_urad_[j]) * 1e-6f - expected_head_[j]));
    }
    // Still for a while after the command: the head stopped somewhere else
    // (clipped, replaced, or in a replay that does not follow commands).
    const std::uint64_t dt = have_prev_head ? m.timestamp_us - prev_head_t : 0;
    expected_still_us_ = head_settled_ ? expected_still_us_ + dt : 0;
    if (err <= gating_.arrive_rad && head_settled_) head_expected_ = false;
    else if (expected_still_us_ >= gating_.still_us) head_expected_ = false;
    else if (expected_frames_ >= gating_.timeout_frames) head_expected_ = false;   // speed alone from here
    else head_known = false;
  }
  vision::PlaneView v;
  if (!projector_ || !have_target_) {
    ++counters_.unprojected;
  } else {
    projector_->project(m, roles_, spec_.height_mm, &v);
  }
  if (walking) ++counters_.walking;
  // Floor landmarks, from a settled head on still legs (as the box's views).
  if (localiser_.active() && projector_ && head_known && !walking) localise(m);
  head_settled_ = head_known;
  merging_ = head_known && (!walking || gating_.walking_sigma_scale > 0);
  sigma_scale_ = walking ? gating_.walking_sigma_scale : 1.0f;
  processView(v, m.frame_number, m.timestamp_us);
  merging_ = true;
  sigma_scale_ = 1;
}

void CognitionObject::processView(const vision::PlaneView& v, std::uint32_t frame, std::uint64_t t_us) {
  vision::inferTarget(v, spec_, &view_);
  if (view_.present) {
    ++counters_.views;
    if (odo_count_ == 0) ++counters_.no_odometry;
    if (!head_settled_) ++counters_.unsettled_head;
    const std::uint32_t rebuilds = tracker_.rebuilds() + tracker_.rebases();
    // The Pilot pushes the box: it moves with the chest, these views are
    // not of a box standing still (its motion comes when the stroke ends).
    const bool pushed = pilot_ && pilot_->boxMoving();
    if (pushed) ++counters_.pushing;
    if (merging_ && !pushed) {
      vision::TargetEstimate weighted = view_;
      if (sigma_scale_ != 1.0f) {
        for (vision::Feature& f : weighted.points) f.sigma_mm *= sigma_scale_;
      }
      vision::PoseSigma sigma;
      const control::Pose2D pose = poseAt(t_us, &sigma);
      const vision::MergeResult r = tracker_.merge(weighted, pose, sigma);
      if (r != vision::MergeResult::kEmpty && r != vision::MergeResult::kRejectedOutlier &&
          r != vision::MergeResult::kRejectedFlip) {
        ++counters_.merged;
      }
    }
    // A fresh or moved model: every point may be seen again.
    if (tracker_.rebuilds() + tracker_.rebases() != rebuilds) planner_.reset();
  }
  // After the robot has moved, points that were out of sight may not be.
  if (odo_count_) {
    const msg::Odometry& o = odo_[(odo_next_ - 1 + kOdoHistory) % kOdoHistory];
    if (std::fabs(o.distance_mm - planned_at_distance_mm_) > kReplanDistanceMm) {
      planner_.reset();
      planned_at_distance_mm_ = o.distance_mm;
    }
  }
  if (planning_ && aimer_ && !(pilot_ && pilot_->busy())) planHead();
  msg::TargetModel t = toMessage(tracker_.model(), spec_);
  t.frame_number = frame;
  t.timestamp_us = t_us;
  t.views = tracker_.views();
  t.rebuilt = tracker_.rebuilds() ? 1 : 0;
  t.confidence = tracker_.confidence();
  t.unseeable = plan_.unseeable;
  t.view_status = static_cast<std::uint8_t>(plan_.status);
  vision::describePlan(plan_, &t);
  t.looks = counters_.looks;
  if (!target_.send(t)) ++counters_.send_failures;
  if (pilot_) {
    pilot_->onTarget(t);
    pilot_->tick(t_us);
    drainPilot();
  }
}

void CognitionObject::planHead() {
  const control::Pose2D robot = poseAt(~std::uint64_t{0});
  if (looking_) {
    // The look is done when the measured head has held the look's angles
    // for look_frames_ LineSets (or, without measured angles, after that
    // many views), or at once when the point it was for became valid.
    ++frames_on_look_;
    bool done = false;
    if (have_head_) {
      const float want[ers7::kNumHeadJoints] = {plan_.head.tilt_rad, plan_.head.pan_rad, plan_.head.nod_rad};
      float err = 0;
      for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) {
        err = std::fmax(err, std::fabs(static_cast<float>(head_urad_[j]) * 1e-6f - want[j]));
      }
      if (err <= gating_.arrive_rad && head_settled_) ++settled_on_look_;
      done = settled_on_look_ >= look_frames_ ||
             (settled_on_look_ > 0 && tracker_.model().points[plan_.point].valid);
      if (!done && frames_on_look_ >= gating_.timeout_frames) {
        done = true;
        ++counters_.look_timeouts;
      }
    } else {
      done = frames_on_look_ >= look_frames_;
    }
    if (!done) return;
    planner_.looked(plan_.point, tracker_.model().points[plan_.point].valid);
    ++counters_.looks;
    looking_ = false;
  }
  plan_ = planner_.plan(tracker_.model(), robot, *aimer_);
  if (plan_.status != vision::ViewPlan::Status::kLook) return;
  msg::HeadCommand h{};
  h.mode = msg::HeadCommand::kAngles;
  h.sequence = ++head_seq_;
  h.tilt_rad = plan_.head.tilt_rad;
  h.pan_rad = plan_.head.pan_rad;
  h.nod_rad = plan_.head.nod_rad;
  if (head_.send(h)) {
    ++counters_.head_commands;
    expectHead(h);
  } else {
    ++counters_.send_failures;
  }
  looking_ = true;
  frames_on_look_ = 0;
  settled_on_look_ = 0;
}

void CognitionObject::expectHead(const msg::HeadCommand& h) {
  control::HeadAngles a;
  if (h.mode == msg::HeadCommand::kAngles) {
    a.tilt = h.tilt_rad;
    a.pan = h.pan_rad;
    a.nod = h.nod_rad;
    a = control::clampHead(a);
  } else if (h.mode == msg::HeadCommand::kLookAtPoint) {
    // What the head motion will do with it (control/head_motion.cpp).
    a = control::lookAt(Eigen::Vector3d(h.point_mm[0], h.point_mm[1], h.point_mm[2]),
                        control::HeadMotionParams{}.look_at_tilt_rad)
            .angles;
  } else {
    head_expected_ = false;   // a scan: the speed alone says when views are usable
    return;
  }
  expected_head_[0] = static_cast<float>(a.tilt);
  expected_head_[1] = static_cast<float>(a.pan);
  expected_head_[2] = static_cast<float>(a.nod);
  head_expected_ = true;
  expected_frames_ = 0;
  expected_still_us_ = 0;
}

}  // namespace hakobu::cognition
