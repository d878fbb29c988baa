#include "tools/replay/image_sequence.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>

#include "firmware/log/reader.h"
#include "firmware/log/writer.h"
#include "firmware/vision/VisionObject.h"
#include "tools/imageio/imageio.h"
#include "tools/sim/robot_geometry.h"

namespace hakobu::replay {
namespace {

class VectorSink : public log::Sink {
 public:
  explicit VectorSink(std::vector<std::uint8_t>* v) : v_(v) {}
  bool write(const void* d, std::size_t n) override {
    const auto* p = static_cast<const std::uint8_t*>(d);
    v_->insert(v_->end(), p, p + n);
    return true;
  }

 private:
  std::vector<std::uint8_t>* v_;
};

std::int32_t urad(double rad) { return static_cast<std::int32_t>(std::lround(rad * 1e6)); }

}  // namespace

bool readFile(const std::string& path, std::vector<std::uint8_t>* out, std::string* err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *err = path + ": cannot open";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), {});
  return true;
}

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool importImageDir(const std::string& dir, std::vector<std::uint8_t>* bytes, std::string* err) {
  const std::string index = dir + "/index.txt";
  std::ifstream in(index);
  if (!in) {
    *err = index + ": cannot open (an image-sequence directory needs index.txt)";
    return false;
  }
  bytes->clear();
  VectorSink sink(bytes);
  log::LogWriter w(sink);
  w.begin();
  w.writeText(0, ("hakobu log import " + dir).c_str());
  // Odometry first in time order with the frames: read it all.
  struct Odo { std::uint64_t t; msg::Odometry o; };
  std::vector<Odo> odo;
  {
    std::ifstream od(dir + "/odometry.txt");
    std::string line;
    int n = 0;
    while (std::getline(od, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      double t, x, y, th, stamp;
      if (!(ls >> t >> x >> y >> th)) {
        *err = dir + "/odometry.txt:" + std::to_string(n) + ": expected TIME_MS X_MM Y_MM THETA_RAD [STAMP_MS]";
        return false;
      }
      if (!(ls >> stamp)) stamp = t;
      msg::Odometry o{};
      o.timestamp_us = static_cast<std::uint64_t>(std::llround(stamp * 1000.0));
      o.x_mm = static_cast<float>(x);
      o.y_mm = static_cast<float>(y);
      o.theta_rad = static_cast<float>(th);
      odo.push_back({static_cast<std::uint64_t>(std::llround(t * 1000.0)), o});
    }
  }
  std::size_t next_odo = 0;
  std::unique_ptr<msg::CameraFrame> frame(new msg::CameraFrame());
  std::string line;
  int lineno = 0;
  std::uint32_t count = 0;
  std::uint64_t last_t = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    while (true) {
      std::size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    const std::string where = index + ":" + std::to_string(lineno);
    if (f.size() != 5 && f.size() != 17) {
      *err = where + ": expected FILE, TIME_MS, TILT, PAN, NOD and optionally 12 leg angles (tab-separated), got " +
             std::to_string(f.size()) + " fields";
      return false;
    }
    double v[16];
    for (std::size_t i = 1; i < f.size(); ++i) {
      char* end = nullptr;
      v[i - 1] = std::strtod(f[i].c_str(), &end);
      if (end == f[i].c_str() || *end != '\0' || !std::isfinite(v[i - 1])) {
        *err = where + ": field " + std::to_string(i + 1) + " ('" + f[i] + "') is not a number";
        return false;
      }
    }
    if (v[0] < 0) {
      *err = where + ": field 2: negative time";
      return false;
    }
    std::uint64_t t_us = static_cast<std::uint64_t>(std::llround(v[0] * 1000.0));
    if (count > 0 && t_us <= last_t + 24000) {
      *err = where + ": field 2: frames must be at least 24 ms apart and in time order";
      return false;
    }
    for (int j = 0; j < 3; ++j) {
      const ers7::JointInfo& ji = ers7::kJoints[j];
      if (v[1 + j] < ji.min_rad - 1e-6 || v[1 + j] > ji.max_rad + 1e-6) {
        *err = where + ": field " + std::to_string(3 + j) + ": " + ji.name + " outside its limits";
        return false;
      }
    }
    imageio::YuvImage im;
    std::string ierr;
    std::string path = f[0].empty() || f[0][0] == '/' ? f[0] : dir + "/" + f[0];
    if (!imageio::readYuvPng(path, im, ierr)) {
      *err = where + ": " + ierr;
      return false;
    }
    if (im.width != ers7::kImageWidth || im.height != ers7::kImageHeight) {
      *err = where + ": " + path + " is " + std::to_string(im.width) + "x" + std::to_string(im.height) + ", not 208x160";
      return false;
    }
    // Odometry up to this frame.
    while (next_odo < odo.size() && odo[next_odo].t <= t_us) {
      w.write(odo[next_odo].t, odo[next_odo].o);   // the record time orders it among the frames
      ++next_odo;
    }
    // The angles as four equal motion frames around the exposure.
    msg::SensorFrame s{};
    s.num_frames = ers7::kFramesPerSensorMessage;
    s.timestamp_us = t_us >= 12000 ? t_us - 12000 : 0;
    s.frame_number = count * 4;
    for (std::uint32_t k = 0; k < ers7::kFramesPerSensorMessage; ++k) {
      for (int j = 0; j < 3; ++j) s.joint_urad[k][j] = urad(v[1 + j]);
      for (int j = 0; j < 12; ++j)
        s.joint_urad[k][3 + j] = urad(f.size() == 17 ? v[4 + j] : sim::kDefaultStanceRad[j]);
    }
    s.accel_mm_s2[2] = -9810;
    w.write(s.timestamp_us, s);
    std::memset(frame.get(), 0, sizeof(msg::CameraFrame));
    if (!imageio::toBands(im, frame->data, ierr)) {
      *err = where + ": " + ierr;
      return false;
    }
    frame->frame_number = count;
    frame->timestamp_us = t_us;
    w.write(t_us, *frame);
    last_t = t_us;
    ++count;
  }
  if (count == 0) {
    *err = index + ": no frames";
    return false;
  }
  return w.ok();
}

int exportImageDir(const std::vector<std::uint8_t>& bytes, const std::string& log_name, const std::string& dir,
                   std::string* err) {
  ::mkdir(dir.c_str(), 0755);
  if (!isDirectory(dir)) {
    *err = dir + ": cannot create the directory";
    return -1;
  }
  std::FILE* index = std::fopen((dir + "/index.txt").c_str(), "w");
  std::FILE* odo = std::fopen((dir + "/odometry.txt").c_str(), "w");
  if (!index || !odo) {
    *err = dir + ": cannot write index.txt/odometry.txt";
    if (index) std::fclose(index);
    if (odo) std::fclose(odo);
    return -1;
  }
  std::fprintf(index, "# exported by hakobu log export from %s: FILE TIME_MS TILT PAN NOD and 12 leg angles (rad)\n",
               log_name.c_str());
  log::LogReader r(bytes.data(), bytes.size());
  log::Record rec;
  log::LogError le;
  std::unique_ptr<vision::JointHistory> hist(new vision::JointHistory());
  std::unique_ptr<msg::CameraFrame> frame(new msg::CameraFrame());
  int n = 0;
  std::uint64_t last_t = 0;
  bool first = true;
  while (true) {
    auto k = r.next(&rec, &le);
    if (k == log::LogReader::Next::kEnd) break;
    if (k == log::LogReader::Next::kError) continue;
    msg::SensorFrame s;
    msg::Odometry o;
    if (log::decode(rec, &s)) {
      for (std::uint32_t i = 0; i < s.num_frames && i < ers7::kFramesPerSensorMessage; ++i)
        hist->add(s.timestamp_us + i * ers7::kMotionFramePeriodUs, s.joint_urad[i]);
    } else if (log::decode(rec, &o)) {
      // When it was sent (the record's time) and the pose's own time stamp.
      std::fprintf(odo, "%.3f %.9g %.9g %.9g %.3f\n", rec.timestamp_us / 1000.0, static_cast<double>(o.x_mm),
                   static_cast<double>(o.y_mm), static_cast<double>(o.theta_rad), o.timestamp_us / 1000.0);
    } else if (log::decode(rec, frame.get())) {
      // Importers need frames in time order and 24 ms apart (one sensor frame each).
      if (!first && frame->timestamp_us <= last_t + 24000) continue;
      std::int32_t j[ers7::kNumJoints] = {};
      hist->at(frame->timestamp_us, j);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", n);
      imageio::YuvImage im;
      imageio::fromBands(frame->data, im);
      std::string ierr;
      if (!imageio::writeYuvPng(dir + "/" + name, im, ierr)) {
        *err = ierr;
        std::fclose(index);
        std::fclose(odo);
        return -1;
      }
      std::fprintf(index, "%s\t%.3f", name, frame->timestamp_us / 1000.0);
      for (int q = 0; q < ers7::kNumJoints; ++q) std::fprintf(index, "\t%.6f", j[q] * 1e-6);
      std::fprintf(index, "\n");
      last_t = frame->timestamp_us;
      first = false;
      ++n;
    }
  }
  std::fclose(index);
  std::fclose(odo);
  return n;
}

}  // namespace hakobu::replay
