// A port as OPEN-R configuration files name it: "Object.Port.Data.S" (a
// subject) or "Object.Port.Data.O" (an observer), as in CONNECT.CFG and the
// Service lines of stub.cfg.
#pragma once

#include <cstddef>

#include "hal/config/errors.h"
#include "hal/config/text.h"

namespace hakobu::config {

constexpr std::size_t kMaxName = 32;   // bytes of an object, port or data name, with the NUL

struct PortRef {
  enum Direction : char { kSubject = 'S', kObserver = 'O' };
  char object[kMaxName];   // e.g. "Vision"
  char port[kMaxName];     // e.g. "Image"
  char data[kMaxName];     // data name, e.g. "OFbkImageVectorData"
  Direction direction;
};

// Parses "Object.Port.Data.S|O".  Each part must be an identifier shorter
// than kMaxName; on failure adds one error (file:line: what is wrong with
// `what`, e.g. "subject") and returns false.
bool parsePortRef(text::Span token, const char* what, const char* file, std::uint32_t line,
                  PortRef* out, Errors* errors);

// "Object.Port.Data.S" into buf (always terminated); returns buf.
const char* formatPortRef(const PortRef& p, char* buf, std::size_t capacity);

bool samePort(const PortRef& a, const PortRef& b);   // same object, port, data and direction

}  // namespace hakobu::config
