// OPEN-R CONNECT.CFG: which subject feeds which observer.
//
//   # comment (also after the entries)
//   Vision.Lines.LineSet.S  Cognition.Lines.LineSet.O
//
// One connection per line: a subject (".S") then an observer (".O"),
// separated by blanks.  The two must carry the same data name.  Blank lines
// and '#' comments are ignored; a duplicated connection is an error.
//
// Parsing goes on after a bad line; every problem is added to `errors` as
// FILE:LINE: message.  The result holds the good lines only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/config/errors.h"
#include "hal/config/port_ref.h"

namespace hakobu::config {

struct Connection {
  PortRef subject;
  PortRef observer;
  std::uint32_t line;   // where it was declared (1-based)
};

struct ConnectCfg {
  static constexpr std::size_t kMaxConnections = 64;
  char file[kMaxFileName];             // the name given to the parser
  Connection connections[kMaxConnections];
  std::size_t count = 0;
};

// Parses `size` bytes of `text` (need not be terminated; any bytes are
// safe).  `file` names it in errors.  True when no error was found.
bool parseConnectCfg(const char* text, std::size_t size, const char* file, ConnectCfg* out,
                     Errors* errors);
// Reads and parses the file at `path` (errors name `path`).
bool loadConnectCfg(const char* path, ConnectCfg* out, Errors* errors);

}  // namespace hakobu::config
