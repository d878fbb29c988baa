// `hakobu ms check`: is this Memory Stick tree one the ERS-7 will run?
//
// Checked: every file and folder name is 8.3 upper case; OBJECT.CFG names
// files that exist; every CONNECT.CFG pair joins a subject and an observer
// that the objects' stub.cfgs declare, with the same data name; the WLAN
// settings are valid; the whole fits the stick; no flash was left half done;
// hakobu's configuration in OPEN-R/MW/DATA (COLOR.TM, COLOR.COL, TARGET.CFG,
// LANDMARK.CFG, WALKCAL.TXT) loads as the objects load it at start-up (firmware/setup).
// A tree built without the OPEN-R SDK has no .BIN or system files: those
// are warnings (they fail nothing on their own).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/ms/diag.h"

namespace hakobu::ms {

constexpr std::uint64_t kStickBytes = 32ull << 20;   // a Sony AIBO programming stick
constexpr std::uint32_t kClusterBytes = 16384;       // its FAT12 cluster

struct CheckOptions {
  std::vector<std::string> stub_files;     // stub.cfg of every object CONNECT.CFG may name
  std::uint64_t capacity_bytes = kStickBytes;
  std::uint32_t cluster_bytes = kClusterBytes;
};

// The stub.cfgs of this source tree: firmware/*/stub.cfg and the
// OVirtualRobotComm description in hal/openr.
std::vector<std::string> defaultStubFiles(const std::string& source_dir);

// Bytes a FAT12 volume of `capacity` with `cluster` clusters can hold
// (the layout `hakobu ms image` writes: 1 boot sector, 2 FATs, 512 root entries).
std::uint64_t usableBytes(std::uint64_t capacity, std::uint32_t cluster);

// Checks the tree at `root`.  Messages name files relative to the tree.
Diags checkTree(const std::string& root, const CheckOptions& options);

}  // namespace hakobu::ms
