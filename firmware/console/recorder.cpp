#include "firmware/console/recorder.h"

#include <cerrno>
#include <cstring>
#include <new>

namespace hakobu::console {

void Recorder::setDefaultPath(const char* path) {
  std::snprintf(default_path_, sizeof default_path_, "%s", path ? path : "");
}

bool Recorder::open(const char* path, char* error, std::size_t cap) {
  const char* p = path ? path : default_path_;
  if (file_) {
    std::snprintf(error, cap, "already recording to %s", path_);
    return false;
  }
  if (p[0] == '\0' || std::strlen(p) >= kMaxPath) {
    std::snprintf(error, cap, "a file name of 1 to %u bytes is needed", static_cast<unsigned>(kMaxPath - 1));
    return false;
  }
  std::FILE* f = std::fopen(p, "wb");
  if (!f) {
    std::snprintf(error, cap, "cannot create %.96s: %s", p, std::strerror(errno));
    return false;
  }
  file_ = f;
  std::snprintf(path_, sizeof path_, "%s", p);
  new (storage_) log::LogWriter(sink_);
  writer_ok_ = writer().begin();
  if (!writer_ok_) {
    std::snprintf(error, cap, "cannot write to %.96s", p);
    closeFile();
    return false;
  }
  writer().writeText(0, "console: recording started");
  return true;
}

bool Recorder::finish(char* error, std::size_t cap) {
  if (!file_) {
    std::snprintf(error, cap, "not recording");
    return false;
  }
  writer().writeText(0, "console: recording stopped");
  const bool ok = writer().ok() && std::fflush(file_) == 0;
  closeFile();
  if (!ok) std::snprintf(error, cap, "writing %.96s failed; the log may be cut short", path_);
  return ok;
}

void Recorder::closeFile() {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  writer().~LogWriter();
  writer_ok_ = false;
}

}  // namespace hakobu::console
