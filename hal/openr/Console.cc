// The Console OPEN-R object: ObjectName Console, services as in
// firmware/console/stub.cfg, plus the Extra entries of Console.extra for
// the ANT TCP continuations.  stubgen2 generates def.h and entry.h.
#include <OPENR/OObject.h>
#include <OPENR/OObserver.h>
#include <OPENR/OSubject.h>
#include <OPENR/core_macro.h>

#include "def.h"
#include "entry.h"
#include "firmware/console/ConsoleObject.h"
#include "hal/openr/ant_console.h"
#include "hal/openr/object_glue.h"

class Console : public OObject {
 public:
  OSubject* subject[numOfSubject];
  OObserver* observer[numOfObserver];

  OStatus DoInit(const OSystemEvent&) override {
    NEW_ALL_SUBJECT_AND_OBSERVER;
    REGISTER_ALL_ENTRY;
    SET_ALL_READY_AND_NOTIFY_ENTRY;
    glue_.object.recorder().setDefaultPath("/MS/OPEN-R/MW/DATA/CONSOLE.LOG");   // `log start` on the stick
    return glue_.init(subject, numOfSubject, observer, numOfObserver);
  }
  OStatus DoStart(const OSystemEvent&) override {
    ENABLE_ALL_SUBJECT;
    ASSERT_READY_TO_ALL_OBSERVER;
    glue_.start();
    const hakobu::openr::AntConsole::Entries entries{Extra_Entry[entryListenCont], Extra_Entry[entrySendCont],
                                                     Extra_Entry[entryReceiveCont], Extra_Entry[entryCloseCont]};
    return tcp_.start(myOID_, entries) ? oSUCCESS : oFAIL;
  }
  OStatus DoStop(const OSystemEvent&) override {
    tcp_.stop();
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

  void ReadyRequest(const OReadyEvent& e) { glue_.bridge.ready(e.SbjIndex(), e); }
  void NotifyLines(const ONotifyEvent& e) { glue_.bridge.notify(e.ObsIndex(), e); }
  void NotifyTarget(const ONotifyEvent& e) { glue_.bridge.notify(e.ObsIndex(), e); }
  void NotifyEvent(const ONotifyEvent& e) { glue_.bridge.notify(e.ObsIndex(), e); }

  void ListenCont(ANTENVMSG msg) { tcp_.listenCont(msg); }
  void SendCont(ANTENVMSG msg) { tcp_.sendCont(msg); }
  void ReceiveCont(ANTENVMSG msg) { tcp_.receiveCont(msg); }
  void CloseCont(ANTENVMSG msg) { tcp_.closeCont(msg); }

 private:
  hakobu::openr::ObjectGlue<hakobu::console::ConsoleObject> glue_;
  hakobu::openr::AntConsole tcp_{glue_.object.sessions()};
};
