// Checks an object's ports against its stub.cfg, so the C++ declaration and
// the file the OPEN-R stub generator reads cannot drift apart.  Each
// object's tests call it with the object's own stub.cfg.
//
//   config::StubCfg stub;  config::Errors errors;
//   config::loadStubCfg(HAKOBU_SOURCE_DIR "/firmware/vision/stub.cfg", &stub, &errors);
//   EXPECT_TRUE(host::checkStub(vision, stub, &errors));
//
// Checked: ObjectName is the object's name; every Service is a port of the
// object with that direction and data name; every port is listed; subjects,
// and observers, come in the same order as declared (OPEN-R numbers them in
// stub order).  Errors are FILE:LINE: message.
#pragma once

#include "hal/config/errors.h"
#include "hal/config/stub_cfg.h"
#include "hal/object.h"

namespace hakobu::host {

bool checkStub(const hal::Object& object, const config::StubCfg& stub, config::Errors* errors);

}  // namespace hakobu::host
