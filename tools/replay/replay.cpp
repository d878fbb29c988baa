#include "tools/replay/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "firmware/log/reader.h"
#include "hal/config/errors.h"
#include "hal/host/runtime.h"
#include "hal/host/sim_loop.h"
#include "tools/imageio/imageio.h"
#include "tools/sim/locomotion_standin.h"
#include "tools/sim/simulation.h"

namespace hakobu::replay {
namespace {

constexpr double kPi = 3.14159265358979323846;

class ReplayComm : public hal::Object {
 public:
  ReplayComm() : hal::Object("OVirtualRobotComm") {}
  bool sendImage(const msg::CameraFrame& f) { return image_.send(f); }
  bool sendSensor(const msg::SensorFrame& f) { return sensor_.send(f); }

 private:
  void onEffector(const msg::EffectorCommand&) {}
  hal::Subject<msg::CameraFrame> image_{this, "FbkImageSensor"};
  hal::Subject<msg::SensorFrame> sensor_{this, "Sensor"};
  hal::Observer<msg::EffectorCommand> effector_{this, "Effector", &ReplayComm::onEffector, hal::Overflow::kReject, 4};
};

std::string specFromLog(const std::vector<std::uint8_t>& bytes) {
  log::LogReader r(bytes.data(), bytes.size());
  log::Record rec;
  log::LogError le;
  const std::string key = sim::kTargetSpecText;
  while (true) {
    auto n = r.next(&rec, &le);
    if (n == log::LogReader::Next::kEnd) break;
    if (n == log::LogReader::Next::kError) continue;
    if (rec.type != log::kTextRecordId) continue;
    std::string text(reinterpret_cast<const char*>(rec.payload), rec.size);
    if (text.rfind(key, 0) == 0) return text.substr(key.size());
  }
  return "";
}

}  // namespace

struct Replayer::Impl {
  std::unique_ptr<sim::Stack> stack;
  host::Runtime runtime;
  std::unique_ptr<host::SimLoop> loop;
  ReplayComm comm;
  sim::LocomotionStandIn loco;   // republishes the logged odometry
  sim::ScriptedConsole console;
  vision::ColorTable names;
};

Replayer::Replayer(const std::vector<std::uint8_t>& bytes, const ReplayOptions& o) : impl_(new Impl), bytes_(bytes) {
  sim::StackOptions so;
  so.tm_path = o.tm_path;
  so.col_path = o.col_path;
  so.target_spec_path = o.target_spec_path;
  if (so.target_spec_path.empty()) so.target_spec_json = specFromLog(bytes);
  impl_->stack.reset(new sim::Stack(so));
  vision::LoadError le;
  impl_->names.load((o.tm_path.empty() ? sim::defaultTmPath() : o.tm_path).c_str(),
                    (o.col_path.empty() ? sim::defaultColPath() : o.col_path).c_str(), le);
  impl_->stack->cognition.setPilot(nullptr);   // replay models; it does not drive
  if (!o.plan_views) impl_->stack->cognition.setPlanning(false);
  host::Runtime& rt = impl_->runtime;
  rt.add(impl_->comm);
  rt.add(impl_->stack->vision);
  rt.add(impl_->stack->cognition);
  rt.add(impl_->loco);
  rt.add(impl_->console);
  host::WireOptions wo;
  wo.skip_absent_objects = true;
  config::Errors errors;
  const std::string cfg = std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG";
  if (!rt.wireFile(cfg.c_str(), wo, &errors)) {
    char buf[300];
    throw std::runtime_error(errors.count() ? errors.format(0, buf, sizeof buf) : cfg + ": cannot wire");
  }
  impl_->loop.reset(new host::SimLoop(rt));
}

Replayer::~Replayer() { delete impl_; }

const sim::Stack& Replayer::stack() const { return *impl_->stack; }

const char* Replayer::colourName(int i) const {
  return i >= 0 && i < impl_->names.numClasses() ? impl_->names.colorClass(i).name : "?";
}

std::uint32_t Replayer::run(const std::function<void(const FrameResult&)>& fn) {
  host::Runtime& rt = impl_->runtime;
  host::SimLoop& loop = *impl_->loop;
  rt.init(loop.clock());
  rt.start();
  log::LogReader r(bytes_.data(), bytes_.size());
  log::Record rec;
  log::LogError le;
  std::unique_ptr<msg::CameraFrame> frame(new msg::CameraFrame());
  std::unique_ptr<FrameResult> res(new FrameResult());
  std::memset(res.get(), 0, sizeof(FrameResult));
  std::uint32_t n = 0;
  std::uint64_t now = 0;
  while (true) {
    auto k = r.next(&rec, &le);
    if (k == log::LogReader::Next::kEnd) break;
    if (k == log::LogReader::Next::kError) {
      ++log_errors_;
      continue;
    }
    now = std::max(now, rec.timestamp_us);
    msg::SensorFrame s;
    msg::Odometry o;
    msg::GroundTruth g;
    if (log::decode(rec, &s)) {
      loop.runUntil(now);
      impl_->comm.sendSensor(s);
      loop.drain();
    } else if (log::decode(rec, &o)) {
      // The pose only: what an image sequence can carry too.
      msg::Odometry p{};
      p.timestamp_us = o.timestamp_us;
      p.x_mm = o.x_mm;
      p.y_mm = o.y_mm;
      p.theta_rad = o.theta_rad;
      loop.runUntil(now);
      impl_->loco.sendOdometry(p);
      loop.drain();
      res->odometry = p;
    } else if (log::decode(rec, &g)) {
      res->truth = g;
      res->has_truth = true;
    } else if (log::decode(rec, frame.get())) {
      loop.runUntil(now);
      std::uint32_t before = impl_->console.lineSets();
      impl_->comm.sendImage(*frame);
      loop.drain();
      res->index = n++;
      res->t_us = frame->timestamp_us;
      res->frame = frame.get();
      res->lines = impl_->stack->vision.lastLineSet();
      if (impl_->console.lineSets() == before) res->lines.num_segments = 0;
      res->has_target = impl_->console.haveTarget() && impl_->console.lastTarget().present;
      if (res->has_target) res->target = impl_->console.lastTarget();
      fn(*res);
    }
  }
  rt.stop();
  rt.destroy();
  return n;
}

BodyTarget toBody(const msg::TargetModel& t, double x, double y, double th) {
  BodyTarget b{};
  double c = std::cos(th), s = std::sin(th);
  auto tr = [&](double wx, double wy, double* out) {
    double dx = wx - x, dy = wy - y;
    out[0] = c * dx + s * dy;
    out[1] = -s * dx + c * dy;
  };
  double p[2];
  tr(t.x_mm, t.y_mm, p);
  b.x_mm = p[0];
  b.y_mm = p[1];
  b.orientation_rad = std::remainder(t.orientation_rad - th, 2 * kPi);
  for (int i = 0; i < msg::TargetModel::kNumPoints; ++i) tr(t.points[i].x_mm, t.points[i].y_mm, b.points[i]);
  return b;
}

std::string frameJson(const FrameResult& r, const Replayer& rp) {
  static const char* kPointNames[msg::TargetModel::kNumPoints] = {"front_left", "front_right", "back_left",
                                                                  "back_right", "front_intersection",
                                                                  "back_intersection"};
  char buf[512];
  std::string out;
  std::snprintf(buf, sizeof buf, "{\"frame\":%u,\"t_ms\":%.3f,\"lines\":[", r.index, r.t_us / 1000.0);
  out += buf;
  for (std::uint32_t i = 0; i < r.lines.num_segments && i < msg::LineSet::kMaxSegments; ++i) {
    const msg::LineSegment& l = r.lines.segments[i];
    std::snprintf(buf, sizeof buf,
                  "%s{\"color\":\"%s\",\"x1\":%.2f,\"y1\":%.2f,\"x2\":%.2f,\"y2\":%.2f,\"valid1\":%s,\"valid2\":%s,"
                  "\"width_px\":%.2f}",
                  i ? "," : "", rp.colourName(l.color), l.x1_q8 / 256.0, l.y1_q8 / 256.0, l.x2_q8 / 256.0,
                  l.y2_q8 / 256.0, (l.flags & msg::LineSegment::kValid1) ? "true" : "false",
                  (l.flags & msg::LineSegment::kValid2) ? "true" : "false", l.width_q8 / 256.0);
    out += buf;
  }
  out += "],\"target\":";
  if (!r.has_target) {
    out += "null}";
    return out;
  }
  const msg::TargetModel& t = r.target;
  BodyTarget b = toBody(t, r.odometry.x_mm, r.odometry.y_mm, r.odometry.theta_rad);
  std::snprintf(buf, sizeof buf,
                "{\"x_mm\":%.1f,\"y_mm\":%.1f,\"orientation_rad\":%.4f,\"length_mm\":%.1f,\"width_mm\":%.1f,"
                "\"height_mm\":%.1f,\"resolved\":%s,\"points\":{",
                b.x_mm, b.y_mm, b.orientation_rad, static_cast<double>(t.length_mm), static_cast<double>(t.width_mm),
                static_cast<double>(t.height_mm), t.resolved ? "true" : "false");
  out += buf;
  for (int i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    std::snprintf(buf, sizeof buf, "%s\"%s\":{\"x_mm\":%.1f,\"y_mm\":%.1f,\"valid\":%s}", i ? "," : "", kPointNames[i],
                  b.points[i][0], b.points[i][1], t.points[i].valid ? "true" : "false");
    out += buf;
  }
  // View planning: the point looked at and the head sent there, or why it
  // stopped, and each point it gave up on with the reason.
  std::snprintf(buf, sizeof buf, "},\"view\":{\"status\":\"%s\",\"looks\":%u",
                msg::viewStatusText(t.view_status), static_cast<unsigned>(t.looks));
  out += buf;
  if (t.view_status == 1 && t.view_point < msg::TargetModel::kNumPoints) {
    double look[2];
    const double c = std::cos(r.odometry.theta_rad), sn = std::sin(r.odometry.theta_rad);
    const double dx = t.look_x_mm - r.odometry.x_mm, dy = t.look_y_mm - r.odometry.y_mm;
    look[0] = c * dx + sn * dy;   // body frame, as the points above
    look[1] = -sn * dx + c * dy;
    std::snprintf(buf, sizeof buf,
                  ",\"point\":\"%s\",\"look_x_mm\":%.1f,\"look_y_mm\":%.1f,\"head_rad\":[%.4f,%.4f,%.4f]",
                  kPointNames[t.view_point], look[0], look[1], static_cast<double>(t.head_tilt_rad),
                  static_cast<double>(t.head_pan_rad), static_cast<double>(t.head_nod_rad));
    out += buf;
  }
  out += ",\"unseeable\":{";
  bool first = true;
  for (int i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    if (!(t.unseeable >> i & 1u)) continue;
    std::snprintf(buf, sizeof buf, "%s\"%s\":\"%s\"", first ? "" : ",", kPointNames[i], msg::viewWhyText(t.why[i]));
    out += buf;
    first = false;
  }
  out += "}";
  if (t.side_aspect_x10) {
    std::snprintf(buf, sizeof buf, ",\"side_aspect\":%.1f", t.side_aspect_x10 / 10.0);
    out += buf;
  }
  out += "}}}";
  return out;
}

void TruthStats::add(const FrameResult& r) {
  ++frames;
  if (!r.has_truth) return;
  if (r.truth.flags & msg::GroundTruth::kBoxVisible) ++box_visible;
  if (!r.has_target) return;
  ++with_target;
  const msg::GroundTruth& g = r.truth;
  // Both in the body frame: the model through odometry, the truth through the true pose.
  BodyTarget m = toBody(r.target, r.odometry.x_mm, r.odometry.y_mm, r.odometry.theta_rad);
  double c = std::cos(g.robot_theta_rad), s = std::sin(g.robot_theta_rad);
  double dx = g.box_x_mm - g.robot_x_mm, dy = g.box_y_mm - g.robot_y_mm;
  double tx = c * dx + s * dy, ty = -s * dx + c * dy;
  double tth = g.box_theta_rad - g.robot_theta_rad;
  pos_mm.push_back(std::hypot(m.x_mm - tx, m.y_mm - ty));
  double da = std::remainder(m.orientation_rad - tth, 2 * kPi);
  if (!r.target.resolved) da = std::remainder(da, kPi);   // ambiguous by 180 deg: compare modulo
  angle_deg.push_back(std::abs(da) * 180 / kPi);
  // TargetModel length runs along the box's own y; GroundTruth width is across the heading.
  length_mm.push_back(std::abs(r.target.length_mm - g.box_width_mm));
  width_mm.push_back(std::abs(r.target.width_mm - g.box_length_mm));
}

std::string TruthStats::report() const {
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf, "frames %u, box in view (truth) %u, with a model %u\n", frames, box_visible,
                with_target);
  o << buf;
  if (pos_mm.empty()) {
    o << "no model to compare (no frames with both a model and ground truth)\n";
    return o.str();
  }
  auto line = [&](const char* what, std::vector<double> v, const char* unit) {
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x;
    mean /= v.size();
    auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))]; };
    std::snprintf(buf, sizeof buf, "%-22s median %8.1f  p95 %8.1f  mean %8.1f  max %8.1f %s\n", what, q(0.5), q(0.95),
                  mean, v.back(), unit);
    o << buf;
  };
  o << "model error against the truth (body frame):\n";
  line("centre position", pos_mm, "mm");
  line("orientation", angle_deg, "deg");
  line("length", length_mm, "mm");
  line("width", width_mm, "mm");
  return o.str();
}

bool writeAnnotatedFrame(const FrameResult& r, const Replayer&, const std::string& path, std::string* err) {
  imageio::YuvImage im;
  imageio::fromBands(r.frame->data, im);
  imageio::RgbImage rgb = imageio::toRgb(im);
  for (std::uint32_t i = 0; i < r.lines.num_segments && i < msg::LineSet::kMaxSegments; ++i) {
    const msg::LineSegment& l = r.lines.segments[i];
    double x1 = l.x1_q8 / 256.0, y1 = l.y1_q8 / 256.0, x2 = l.x2_q8 / 256.0, y2 = l.y2_q8 / 256.0;
    int steps = static_cast<int>(std::hypot(x2 - x1, y2 - y1) * 2) + 1;
    for (int k = 0; k <= steps; ++k) {
      double t = static_cast<double>(k) / steps;
      int x = static_cast<int>(x1 + t * (x2 - x1)), y = static_cast<int>(y1 + t * (y2 - y1));
      if (x < 0 || y < 0 || x >= rgb.width || y >= rgb.height) continue;
      std::uint8_t* p = rgb.at(x, y);
      p[0] = 255;
      p[1] = 255;
      p[2] = 255;
    }
    for (int e = 0; e < 2; ++e) {   // ends: green when valid, red when not
      bool valid = l.flags & (e == 0 ? msg::LineSegment::kValid1 : msg::LineSegment::kValid2);
      int cx = static_cast<int>(e == 0 ? x1 : x2), cy = static_cast<int>(e == 0 ? y1 : y2);
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= rgb.width || y >= rgb.height) continue;
          std::uint8_t* p = rgb.at(x, y);
          p[0] = valid ? 0 : 255;
          p[1] = valid ? 255 : 0;
          p[2] = 0;
        }
    }
  }
  return imageio::writeRgbPng(path, rgb, *err);
}

}  // namespace hakobu::replay
