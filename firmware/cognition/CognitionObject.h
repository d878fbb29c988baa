// The Cognition object: builds the box (Target) model from the lines vision
// sees, plans where to look next, and hosts the Pilot.
//
//   observes  Lines     LineSet         (Vision)      newest wins, depth 2
//   observes  Odometry  Odometry        (Locomotion)  newest wins, depth 4
//   observes  Status    WaypointStatus  (Locomotion)  reject, depth 8
//   observes  Request   PilotRequest    (Console)     reject, depth 4
//   subject   Target    TargetModel     every LineSet, world (odometry) frame
//   subject   Head      HeadCommand     view planning (or the Pilot's looks)
//   subject   Waypoints WaypointQueue   the Pilot's short walks
//   subject   Event     PilotEvent      one per Pilot request
//
// Per LineSet: project (vision/target_project.h) -> infer one view
// (vision/target_infer.h) -> merge at the odometry pose of the exposure
// (vision/target_merge.h) -> publish TargetModel -> when the Pilot does not
// own the head, plan the next look (vision/target_view.h) -> HeadCommand.
//
// The Pilot (control/pilot*) plugs in through PilotSeam: setPilot() hands
// the object one; without a Pilot, requests end at once in a failure event
// saying so.  The projector and the head aimer are interfaces as well, so
// tests and tools can run the object on plane-level inputs.
#pragma once

#include <cstdint>

#include "firmware/msg/all.h"
#include "hal/object.h"
#include "vision/landmarks.h"
#include "vision/target_merge.h"
#include "vision/target_project.h"
#include "vision/target_aim.h"
#include "vision/target_spec.h"
#include "vision/target_view.h"

namespace hakobu::cognition {

// What the cognition object needs of a Pilot (control/pilot.h provides it).
class PilotSeam {
 public:
  virtual ~PilotSeam() = default;
  virtual bool request(const msg::PilotRequest& r, std::uint64_t now_us) = 0;
  virtual void stop(std::uint64_t now_us) = 0;
  virtual void onOdometry(const msg::Odometry& o) = 0;
  virtual void onTarget(const msg::TargetModel& m) = 0;
  virtual void onWaypointStatus(const msg::WaypointStatus& s) = 0;
  virtual void tick(std::uint64_t now_us) = 0;
  virtual bool popWaypoints(msg::WaypointQueue* out) = 0;
  virtual bool popHead(msg::HeadCommand* out) = 0;
  virtual bool popEvent(msg::PilotEvent* out) = 0;
  virtual bool busy() const = 0;   // a request is running (it owns the head)
  // A landmark fix (vision/landmarks.h): the odometry frame in the map's
  // world, 1-sigma position (mm) and heading (rad), time of the last seen line.
  virtual void onLocalisation(const control::Pose2D& world_from_odom, float sigma_mm, float sigma_rad,
                              std::uint64_t fix_us) {
    (void)world_from_odom;
    (void)sigma_mm;
    (void)sigma_rad;
    (void)fix_us;
  }
  // The Pilot pushes the box: views now are not of a box standing still.
  virtual bool boxMoving() const { return false; }
  // Once per push stroke, when it ends: the box is expected at moved * model
  // (odometry frame), within sigma_mm / sigma_rad.
  virtual bool popBoxMotion(control::Pose2D* moved, float* sigma_mm, float* sigma_rad) {
    (void)moved;
    (void)sigma_mm;
    (void)sigma_rad;
    return false;
  }
};

// The TargetModel message for a model (world frame).
msg::TargetModel toMessage(const vision::TargetEstimate& m, const vision::TargetSpec& spec);

struct CognitionCounters {
  std::uint32_t lines = 0;          // LineSets received
  std::uint32_t views = 0;          // LineSets that showed the box
  std::uint32_t unprojected = 0;    // LineSets dropped: no projector or roles yet
  std::uint32_t no_odometry = 0;    // views merged without any odometry (pose taken as origin)
  std::uint32_t walking = 0;        // LineSets taken while the legs were moving
  std::uint32_t merged = 0;         // views merged into the model
  std::uint32_t unsettled_head = 0; // views not merged: the head was moving at exposure
  std::uint32_t pushing = 0;        // views not merged: the Pilot was pushing the box
  std::uint32_t box_motions = 0;    // push strokes the tracker predicted the box's motion over
  std::uint32_t head_commands = 0;  // HeadCommands sent
  std::uint32_t looks = 0;          // planned looks ended (the head settled there, or timed out)
  std::uint32_t look_timeouts = 0;  // looks ended because the head never settled at the angles
  std::uint32_t send_failures = 0;  // sends refused by an observer
  std::uint32_t landmark_frames = 0;  // LineSets whose floor lines corrected the localiser
};

// How the object treats the head and the legs at a view's exposure.
struct ViewGating {
  // A view is merged only when the head's measured angles (the LineSet's,
  // from the sensor frames at exposure) moved slower than this since the
  // previous LineSet.  Off by default (1000 rad/s): the commanded-look rule
  // below already holds back the views of a head on its way, and a tighter
  // speed gate dropped useful views in the corpus replay (length median
  // 4.35 -> 6.38 mm at 0.25-1 rad/s).  Lower it for heads moved by others.
  float settled_head_rad_s = 1000.0f;
  // A planned look counts as done after this many LineSets with the
  // measured head within arrive_rad of the commanded angles and settled;
  // after timeout_frames without, it ends anyway (a look that failed).
  float arrive_rad = 0.03f;
  int timeout_frames = 60;
  // After a head command, views are merged again once the measured head
  // reached the commanded angles, or has been still this long (it stopped
  // elsewhere: clipped, replaced, a replay's recorded head).  Longer than
  // the command's latency to the joints plus a sensor frame (~100 ms).
  std::uint64_t still_us = 200000;
  // Views taken while walking: merged with their point uncertainty
  // multiplied by this (the body pose comes from odometry at exposure and
  // the body's height and pitch from the moving legs); 0: not merged.
  float walking_sigma_scale = 0;
};

class CognitionObject : public hal::Object {
 public:
  static constexpr const char* kName = "Cognition";
  CognitionObject();

  // The box's spec and the colour roles (.col names matched by bindRoles).
  void setTarget(const vision::TargetSpec& spec, const vision::RoleTable& roles);
  void setProjector(const vision::LineProjector* p) { projector_ = p; }
  // The head aimer for view planning; by default the head kinematics with
  // the body pose from odometry.
  void setAimer(const vision::HeadAimer* a) { aimer_ = a; }
  void setPilot(PilotSeam* p) { pilot_ = p; }
  bool hasTarget() const { return have_target_; }
  bool hasPilot() const { return pilot_ != nullptr; }
  bool hasProjector() const { return projector_ != nullptr; }
  // Floor landmarks (LANDMARK.CFG): segments of the map's colours are
  // projected onto the floor and localise the robot; the Pilot gets each
  // fix.  An empty map turns localisation off (the default).
  void setLandmarks(const vision::LandmarkMap& map);
  const vision::Localiser& localiser() const { return localiser_; }
  // View planning on/off (on by default); the Pilot owns the head while busy.
  void setPlanning(bool on) { planning_ = on; }
  // LineSets the head holds a planned look (settled at its angles) before
  // the look counts as done.
  void setLookFrames(int n) { look_frames_ = n; }
  void setGating(const ViewGating& g) { gating_ = g; }
  const ViewGating& gating() const { return gating_; }

  const vision::TargetTracker& tracker() const { return tracker_; }
  vision::TargetTracker& tracker() { return tracker_; }
  const vision::ViewPlan& lastPlan() const { return plan_; }
  const vision::ViewPlanner& planner() const { return planner_; }
  bool looking() const { return looking_; }   // a planned look is under way (plan_.point)
  const vision::TargetEstimate& lastView() const { return view_; }
  const CognitionCounters& counters() const { return counters_; }

  // The plane-level entry (what onLines does after projection): one view at
  // exposure time t_us.  onLines merges only views taken with the head
  // settled (ViewGating) and, unless walking_sigma_scale > 0, standing still
  // (legs unchanged since the previous LineSet); the others are inferred
  // (lastView) but not merged.  Called directly (no LineSet), the view is
  // merged and a look ends after look_frames views.
  void processView(const vision::PlaneView& v, std::uint32_t frame, std::uint64_t t_us);

 private:
  void onLines(const msg::LineSet& m);
  void onOdometry(const msg::Odometry& m);
  void onStatus(const msg::WaypointStatus& m);
  void onRequest(const msg::PilotRequest& m);
  void drainPilot();
  void planHead();
  // A HeadCommand went out (planner's or Pilot's): until the measured head
  // has reached its angles, views are not merged.
  void expectHead(const msg::HeadCommand& h);
  // The odometry pose at t_us (interpolated), and its uncertainty then.
  control::Pose2D poseAt(std::uint64_t t_us, vision::PoseSigma* sigma = nullptr) const;

  // Ports, in stub.cfg order: subjects, then observers.
  hal::Subject<msg::TargetModel> target_{this, "Target"};
  hal::Subject<msg::HeadCommand> head_{this, "Head"};
  hal::Subject<msg::WaypointQueue> waypoints_{this, "Waypoints"};
  hal::Subject<msg::PilotEvent> event_{this, "Event"};
  hal::Observer<msg::LineSet> lines_{this, "Lines", &CognitionObject::onLines,
                                     hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::Odometry> odometry_{this, "Odometry", &CognitionObject::onOdometry,
                                         hal::Overflow::kNewestWins, 4};
  hal::Observer<msg::WaypointStatus> status_{this, "Status", &CognitionObject::onStatus,
                                             hal::Overflow::kReject, 8};
  hal::Observer<msg::PilotRequest> request_{this, "Request", &CognitionObject::onRequest,
                                            hal::Overflow::kReject, 4};

  vision::TargetSpec spec_;
  vision::RoleTable roles_{};
  bool have_target_ = false;
  const vision::LineProjector* projector_ = nullptr;
  vision::KinematicAimer kinematic_aimer_;
  const vision::HeadAimer* aimer_ = &kinematic_aimer_;
  PilotSeam* pilot_ = nullptr;
  vision::TargetTracker tracker_;
  vision::Localiser localiser_;
  // One role table per landmark colour: its class (colour[0]) as the only role.
  static constexpr int kMaxLandmarkColours = 4;
  vision::RoleTable landmark_roles_[kMaxLandmarkColours] = {};
  int landmark_colours_ = 0;
  void localise(const msg::LineSet& m);
  vision::ViewPlanner planner_;
  vision::ViewPlan plan_;
  vision::TargetEstimate view_;
  bool planning_ = true;
  ViewGating gating_;
  int look_frames_ = 3;
  int frames_on_look_ = 0;    // LineSets since the look was commanded
  int settled_on_look_ = 0;   // of them, with the head settled at the look's angles
  bool looking_ = false;
  // The head at the latest LineSet's exposure (measured), and whether it
  // was settled (slower than gating_.settled_head_rad_s).
  bool have_head_ = false, head_settled_ = true;
  std::int32_t head_urad_[ers7::kNumHeadJoints] = {};
  std::uint64_t head_t_us_ = 0;
  float sigma_scale_ = 1;     // this view's point uncertainties are scaled by it
  // After a head command: the angles the head is going to, until the
  // measured head gets there (or timeout_frames LineSets pass).  The
  // LineSet's angles may be the latest sensor sample's, up to ~40 ms old, so
  // a view just after a command can show the old angles while the camera
  // already moves: such views are not merged.
  bool head_expected_ = false;
  float expected_head_[ers7::kNumHeadJoints] = {};
  int expected_frames_ = 0;
  std::uint64_t expected_still_us_ = 0;   // exposure time the head has been still since
  std::uint32_t head_seq_ = 0;
  static constexpr float kReplanDistanceMm = 50;   // walked before hidden points are tried again
  float planned_at_distance_mm_ = 0;

  // Leg joints moving more than this between LineSets mean walking.
  static constexpr std::int32_t kStillLegsUrad = 20000;
  std::int32_t last_legs_urad_[ers7::kNumLegs * ers7::kJointsPerLeg] = {};
  bool have_legs_ = false;
  bool merging_ = true;   // this view may be merged (head settled; standing, or walking merges on)
  static constexpr int kOdoHistory = 16;   // ~0.5 s of odometry at 32 ms
  msg::Odometry odo_[kOdoHistory] = {};
  int odo_count_ = 0, odo_next_ = 0;
  CognitionCounters counters_;
};

}  // namespace hakobu::cognition
