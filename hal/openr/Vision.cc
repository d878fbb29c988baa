// The Vision OPEN-R object: ObjectName Vision, services as in its stub.cfg.
// stubgen2 generates def.h (numOfSubject, numOfObserver) and the entry
// stubs that call the functions below.
#include <OPENR/OObject.h>
#include <OPENR/OObserver.h>
#include <OPENR/OSubject.h>
#include <OPENR/core_macro.h>

#include "def.h"
#include "firmware/vision/VisionObject.h"
#include "hal/openr/object_glue.h"

class Vision : public OObject {
 public:
  OSubject* subject[numOfSubject];
  OObserver* observer[numOfObserver];

  OStatus DoInit(const OSystemEvent&) override {
    NEW_ALL_SUBJECT_AND_OBSERVER;
    REGISTER_ALL_ENTRY;
    SET_ALL_READY_AND_NOTIFY_ENTRY;
    // On the robot camera frames and joint samples arrive in separate
    // messages: a frame waits (bounded) for the sensor frame covering its
    // exposure, so its LineSet carries the head angles at exposure.
    glue_.object.config().sensor_wait_us = hakobu::vision::kSensorWaitUs;
    // The colour table from the stick (OPEN-R/MW/DATA/COLOR.TM, COLOR.COL).
    hakobu::setup::SetupLog log;
    hakobu::setup::setUpVision(glue_.object, hakobu::setup::kStickDataDir, &log);
    hakobu::openr::printSetupLog(log);
    return glue_.init(subject, numOfSubject, observer, numOfObserver);
  }
  OStatus DoStart(const OSystemEvent&) override {
    ENABLE_ALL_SUBJECT;
    ASSERT_READY_TO_ALL_OBSERVER;
    glue_.start();
    return oSUCCESS;
  }
  OStatus DoStop(const OSystemEvent&) override {
    glue_.stop();
    DISABLE_ALL_SUBJECT;
    DEASSERT_READY_TO_ALL_OBSERVER;
    return oSUCCESS;
  }
  OStatus DoDestroy(const OSystemEvent&) override {
    glue_.destroy();
    DELETE_ALL_SUBJECT_AND_OBSERVER;
    return oSUCCESS;
  }
  void NotifyImage(const ONotifyEvent& e) { glue_.bridge.notify(e.ObsIndex(), e); }
  void NotifySensor(const ONotifyEvent& e) { glue_.bridge.notify(e.ObsIndex(), e); }

 private:
  hakobu::openr::ObjectGlue<hakobu::vision::VisionObject> glue_;
};
