// OPEN-R stub.cfg: an object's name and its ports (the stub generator's
// input, kept beside each object's source).
//
//   // comment
//   ObjectName : Vision
//   NumOfOSubject   : 1
//   NumOfOObserver  : 2
//   Service : "Vision.Lines.LineSet.S", null, ReadyLines()
//   Service : "Vision.Image.OFbkImageVectorData.O", null, NotifyImage()
//
// Each Service names one port "Object.Port.Data.S|O", then a connect
// function and a handler: the ready function of a subject or the notify
// function of an observer.  Each function is `null` or `Name()`; an
// observer needs a notify function.  Checked too: ObjectName, NumOfOSubject
// and NumOfOObserver appear once each; the counts match the Service lines;
// each Service belongs to ObjectName; no port is listed twice.  Errors are
// FILE:LINE: message (line 0 for something missing from the whole file).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/config/errors.h"
#include "hal/config/port_ref.h"

namespace hakobu::config {

struct Service {
  PortRef port;
  char connect_fn[kMaxName];   // "" for null
  char handler_fn[kMaxName];   // ready (subject) or notify (observer) function; "" for null
  std::uint32_t line;
};

struct StubCfg {
  static constexpr std::size_t kMaxServices = 32;
  char file[kMaxFileName];
  char object_name[kMaxName];
  std::uint32_t num_subjects = 0;    // as declared by NumOfOSubject
  std::uint32_t num_observers = 0;   // as declared by NumOfOObserver
  Service services[kMaxServices];
  std::size_t count = 0;

  // The service for port `port` of this direction, or nullptr.
  const Service* find(const char* port, PortRef::Direction d) const;
};

// As parseConnectCfg: any bytes are safe; true when no error was found.
bool parseStubCfg(const char* text, std::size_t size, const char* file, StubCfg* out,
                  Errors* errors);
bool loadStubCfg(const char* path, StubCfg* out, Errors* errors);

}  // namespace hakobu::config
