// A Memory Stick as the flasher sees it: a mounted folder, or a FAT image
// file handled with mtools (no mount, no root).  Paths are relative to the
// stick's root, '/'-separated: "OPEN-R/MW/CONF/OBJECT.CFG".
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hakobu::ms {

class Stick {
 public:
  virtual ~Stick() = default;
  virtual std::string describe() const = 0;          // for messages
  virtual bool exists(const std::string& path) = 0;
  virtual bool isDir(const std::string& path) = 0;
  virtual bool mkdir(const std::string& path) = 0;   // parent must exist
  // Copies a local file onto the stick (replacing) and forces it out.
  virtual bool put(const std::string& local, const std::string& path) = 0;
  virtual bool get(const std::string& path, const std::string& local) = 0;
  // Renames within one folder; `to` must not exist.
  virtual bool rename(const std::string& from, const std::string& to) = 0;
  virtual bool removeTree(const std::string& path) = 0;   // true when it is gone
  virtual std::uint64_t freeBytes() = 0;
  virtual std::uint32_t clusterBytes() = 0;
  virtual std::uint64_t capacityBytes() = 0;
  virtual std::uint64_t treeBytes(const std::string& path) = 0;   // in whole clusters
  // Copies the whole stick into an empty local folder (to check an image).
  virtual bool extract(const std::string& local_dir) = 0;
  const std::string& error() const { return error_; }

 protected:
  std::string error_;
};

// A folder (a mounted stick) or an image file; nullptr with a reason otherwise.
std::unique_ptr<Stick> openStick(const std::string& target, std::string* error);
bool isImageFile(const std::string& target);

// Runs a program (no shell), collecting its output; returns its exit status
// (-1 when it could not be started).
int runProgram(const std::vector<std::string>& argv, std::string* output);

}  // namespace hakobu::ms
