#include "control/walk_engine.h"

#include <cmath>

namespace hakobu::control {
namespace {

double clampAbs(double v, double m) { return v > m ? m : (v < -m ? -m : v); }
double cosBlend(double s) { return 0.5 * (1.0 - std::cos(ers7::kPi * s)); }   // 0..1, zero slope at ends
double clamp01(double s) { return s < 0 ? 0 : (s > 1 ? 1 : s); }

// Swing shape: horizontal blend b (0 at lift-off, 1 at touchdown) and
// height h (0..1) at swing progress s.
void swingShape(WalkParams::Locus locus, double s, double* b, double* h) {
  if (locus == WalkParams::kRectangle) {
    // Rounded rectangle: rise, carry, fall, the carry overlapping the
    // corners so that no joint has to stop and start at a sharp corner.
    constexpr double kRise = 0.3, kCarryFrom = 0.15;
    *b = cosBlend(clamp01((s - kCarryFrom) / (1 - 2 * kCarryFrom)));
    if (s < kRise) *h = cosBlend(s / kRise);
    else if (s > 1 - kRise) *h = cosBlend((1 - s) / kRise);
    else *h = 1;
  } else {
    *b = cosBlend(s);
    *h = std::sin(ers7::kPi * s);
  }
}

}  // namespace

WalkEngine::WalkEngine(const WalkParams& params) : p_(params) {
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    const ers7::Leg leg = static_cast<ers7::Leg>(l);
    stance_[l] = legIk(leg, neutral(leg)).angles;
    out_[ers7::legJoint(leg, 0)] = stance_[l].rotator;
    out_[ers7::legJoint(leg, 1)] = stance_[l].elevator;
    out_[ers7::legJoint(leg, 2)] = stance_[l].knee;
    legs_[l].target = neutral(leg);
  }
}

Eigen::Vector3d WalkEngine::neutral(ers7::Leg leg) const {
  const bool front = ers7::isFront(leg);
  return {front ? p_.front_x_mm : p_.rear_x_mm, ers7::isLeft(leg) ? p_.paw_y_mm : -p_.paw_y_mm,
          front ? -p_.front_height_mm : -p_.rear_height_mm};
}

void WalkEngine::reset(const double joints[ers7::kNumJoints]) {
  for (int j = 0; j < ers7::kNumJoints; ++j) {
    const ers7::JointInfo& info = ers7::kJoints[j];
    double q = std::isfinite(joints[j]) ? joints[j] : 0.0;
    out_[j] = q < info.min_rad ? info.min_rad : (q > info.max_rad ? info.max_rad : q);
  }
  for (LegState& s : legs_) s = LegState{};
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) legs_[l].target = neutral(static_cast<ers7::Leg>(l));
  target_ = current_ = executed_ = WalkVelocity{};
  walking_ = false;
  phase_ = 0;
}

WalkVelocity WalkEngine::clipToEnvelope(const WalkVelocity& v, bool* clipped) const {
  *clipped = false;
  WalkVelocity c = v;
  if (!std::isfinite(c.vx_mm_s) || !std::isfinite(c.vy_mm_s) || !std::isfinite(c.omega_rad_s)) {
    *clipped = true;
    return WalkVelocity{};
  }
  const double lim[3] = {ers7::kMaxForwardMmS, ers7::kMaxSidewaysMmS, ers7::kMaxTurnRadS};
  double* axis[3] = {&c.vx_mm_s, &c.vy_mm_s, &c.omega_rad_s};
  for (int a = 0; a < 3; ++a) {   // (rounding-level excess is not counted)
    const double k = clampAbs(*axis[a], lim[a]);
    if (std::fabs(k - *axis[a]) > 1e-9 * lim[a]) *clipped = true;
    *axis[a] = k;
  }
  const double k_locus = p_.locus == WalkParams::kRectangle ? p_.rectangle_speed_factor : 1.0;
  const double ux = p_.max_paw_speed_x_mm_s * k_locus, uy = p_.max_paw_speed_y_mm_s * k_locus;
  double worst = 0;   // largest elliptical norm of a stance paw's speed
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    const Eigen::Vector3d n = neutral(static_cast<ers7::Leg>(l));
    worst = std::fmax(worst, std::hypot((c.vx_mm_s - c.omega_rad_s * n.y()) / ux,
                                        (c.vy_mm_s + c.omega_rad_s * n.x()) / uy));
  }
  if (worst > 1.0) {
    const double k = 1.0 / worst;
    c.vx_mm_s *= k;
    c.vy_mm_s *= k;
    c.omega_rad_s *= k;
    if (worst > 1.0 + 1e-9) *clipped = true;
  }
  return c;
}

void WalkEngine::setCommand(const WalkVelocity& v, std::uint64_t now_us) {
  bool clipped = false;
  target_ = clipToEnvelope(v, &clipped);
  if (clipped) ++counters_.clipped_commands;
  last_command_us_ = now_us;
  have_command_ = true;
}

void WalkEngine::emergencyStop() {
  estop_ = true;
  target_ = current_ = executed_ = WalkVelocity{};
}

void WalkEngine::release() { estop_ = false; }

double WalkEngine::legPhase(ers7::Leg leg) const {
  const bool second_pair = leg == ers7::kRightFront || leg == ers7::kLeftRear;
  double f = phase_ + (second_pair ? 0.5 : 0.0);
  return f >= 1.0 ? f - 1.0 : f;
}

// The paw's velocity relative to the body while it stands on the ground.
Eigen::Vector2d WalkEngine::groundVelocity(ers7::Leg leg, const Eigen::Vector2d& offset) const {
  const Eigen::Vector3d n = neutral(leg);
  const double px = n.x() + offset.x(), py = n.y() + offset.y();
  return {-(current_.vx_mm_s - current_.omega_rad_s * py), -(current_.vy_mm_s + current_.omega_rad_s * px)};
}

// The same at the neutral point for body velocity v.
Eigen::Vector2d WalkEngine::groundVelocityAt(ers7::Leg leg, const WalkVelocity& v) const {
  const Eigen::Vector3d n = neutral(leg);
  return {-(v.vx_mm_s - v.omega_rad_s * n.y()), -(v.vy_mm_s + v.omega_rad_s * n.x())};
}


void WalkEngine::step(std::uint64_t now_us, double joints[ers7::kNumJoints]) {
  const double dt = kFrameS;
  if (estop_) {
    executed_ = WalkVelocity{};
    for (int j = ers7::kLFRotator; j < ers7::kNumJoints; ++j) joints[j] = out_[j];
    return;
  }
  if (p_.watchdog_us && have_command_ && now_us > last_command_us_ + p_.watchdog_us && !isZero(target_)) {
    target_ = WalkVelocity{};
    ++counters_.watchdog_stops;
  }
  const double dv = p_.accel_mm_s2 * dt, dw = p_.accel_rad_s2 * dt;
  current_.vx_mm_s += clampAbs(target_.vx_mm_s - current_.vx_mm_s, dv);
  current_.vy_mm_s += clampAbs(target_.vy_mm_s - current_.vy_mm_s, dv);
  current_.omega_rad_s += clampAbs(target_.omega_rad_s - current_.omega_rad_s, dw);

  bool moving = !isZero(current_);
  for (const LegState& s : legs_) moving = moving || s.offset.norm() > 0.25 || s.lift > 0.01;
  if (moving && !walking_) {
    walking_ = true;
    // LF and RR begin half-way through a swing, RF and LR half-way through
    // a stance: every paw then stays within half a stroke of neutral while
    // the walk accelerates.
    phase_ = p_.duty + 0.5 * (1.0 - p_.duty) - kFrameS / p_.period_s;
    for (LegState& s : legs_) s.swing = false;
  } else if (!moving) {
    walking_ = false;
  }
  if (walking_) {
    phase_ += dt / p_.period_s;
    if (phase_ >= 1.0) phase_ -= 1.0;
  }

  const double t_stance = p_.duty * p_.period_s;
  const double max_offset = 0.5 * p_.max_stroke_mm;
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    const ers7::Leg leg = static_cast<ers7::Leg>(l);
    LegState& s = legs_[l];
    if (walking_) {
      const double psi = legPhase(leg);
      const bool swing = psi >= p_.duty;
      if (swing) {
        const double prog_raw = (psi - p_.duty) / (1.0 - p_.duty);
        if (!s.swing) {
          s.liftoff = s.offset;
          s.swing_from = prog_raw < 0.25 ? 0.0 : prog_raw;
        }
        const double prog = s.swing_from > 0 ? (prog_raw - s.swing_from) / (1.0 - s.swing_from) : prog_raw;
        // Touch down where the coming stance, at the present velocity, is
        // centred on the neutral point.  (Aiming by a predicted velocity would
        // make the touchdown jump when the command jumps.)
        const Eigen::Vector2d touchdown = -groundVelocityAt(leg, current_) * (0.5 * t_stance);
        double b = 0, h = 0;
        swingShape(p_.locus, prog, &b, &h);
        s.offset = s.liftoff + (touchdown - s.liftoff) * b;
        const double travel = (touchdown - s.liftoff).norm();
        // A shortened first swing lifts proportionally less: same vertical speed.
        const double lift = p_.lift_mm * (p_.locus == WalkParams::kRectangle ? p_.rectangle_lift_factor : 1.0) *
                            (1.0 - s.swing_from) *
                            (travel < p_.full_lift_travel_mm ? travel / p_.full_lift_travel_mm : 1.0);
        s.lift = lift * h;
      } else {
        s.offset += groundVelocity(leg, s.offset) * dt;
        s.lift = 0;
      }
      s.swing = swing;
    } else {
      s.lift = 0;
      s.swing = false;
    }
    const double r = s.offset.norm();
    if (r > max_offset) {
      s.offset *= max_offset / r;
      ++counters_.clipped_strokes;
    }
    s.target = neutral(leg) + Eigen::Vector3d(s.offset.x(), s.offset.y(), s.lift);

    const int j0 = ers7::legJoint(leg, 0);
    LegAngles seed;
    seed.rotator = out_[j0];
    seed.elevator = out_[j0 + 1];
    seed.knee = out_[j0 + 2];
    const LegIkResult ik = legIk(leg, s.target, seed);
    if (ik.status != LegIkStatus::kOk) ++counters_.ik_failures;
    const double want[3] = {ik.angles.rotator, ik.angles.elevator, ik.angles.knee};
    for (int k = 0; k < 3; ++k) {
      const ers7::JointInfo& info = ers7::kJoints[j0 + k];
      double q = want[k];
      if (q < info.min_rad || q > info.max_rad) {
        q = q < info.min_rad ? info.min_rad : info.max_rad;
        ++counters_.clipped_joints;
      }
      const double max_step = info.max_speed_rad_s * p_.speed_margin * dt;
      const double d = q - out_[j0 + k];
      if (std::fabs(d) > max_step) {
        q = out_[j0 + k] + clampAbs(d, max_step);
        ++counters_.rate_limited;
      }
      out_[j0 + k] = q;
      joints[j0 + k] = q;
    }
  }
  executed_ = walking_ ? current_ : WalkVelocity{};
}

}  // namespace hakobu::control
