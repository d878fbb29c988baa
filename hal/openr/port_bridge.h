// OPEN-R glue: binds a hakobu object's ports (hal/object.h) to the OSubject
// and OObserver arrays that stubgen2 makes from the object's stub.cfg.
//
// Ports are matched by position: subjects in stub.cfg order to subject[i],
// observers to observer[i] (each object declares its ports in stub.cfg
// order).  Plain hakobu messages travel as bytes (OSubject::SetData); the
// three robot-comm messages are converted to and from OPEN-R's own types:
//   OFbkImageVectorData    -> msg::CameraFrame  (layer H, six bands)
//   OSensorFrameVectorData -> msg::SensorFrame  (joints in ers7::Joint order)
//   msg::EffectorCommand   -> OCommandVectorData (RCRegion, JOINT_COMMAND2)
// No heap in the frame path: converted messages live in this object.
// Built only against an installed OPEN-R SDK (see hal/openr/CMakeLists.txt).
#pragma once

#include <OPENR/OObject.h>
#include <OPENR/OObserver.h>
#include <OPENR/OSubject.h>
#include <OPENR/ODataFormats.h>

#include "firmware/msg/CameraFrame.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/SensorFrame.h"
#include "hal/object.h"

namespace hakobu::openr {

class PortBridge : public hal::Transport {
 public:
  static constexpr int kMaxPorts = 16;
  explicit PortBridge(hal::Object& object) : object_(object) {}

  // DoInit, after NEW_ALL_SUBJECT_AND_OBSERVER: binds the ports; false (and
  // an OSYSLOG line) when the object's ports and the stub's do not match.
  bool bind(OSubject** subjects, int num_subjects, OObserver** observers, int num_observers);
  // The stub's notify entry of observer `index`: converts and delivers.
  void notify(int index, const ONotifyEvent& event);
  // The stub's ready entry of subject `index`.
  void ready(int index, const OReadyEvent& event);

  bool publish(hal::Port& from, const void* data, std::size_t size) override;
  void assertReady(hal::Port& observer) override;

 private:
  enum class Kind : unsigned char { kPlain, kImage, kSensor, kEffector };
  static Kind kindOf(const hal::Port& p);
  bool openJoints();
  bool publishEffector(int index, const msg::EffectorCommand& c);
  void toCameraFrame(OFbkImageVectorData* v);
  void toSensorFrame(OSensorFrameVectorData* v);

  hal::Object& object_;
  OSubject** subjects_ = nullptr;
  OObserver** observers_ = nullptr;
  hal::SubjectBase* subject_ports_[kMaxPorts] = {};
  hal::ObserverBase* observer_ports_[kMaxPorts] = {};
  int num_subjects_ = 0;
  int num_observers_ = 0;

  // Robot comm: primitives of the joints in ers7::Joint order, and where
  // each joint sits in the sensor vector (found on the first frame).
  bool joints_open_ = false;
  OPrimitiveID joint_ids_[ers7::kNumJoints] = {};
  int sensor_index_[ers7::kNumJoints] = {};
  bool sensor_map_ready_ = false;
  static constexpr int kEffectorRegions = 2;   // double-buffered command vectors
  RCRegion* effector_regions_[kEffectorRegions] = {};
  int next_region_ = 0;
  msg::CameraFrame frame_{};
  msg::SensorFrame sensor_{};
};

}  // namespace hakobu::openr
