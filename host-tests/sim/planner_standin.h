#pragma once
// Stands in for Cognition in the simulator's walking tests: sends one
// waypoint queue once odometry flows, keeps the last odometry and every
// WaypointStatus; has the rest of Cognition's ports so CONNECT.CFG wires.

#include <vector>

#include "firmware/msg/HeadCommand.h"
#include "firmware/msg/LineSet.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/TargetModel.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"
#include "hal/object.h"

namespace hakobu::simtest {

class Planner : public hal::Object {
 public:
  Planner() : hal::Object("Cognition") {}
  msg::WaypointQueue queue{};
  msg::Odometry last_odo{};
  std::vector<msg::WaypointStatus> statuses;
  bool sent = false;

 private:
  void onOdo(const msg::Odometry& o) {
    last_odo = o;
    if (!sent) sent = out_.send(queue);
  }
  void onStatus(const msg::WaypointStatus& s) { statuses.push_back(s); }
  void onLines(const msg::LineSet&) {}
  void onRequest(const msg::PilotRequest&) {}
  hal::Subject<msg::WaypointQueue> out_{this, "Waypoints"};
  hal::Observer<msg::Odometry> odo_{this, "Odometry", &Planner::onOdo, hal::Overflow::kNewestWins, 4};
  hal::Observer<msg::WaypointStatus> st_{this, "Status", &Planner::onStatus, hal::Overflow::kReject, 64};
  hal::Subject<msg::TargetModel> target_{this, "Target"};
  hal::Subject<msg::HeadCommand> head_{this, "Head"};
  hal::Subject<msg::PilotEvent> event_{this, "Event"};
  hal::Observer<msg::LineSet> lines_{this, "Lines", &Planner::onLines, hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::PilotRequest> request_{this, "Request", &Planner::onRequest, hal::Overflow::kReject, 4};
};

}  // namespace hakobu::simtest
