// `log start|stop` of the console: records what the Console object sees
// (LineSet, TargetModel, PilotEvent) and the PilotRequests it sends into a
// hakobu log (firmware/log) on the host file system or the Memory Stick.
// The file is opened by `log start` and closed by `log stop`; nothing is
// allocated per message.
#pragma once

#include <cstdint>
#include <cstdio>

#include "firmware/console/console.h"
#include "firmware/log/writer.h"

namespace hakobu::console {

class Recorder : public LogControl {
 public:
  static constexpr std::size_t kMaxPath = 128;
  explicit Recorder(const char* default_path = "hakobu-console.hlog") { setDefaultPath(default_path); }
  ~Recorder() override { closeFile(); }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void setDefaultPath(const char* path);
  // Inline on purpose (no key function): see Console's Sessions functions.
  bool start(const char* path, char* error, std::size_t cap) override { return open(path, error, cap); }
  bool stop(char* error, std::size_t cap) override { return finish(error, cap); }
  bool active() const override { return file_ != nullptr; }
  const char* path() const override { return path_; }

  // One message, if recording; false when not recording or the write failed.
  template <class T>
  bool record(std::uint64_t timestamp_us, const T& m) {
    if (!file_ || !writer_ok_) return false;
    const bool ok = writer().write(timestamp_us, m);
    if (!ok) ++failed_;
    return ok;
  }
  std::uint64_t records() const { return file_ ? writer().records() : 0; }
  std::uint32_t failedWrites() const { return failed_; }

 private:
  struct FileRef : log::Sink {
    std::FILE** file;
    explicit FileRef(std::FILE** f) : file(f) {}
    bool write(const void* data, std::size_t size) override {
      return *file && std::fwrite(data, 1, size, *file) == size;
    }
  };
  log::LogWriter& writer() const { return *reinterpret_cast<log::LogWriter*>(const_cast<unsigned char*>(storage_)); }
  void closeFile();
  bool open(const char* path, char* error, std::size_t cap);
  bool finish(char* error, std::size_t cap);

  char default_path_[kMaxPath] = {};
  char path_[kMaxPath] = {};
  std::FILE* file_ = nullptr;
  FileRef sink_{&file_};
  // A fresh LogWriter per recording, built in place (no heap).
  alignas(log::LogWriter) unsigned char storage_[sizeof(log::LogWriter)] = {};
  bool writer_ok_ = false;
  std::uint32_t failed_ = 0;
};

}  // namespace hakobu::console
