// `hakobu ms flash`: writes a Memory Stick tree onto a stick so that a cut
// (power, a yanked stick, a crash) leaves it as it was or as it should be.
//
// Units: OPEN-R/MW as a whole; OPEN-R/SYSTEM as a whole when asked to
// replace the system (or the stick has none); otherwise only the network
// settings in OPEN-R/SYSTEM/CONF; and any other file of the tree, each on
// its own.  For a unit U (folder or file):
//   1. copy:   write everything to U.TMP (a file's temp keeps its folder:
//              CONF/WLANDFLT.TMP), read it back, compare CRC-32s.  Every
//              unit is copied before any is committed.
//   2. commit: rename U.TMP -> U.NEW (now known complete), remove the old
//              U.OLD, rename U -> U.OLD (the backup), rename U.NEW -> U.
// Cut during 1: the stick is as it was (a stale U.TMP is ignored by the
// robot and removed next time).  Cut during 2: either U is still the old
// one, or U is gone and U.NEW holds the verified new one; `recover` (run by
// every flash first, and by --recover) finishes the rename.  Only that one
// directory-entry window cannot be closed on FAT.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tools/ms/stick.h"

namespace hakobu::ms {

struct FlashOptions {
  bool replace_system = false;   // also replace OPEN-R/SYSTEM (else keep the stick's)
  bool force = false;            // write a target with no OPEN-R folder
  // Called after every step that changes the stick (tests simulate a cut by
  // throwing or exiting here); step counts from 1.
  std::function<void(unsigned step, const std::string& what)> on_step;
  std::function<void(const std::string& line)> log;   // progress for a person
};

struct FlashResult {
  bool ok = false;
  std::string error;         // one line when !ok
  unsigned files = 0;        // files written and verified
  std::uint64_t bytes = 0;   // their size
  unsigned steps = 0;        // changes made to the stick
};

std::uint32_t crc32(const std::string& bytes);
bool fileCrc32(const std::string& path, std::uint32_t* crc, std::uint64_t* size);

// Finishes or cleans up an interrupted flash.  `done` lists what was fixed.
bool recoverStick(Stick& stick, const std::vector<std::string>& file_units,
                  std::vector<std::string>* done, std::string* error);

FlashResult flashTree(const std::string& source_dir, Stick& stick, const FlashOptions& options);

}  // namespace hakobu::ms
