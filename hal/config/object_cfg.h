// OPEN-R OBJECT.CFG: the object binaries the system loads, one per line.
//
//   /MS/OPEN-R/MW/OBJS/VISION.BIN
//
// Each entry is an absolute path on the Memory Stick: it starts with "/MS/",
// every component is a FAT 8.3 upper-case name (1..8 characters of A-Z 0-9
// _ -), and the file is NAME.BIN.  Blank lines and '#' comments are
// ignored; a repeated entry is an error.  Errors are FILE:LINE: message;
// parsing goes on after a bad line.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/config/errors.h"

namespace hakobu::config {

struct ObjectEntry {
  static constexpr std::size_t kMaxPath = 128;
  char path[kMaxPath];      // "/MS/OPEN-R/MW/OBJS/VISION.BIN"
  char base[9];             // "VISION": the file name without ".BIN"
  std::uint32_t line;
};

struct ObjectCfg {
  static constexpr std::size_t kMaxObjects = 32;
  char file[kMaxFileName];
  ObjectEntry objects[kMaxObjects];
  std::size_t count = 0;
};

// As parseConnectCfg: any bytes are safe; true when no error was found.
bool parseObjectCfg(const char* text, std::size_t size, const char* file, ObjectCfg* out,
                    Errors* errors);
bool loadObjectCfg(const char* path, ObjectCfg* out, Errors* errors);

}  // namespace hakobu::config
