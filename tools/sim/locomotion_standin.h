#pragma once
// A do-nothing Locomotion object for harnesses that record or replay
// without walking: it has the real object's ports (so CONNECT.CFG wires
// unchanged), ignores sensor frames, waypoints and head commands, and
// sends only what its owner tells it to: odometry and effector commands.
// Used by the spread recorder (tools/sim/spread.cpp), which moves the head
// itself, and by log replay (tools/replay/replay.cpp), which republishes
// the logged odometry.

#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/HeadCommand.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/SensorFrame.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"
#include "hal/object.h"

namespace hakobu::sim {

class LocomotionStandIn : public hal::Object {
 public:
  LocomotionStandIn() : hal::Object("Locomotion") {}
  bool sendOdometry(const msg::Odometry& o) { return odometry_.send(o); }
  bool sendEffector(const msg::EffectorCommand& c) { return effector_.send(c); }

 private:
  void onSensor(const msg::SensorFrame&) {}
  void onWaypoints(const msg::WaypointQueue&) {}
  void onHead(const msg::HeadCommand&) {}
  hal::Subject<msg::EffectorCommand> effector_{this, "Effector"};
  hal::Subject<msg::Odometry> odometry_{this, "Odometry"};
  hal::Subject<msg::WaypointStatus> status_{this, "Status"};
  hal::Observer<msg::SensorFrame> sensor_{this, "Sensor", &LocomotionStandIn::onSensor, hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::WaypointQueue> waypoints_{this, "Waypoints", &LocomotionStandIn::onWaypoints,
                                               hal::Overflow::kNewestWins, 4};
  hal::Observer<msg::HeadCommand> head_{this, "Head", &LocomotionStandIn::onHead, hal::Overflow::kNewestWins, 4};
};

}  // namespace hakobu::sim
