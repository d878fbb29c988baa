// The Pilot: GotoTarget, PushTarget and PushToPose as state machines
// (thesis section IV, DESIGN.md "Approach and push").  Library code hosted
// by the cognition object; it knows messages but no ports or clocks.
//
//   IN   msg::PilotRequest  request() / stop()
//        msg::TargetModel   onTarget()          the box, world (odometry) frame
//        msg::Odometry      onOdometry()        the robot, same frame
//        msg::WaypointStatus onWaypointStatus() progress of our queues
//        time               tick(now_us)        advances the state machine
//   OUT  msg::WaypointQueue popWaypoints()      short walks (<= max_walk_mm)
//        msg::HeadCommand   popHead()           look at the box / scan
//        msg::PilotEvent    popEvent()          exactly one per request
//
// Cycle: model (wait for a view of the box taken after the robot stopped)
// -> plan one short walk -> walk -> model ...  Every request ends in exactly
// one PilotEvent: success, or failure/abort with a reason.  A new request
// while one runs aborts the running one first; kStop aborts at once.
//
// Robot-side: fixed-size state, no heap, no exceptions.
#pragma once

#include <cstdint>

#include "control/pilot_geometry.h"
#include "control/pilot_push_model.h"
#include "firmware/msg/HeadCommand.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/TargetModel.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"

namespace hakobu::control {

// The thesis' first implementation (used when a request field is 0;
// firmware/msg/PilotRequest.h, where the console reads them too).
constexpr float kDefaultSafeDistanceMm = msg::kPilotDefaultSafeDistanceMm;
constexpr float kDefaultSubtendAngleRad = msg::kPilotDefaultSubtendAngleRad;
constexpr float kDefaultApproachAngleRad = msg::kPilotDefaultApproachAngleRad;
constexpr float kDefaultMaxWalkMm = msg::kPilotDefaultMaxWalkMm;
constexpr std::uint8_t kDefaultMaxRetries = msg::kPilotDefaultMaxRetries;

// A request of `kind` with every field at its default: goal at the box's
// back facing it, reacquire by head scan then body turn, no time limit.
msg::PilotRequest makePilotRequest(msg::PilotRequest::Kind kind, std::uint32_t request_id);

// The approach goal of "the back of the box" for the default footprint:
// object-centric x (mm), chest standoff_mm behind the back face; box_depth_mm
// is the box's extent along its own x (the TargetModel's width_mm).
float backGoalX(float box_depth_mm, float standoff_mm);

struct PilotTuning {
  double arrive_mm = 15.0;             // goto: position tolerance (mm)
  double arrive_rad = 0.05;            // goto: heading tolerance (rad)
  double push_start_mm = 30.0;         // push: start pose tolerance (mm)
  double push_start_rad = 0.08;
  int corridor_steps = 3;              // push: approach steps in the start's corridor before the placing walks
  double standoff_mm = msg::kPilotDefaultStandoffMm;   // chest to face at GotoTarget's default goal (mm)
  double pose_tolerance_mm = 25.0;     // PushToPose: stop within (mm)
  double pose_tolerance_rad = 0.06;    // (rad)
  // Pushing under visual feedback: models taken with the chest at the box
  // can be poor (the camera sees one face, near its minimum range).  A
  // stroke starts with the box centre this far away (the chest at least
  // stroke_gap_min_mm from the face) and walks back there; after it, a
  // model that does not fit the box's size or what the push can have done
  // is not believed: the robot steps back to this range and models again
  // (mm).  Nearer measures a stroke better: the walk out to the face and
  // back is shorter, and less of the walk's gain error is left when it has
  // returned (MuJoCo push 200, 350 -> 290 mm with the gap floor: seed 1
  // 91.5 -> 94.0 %, seed 2 92.5 -> 95.0 %).
  double model_range_mm = 290.0;
  double max_retreat_mm = 200.0;       // at most this far back after a stroke (mm)
  // From 60 mm the model of a long box up close was off enough that the
  // walk to the start touched it (MuJoCo push trial 22, seed 1): approach
  // contacts in push 200, seeds 1 + 2, were 50 with a 60 mm floor, 24 with
  // this one, 13 from 350 mm (mm).
  double stroke_gap_min_mm = 100.0;
  // A model still missing points at a push start is looked at again from
  // the modelling range, then from this far (the box centre; mm), where a
  // long face fits the view.  A model whose orientation stays unresolved
  // with the box nearer than this less 50 mm is looked at from here too.
  double whole_view_range_mm = 450.0;
  // A stroke ends where it began, so the box is modelled from its travel
  // farther than the modelling range (about 500 mm), where the box top is
  // seen at a grazing angle and a model's heading is 2-3 deg off.  The
  // first complete model from at least relink_nearer_mm nearer (the next
  // placing walk's) measures the stroke's end again, through the odometry
  // since, corrected by what was learnt while the box stood.  The box's
  // world heading takes this weight of it (0: the far model alone); its
  // position stays the far model's (MuJoCo push 60, seed 1: with both, the
  // belief's position was 152 mm off at the 90th percentile, against 107).
  double relink_nearer_mm = 100.0;
  double relink_weight = 0.75;
  double push_rot_tolerance_rad = 0.06;   // PushTarget: rotation to hold or reach (rad)
  // A translation push whose box has turned more than push_rot_tolerance_rad
  // turns it back with a stroke off the centre line.  On a face narrower
  // than the chest (a 157 mm face under a 160 mm chest: the pushing model
  // predicts no turn at any offset on it, and MuJoCo push trial 54, seed 1,
  // ended 10 deg off after four strokes on the centre) the line moves past
  // the face's end, as long as edge_overlap_mm of the chest's span still
  // meets the face: the chest's edge pushes near the corner.  Such a
  // stroke travels at most correct_travel_mm, then the box is looked at
  // again (the turn per mm there is the least certain number of the model).
  double edge_overlap_mm = 35.0;
  double correct_travel_mm = 60.0;
  // How well the pushing model is expected to know what a stroke did to
  // the box (BoxMotion's 1 sigma): sigma_mm + sigma_fraction * travel, and
  // sigma_rad plus half the predicted turn.  The heading's is wide: the
  // box turns with the walk's heading drift at the chest, which the model
  // does not predict (MuJoCo push 200, seed 1: 0.06 rad, 84.5 %; 0.15 rad,
  // 85.5 %), so the views after the stroke decide it.
  double stroke_motion_sigma_mm = 15.0;
  double stroke_motion_sigma_fraction = 0.3;
  double stroke_motion_sigma_rad = 0.15;
  double stop_short_mm = 35.0;         // a long push aims this short, then finishes (mm)
  int views_to_average = 6;            // fresh views averaged before each decision
  std::uint64_t settle_us = 150000;    // a view counts once this long after a walk (us)
  std::uint64_t model_timeout_us = 2500000;  // wait for a fresh view (us)
  std::uint64_t scan_us = 3000000;     // one head scan (us)
  double speed_mm_s = 150.0;           // expected walk speed, for walk time-outs
  double turn_rad_s = 1.0;
  int max_cycles = 150;                // re-model/re-plan cycles per request
  int max_strokes = 60;                // PushToPose: pushes
  // Before any success claim the Pilot re-models from where it stands
  // (views merged after it stopped, the head on the box) and claims only
  // when that decision agrees with the one before: the box within these of
  // where the previous model had it, the goal still met.
  double verify_agree_mm = 20.0;
  double verify_agree_rad = 0.05;
  // A model still missing feature points when a success is to be confirmed:
  // the Pilot lends the head to cognition's view planning (it looks for the
  // missing points from where the robot stands) for at most this long, then
  // looks at the box again and re-models (us; 0: never).
  std::uint64_t look_around_us = 4000000;
  int max_look_arounds = 2;            // per request
  // A model with no depth yet (one length-wise line seen): GotoTarget plans
  // around the box as this deep behind the seen line (the eval's boxes are
  // 80-200 mm deep), so the safe circle is not measured from the seen face
  // while the rest of the box stands nearer (mm).
  double unmeasured_depth_mm = 200.0;
  // GotoTarget: a step that ends with the chest nearer the outline than
  // this, and nearer than now, is walked only on a model that agrees with
  // the previous decision's (verify_agree_mm / _rad); otherwise the Pilot
  // models again first (at most near_waits times in a row).  Views from
  // beside a box jump by 50-60 mm along it, and the goal leaves the chest
  // about 50 mm from the face (mm).
  double near_chest_mm = 120.0;
  int near_waits = 3;
  // A landmark fix is used when a floor line was seen at most this long ago,
  // the robot has not walked or turned since, and the localiser is at least
  // this sure (us, mm, rad).
  std::uint64_t landmark_fresh_us = 3000000;
  double landmark_sigma_mm = 30.0;
  double landmark_sigma_rad = 0.025;
};

// What a pushing stroke is expected to have done to the box, in the
// odometry frame: box after = moved * box before, within sigma (1 sigma,
// about the box centre).
struct BoxMotion {
  pilot::Pose moved;
  double sigma_mm = 0.0;
  double sigma_rad = 0.0;
};

class Pilot {
 public:
  enum class State : std::uint8_t { kIdle, kModel, kReacquire, kWalk };
  enum class Phase : std::uint8_t { kNone, kModel, kApproach, kPush };

  explicit Pilot(const PilotTuning& tuning = PilotTuning());

  // Starts a request (a running one ends first with kAborted).  Fields at 0
  // take the defaults above.  A bad request ends at once with kBadRequest
  // and returns false.
  bool request(const msg::PilotRequest& r, std::uint64_t now_us);
  // Aborts the running request at once: an abort queue to locomotion and a
  // kAborted/kStopped event.
  void stop(std::uint64_t now_us);

  void onOdometry(const msg::Odometry& o);
  void onTarget(const msg::TargetModel& m);
  void onWaypointStatus(const msg::WaypointStatus& s);
  // A landmark fix (vision/landmarks.h, cognition's Localiser): the odometry
  // frame in the world of the floor landmarks' map, its 1-sigma position
  // (mm) and heading (rad), and when the last floor line was seen (us).
  // While a fix is current and sure (PilotTuning landmark_*), PushToPose's
  // world is the map's, and a push stroke moves the box's world pose by what
  // the fixes before and after it saw the odometry do (see decide()).
  void onLocalisation(const pilot::Pose& world_from_odom, double sigma_mm, double sigma_rad, std::uint64_t fix_us);
  void tick(std::uint64_t now_us);

  bool popWaypoints(msg::WaypointQueue* out);
  bool popHead(msg::HeadCommand* out);
  bool popEvent(msg::PilotEvent* out);

  // The box while the Pilot pushes it: from the moment a stroke's walk is
  // sent until that walk ends, views are not of a box standing still
  // (boxMoving); when it ends, popBoxMotion gives once what the pushing
  // model expects the stroke did to the box, for the model's tracker to
  // predict with (vision::TargetTracker::expectMoved) before it measures.
  bool boxMoving() const { return box_moving_; }
  bool popBoxMotion(BoxMotion* out);

  bool busy() const { return active_; }
  // A request runs and the Pilot aims the head (false while it lends the
  // head to cognition's view planning to complete the model).
  bool ownsHead() const { return active_ && !lend_head_; }
  int lookArounds() const { return look_arounds_; }
  State state() const { return state_; }
  Phase phase() const { return phase_; }
  int cycles() const { return cycles_; }
  // Re-models run to confirm a success before claiming it (this request).
  int verifications() const { return verifications_; }
  const msg::PilotRequest& currentRequest() const { return req_; }
  // The box at the first push stroke (corrected world) and now (odometry frame).
  const pilot::Box& startBox() const { return start_box_; }
  const pilot::Box& box() const { return box_; }
  bool haveBox() const { return have_anchor_; }   // box() and worldFromOdom() hold a belief
  // The Pilot's drift correction: its world (the odometry frame when the
  // request began, corrected by the box as a landmark) from the odometry frame.
  const pilot::Pose& worldFromOdom() const { return world_from_odom_; }

 private:
  struct Stroke {
    bool valid = false;
    pilot::PushPrimitive prim;
    pilot::Box box_before;
    double gap_mm = 0.0;        // chest to face when the forward walk began
    double forward_mm = 0.0;    // planned forward walk
    double odo_start_mm = 0.0;  // odometry distance when the queue was sent
    pilot::Pose robot_start;    // odometry pose when the queue was sent
    bool retreated = false;     // stepped back to re-model after it
  };

  void decide(std::uint64_t now);
  void decideGoto(std::uint64_t now);
  void decidePush(std::uint64_t now);
  void decidePushToPose(std::uint64_t now);
  void decideLook(std::uint64_t now);
  // Walks one approach step toward goal (object-centric); true when arrived.
  bool approachStep(const pilot::Box& box, const pilot::GotoParams& gp, std::uint64_t now);
  // The box GotoTarget plans around: box_, given a depth when it has none.
  pilot::Box gotoBox() const;
  void observeStroke();
  // PushTarget and PushToPose: one stroke along prim, travel_mm beyond
  // contact, as a straight walk out to the face and back the same way to
  // where it began (the walk's gain error, which turns the robot, largely
  // cancels over the way back), from a push start at the modelling range;
  // or, when the robot is not there, the walk that places it (the box
  // still stands, so it corrects that walk's error).
  // One stroke along prim for travel_mm after contact; expected: the box's
  // response per mm the caller planned with (for the tracker, BoxMotion).
  void pushStroke(const pilot::PushPrimitive& prim, double travel_mm, const pilot::PushResponse& expected,
                  std::uint64_t now);
  bool tooCloseToJudge() const;
  // How far to walk toward the box to see it from the modelling range, when
  // it stands more than kFarBeyondRangeMm beyond it (after a stroke: where
  // the pushing model expects it, a long stroke pushed it away; otherwise
  // where the present model has it); 0 otherwise (mm).
  double walkToRange() const;
  // A present model whose orientation is still unresolved, its centre
  // within the modelling range (+50 mm) of the robot.
  bool unresolvedNearby() const;
  // A decision says the goal is met: true when it confirms the previous
  // decision's (a re-model with views merged since, the box where that one
  // had it); otherwise re-models (stepping back first when pushing with the
  // chest at the box) and returns false.
  bool confirmed(std::uint64_t now);
  bool closeModelSuspect() const;   // after a stroke: the model up close does not fit
  // After a stroke: the model's size differs from the box's before it, or it
  // moved or turned more than the stroke can have moved it.
  bool strokeModelSuspect() const;
  bool sizeSuspect() const;   // the model's size does not fit the box's before the stroke
  void stepBack(double mm, std::uint64_t now);
  // Model again from here, view planning first looking for missing points.
  void modelAgain(std::uint64_t now);
  double rotationOffset(const pilot::PushPrimitive& base, double travel_mm, double want_rad) const;

  pilot::GotoParams gotoParams(const pilot::Vec2& goal_object, double goal_theta_object,
                               double arrive_mm, double arrive_rad) const;
  pilot::Pose robotPose() const;
  bool modelFresh() const;
  bool modelJumped() const;   // the box moved far more than odometry drift explains
  bool modelComplete() const;
  void sendWalk(const msg::Waypoint* w, std::uint32_t n, std::uint64_t now);
  void lookAtBox();
  void headScan();
  void enterModel(std::uint64_t now, std::uint64_t views_after_us);
  void finish(std::uint8_t result, std::uint8_t reason, const char* text, double err_mm,
              double err_rad, std::uint64_t now);
  void pushEvent(const msg::PilotEvent& e);

  PilotTuning tune_;
  pilot::Footprint fp_;
  msg::PilotRequest req_{};
  bool active_ = false;
  State state_ = State::kIdle;
  Phase phase_ = Phase::kNone;
  std::uint64_t start_us_ = 0, state_since_us_ = 0, views_after_us_ = 0, walk_deadline_us_ = 0;
  std::uint64_t last_now_us_ = 0;
  std::uint32_t next_queue_id_ = 1, walking_queue_id_ = 0;
  int cycles_ = 0, reacquire_attempts_ = 0, strokes_ = 0, stuck_ = 0;
  int reacquire_step_ = 0;
  int retreats_ = 0;
  bool verify_armed_ = false;      // the last decision said "met"; this one must confirm it
  int verify_cycle_ = 0;           // the cycle of that decision
  int verifications_ = 0;
  pilot::Box verify_box_;          // the box (odometry frame) at that decision
  bool remeasure_ = false;         // push: the next model re-measures the box (not drift)
  // The stroke's end, measured from afar, waiting for a nearer model (see
  // PilotTuning::relink_weight): the odometry pose, path length and
  // correction when it was measured, and the range it was measured from.
  struct Relink {
    bool pending = false;
    pilot::Pose robot;
    double distance_mm = 0.0;
    pilot::Pose world_from_odom;
    double range_mm = 0.0;
  };
  Relink relink_;
  bool relinkReady() const;   // this model measures the pending stroke end again
  bool lend_head_ = false;         // the head is cognition's view planning's until lend_until_us_
  std::uint64_t lend_until_us_ = 0;
  int look_arounds_ = 0;
  int unresolved_backoffs_ = 0;    // steps back for a box seen close but unresolved

  msg::Odometry odom_{};
  bool have_odom_ = false;
  msg::TargetModel model_{};
  bool have_model_ = false;
  msg::WaypointStatus status_{};
  bool have_status_ = false;

  pilot::Box box_;             // as modelled now, odometry frame
  pilot::Box start_box_;       // at the first push stroke, drift-corrected world
  bool have_box_ = false, have_start_ = false;
  pilot::Pose world_from_odom_;   // odometry drift correction (see decide())
  // The latest landmark fix (onLocalisation).
  struct LandmarkFix {
    bool have = false;
    pilot::Pose world_from_odom;
    double sigma_mm = 0.0, sigma_rad = 0.0;
    std::uint64_t fix_us = 0;
    double distance_mm = 0.0, theta_rad = 0.0;   // the odometry when it came
  };
  LandmarkFix fix_;
  // The last decision, if it had a usable fix: the fix and the world it
  // left (a stroke's end is measured against them).
  struct FixAtDecision {
    bool valid = false;
    pilot::Pose fix, chain;
  };
  FixAtDecision fix_decided_;
  bool landmarkFixUsable(std::uint64_t now) const;
  pilot::Pose box_world_;         // the box in the corrected world
  bool have_anchor_ = false;
  double contact_travel_mm_ = 0.0;   // pusher travel after contact, this request (mm)
  // Odometry scale learnt while the box stands still (true / odometry).
  pilot::Pose rel_robot_, rel_odo_;  // robot in the box frame, and by odometry, at the last decision
  double rel_dist_ = 0.0;            // odometry path length at the last decision (mm)
  bool have_rel_ = false;
  double sxy_ = 0.0, sxx_ = 0.0;
  double h_aa_ = 0.0, h_ad_ = 0.0, h_dd_ = 0.0, h_ae_ = 0.0, h_de_ = 0.0;   // heading-error fit
  int h_n_ = 0;
  double odo_scale_ = 1.0, turn_scale_ = 1.0, drift_rad_per_mm_ = 0.0;
  double line_shift_mm_ = 0.0;       // PushTarget: outward shift of a turning push's line (mm)
  double last_turn_ratio_ = 1.0;     // observed / predicted turn of the last stroke
  int stroke_count_for_shift_ = 0;
  int jump_waits_ = 0;
  pilot::Box prev_goto_box_;         // GotoTarget: the box of the previous decision
  bool have_prev_goto_box_ = false;
  int near_waits_ = 0;
  int avg_n_ = 0;                 // views averaged for the next decision
  double avg_x_ = 0.0, avg_y_ = 0.0, avg_c_ = 0.0, avg_s_ = 0.0;
  std::uint64_t avg_last_us_ = 0;
  std::uint32_t avg_last_views_ = 0;   // the model's view count when last averaged in
  std::uint32_t views_mark_ = 0;       // the model's view count when the last walk ended
  bool have_views_mark_ = false;
  bool pushing_ = false;       // PushTarget: start pose reached, strokes under way
  Stroke stroke_;
  pilot::PushPrimitive push_prim_;          // PushTarget: the request's line of action
  pilot::PushAdaptation push_adapt_;        // PushTarget
  pilot::PushAdaptation adapt_[4][5];       // PushToPose: per face and offset class
  int pose_prim_face_ = -1, pose_prim_off_ = -1;
  // PushToPose's own state (pilot_pushto.cpp), reset when a new request's
  // first decision sees pose_request_us_ != start_us_.
  std::uint64_t pose_request_us_ = ~std::uint64_t{0};
  int pose_aligns_ = 0;              // placing walks in a row before a stroke
  int corridor_steps_ = 0;           // approach steps in a row to a push start already in its corridor
  int complete_waits_ = 0;           // looks again for a model missing points, around a stroke
  int suspect_waits_ = 0;            // looks again at a stroke's end for a model that does not fit
  double pose_var_mm2_ = 0.0;        // the belief's variance from the strokes so far (mm^2)
  double pose_var_rad2_ = 0.0;       // (rad^2)
  bool pose_anchor_complete_ = false;   // the world anchor came from a model missing no points
  double pose_start_path_mm_ = 0.0;     // odometry path length at the first decision (mm)

  bool box_moving_ = false;           // a stroke's walk runs (boxMoving)
  BoxMotion box_motion_;              // what that stroke is expected to do
  bool box_motion_ready_ = false;     // the stroke ended: popBoxMotion has it

  msg::WaypointQueue out_queue_{};
  bool out_queue_ready_ = false;
  msg::HeadCommand out_head_{};
  bool out_head_ready_ = false;
  std::uint32_t head_seq_ = 0;
  static constexpr int kEventSlots = 4;
  msg::PilotEvent events_[kEventSlots];
  int event_head_ = 0, event_count_ = 0;
};

// When a PushTarget ends, from the Pilot's belief: displacement disp (mm)
// and rotation rot (rad) since the first stroke, for the request's D (mm)
// and R (rad).
struct PushTermination {
  double band_mm = 0.0;   // |disp - D| within this: a success claim (mm)
  bool done_t = false;    // the distance is reached (or none was asked)
  bool over = false;      // pushed beyond the band and the request's 15 %: an overshoot
  bool done_r = false;    // the rotation is reached (or held, for R == 0)
  // The heading within the request's 10 deg of R: when no more pushing is
  // possible, the success the request asked for.
  bool heading_met = false;
};
PushTermination pushTermination(double D, double R, double disp, double rot, double rot_tol);
// The box travel the next stroke aims at with remaining_mm still to go:
// short of it by stop_short_mm or 20 % when far, 80 % of it near the goal.
double pushStrokeAim(double remaining_mm, double stop_short_mm);

// A box seen (odometry frame) with the robot at robot_now after a walk from
// robot_before (walked_mm of path), placed where it is relative to the
// robot's pose before the walk when the walk is corrected by the odometry's
// learnt errors: its scale, its turn scale and its heading drift per mm.
pilot::Pose correctedForOdometry(const pilot::Pose& robot_before, const pilot::Pose& robot_now, double walked_mm,
                                 const pilot::Pose& seen, double odo_scale, double turn_scale,
                                 double drift_rad_per_mm);

// PushToPose claims success when its belief of the box is within these of
// the goal, given the variance the strokes so far added to that belief
// (mm^2, rad^2): two standard deviations inside the criterion, bounded.
struct PoseClaimBand {
  double mm = 0.0;    // (mm)
  double rad = 0.0;   // (rad)
};
PoseClaimBand poseClaimBand(double var_mm2, double var_rad2);

const char* pilotReasonName(std::uint8_t reason);   // "NONE", "TARGET_LOST", ...

}  // namespace hakobu::control
