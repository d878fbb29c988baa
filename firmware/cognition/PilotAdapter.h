// The Pilot (control/pilot.h) behind the cognition object's PilotSeam:
//
//   cognition::PilotAdapter pilot;
//   cognition_object.setPilot(&pilot);
//
// Forwards every call; control/ knows nothing of the cognition object.
#pragma once

#include "control/pilot.h"
#include "firmware/cognition/CognitionObject.h"

namespace hakobu::cognition {

class PilotAdapter : public PilotSeam {
 public:
  explicit PilotAdapter(const control::PilotTuning& t = control::PilotTuning()) : pilot_(t) {}
  bool request(const msg::PilotRequest& r, std::uint64_t now_us) override { return pilot_.request(r, now_us); }
  void stop(std::uint64_t now_us) override { pilot_.stop(now_us); }
  void onOdometry(const msg::Odometry& o) override { pilot_.onOdometry(o); }
  void onTarget(const msg::TargetModel& m) override { pilot_.onTarget(m); }
  void onWaypointStatus(const msg::WaypointStatus& s) override { pilot_.onWaypointStatus(s); }
  void onLocalisation(const control::Pose2D& world_from_odom, float sigma_mm, float sigma_rad,
                      std::uint64_t fix_us) override {
    pilot_.onLocalisation(world_from_odom, sigma_mm, sigma_rad, fix_us);
  }
  void tick(std::uint64_t now_us) override { pilot_.tick(now_us); }
  bool popWaypoints(msg::WaypointQueue* out) override { return pilot_.popWaypoints(out); }
  bool popHead(msg::HeadCommand* out) override { return pilot_.popHead(out); }
  bool popEvent(msg::PilotEvent* out) override { return pilot_.popEvent(out); }
  // Cognition plans looks while the Pilot does not aim the head (no request,
  // or the Pilot lends it to complete the model before a success claim).
  bool busy() const override { return pilot_.ownsHead(); }
  bool boxMoving() const override { return pilot_.boxMoving(); }
  bool popBoxMotion(control::Pose2D* moved, float* sigma_mm, float* sigma_rad) override {
    control::BoxMotion m;
    if (!pilot_.popBoxMotion(&m)) return false;
    *moved = m.moved;
    *sigma_mm = static_cast<float>(m.sigma_mm);
    *sigma_rad = static_cast<float>(m.sigma_rad);
    return true;
  }

  control::Pilot& pilot() { return pilot_; }
  const control::Pilot& pilot() const { return pilot_; }

 private:
  control::Pilot pilot_;
};

}  // namespace hakobu::cognition
