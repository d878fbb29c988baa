#include "tools/sim/simulation.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <sys/stat.h>
#include <thread>

#include "control/odometry.h"
#include "control/pose2d.h"
#include "firmware/log/records.h"
#include "firmware/log/writer.h"
#include "hal/config/errors.h"
#include "tools/sim/mjcf.h"
#include "tools/sim/robot_geometry.h"

namespace hakobu::sim {

// The runtime with every message a subject sends copied to the log.
class Simulation::RecordingRuntime : public host::Runtime {
 public:
  explicit RecordingRuntime(Simulation& s) : sim_(s) {}
  bool publish(hal::Port& from, const void* data, std::size_t size) override {
    // The robot comm's own output is logged where it is made (whether or
    // not anyone observes it).
    if (sim_.writer_ && &from.owner() != &sim_.comm_) {
      std::uint16_t id = log::recordIdOf(from.type());
      if (id != 0) sim_.writer_->writeRecord(id, sim_.loop_->nowUs(), data, static_cast<std::uint32_t>(size));
    }
    return host::Runtime::publish(from, data, size);
  }

 private:
  Simulation& sim_;
};

namespace {
bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}
}  // namespace

Simulation::Simulation(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario), options_(options), rng_(options.seed * 0x9E3779B97F4A7C15ull + 12345) {
  WorldSpec spec = scenario.world;
  spec.legged = spec.legged || options.legged;
  RenderSize rs = renderSizeFor(options.supersample);
  spec.render_width = rs.width;
  spec.render_height = rs.height;
  world_.reset(new World(spec));
  if (options.render) camera_.reset(new Camera(*world_, scenario.camera, options.seed, options.supersample));
  std::string cal = options.walkcal_dir;
  // Legged mode: the legs move the body; the real robot's walk response is
  // not used (and the Locomotion object is not compensated by it).
  if (spec.legged) cal.clear();
  else if (cal.empty() && exists(std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal")) cal = std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal";
  walk_.reset(new WalkModel(cal.empty() ? defaultWalkFit() : fitWalkcal(cal), scenario.odometry_noise_scale,
                            options.seed));
  runtime_.reset(new RecordingRuntime(*this));
  loop_.reset(new host::SimLoop(*runtime_));
  frame_.reset(new msg::CameraFrame());
  std::memset(frame_.get(), 0, sizeof(msg::CameraFrame));
  pose_ = scenario.robot_start;
  joints_[ers7::kHeadTilt] = scenario.head_rad[0];
  joints_[ers7::kHeadPan] = scenario.head_rad[1];
  joints_[ers7::kHeadNod] = scenario.head_rad[2];
  for (int i = 0; i < 12; ++i) joints_[3 + i] = kDefaultStanceRad[i];
  world_->placeRobot(pose_, joints_);
  if (spec.legged) {
    legged_.reset(new LeggedBody(*world_));
    legged_->place(pose_, joints_);
    legged_->read(measured_);
    world_->track(legged_->egoPose(), legged_->heightMm(), legged_->pitchRad(), measured_);
  }
  runtime_->add(comm_);
  if (options.scripted_console) {
    console_.reset(new ScriptedConsole());
    runtime_->add(*console_);
  }
  if (!options.log_path.empty()) {
    log_file_ = std::fopen(options.log_path.c_str(), "wb");
    if (!log_file_) throw std::runtime_error(options.log_path + ": cannot write the log");
    sink_.reset(new log::FileSink(log_file_));
    writer_.reset(new log::LogWriter(*sink_));
    if (!writer_->begin()) throw std::runtime_error(options.log_path + ": cannot write the log header");
    writer_->writeText(0, ("hakobu sim: scenario " + scenario.name + " (" + scenario.source + "), seed " +
                           std::to_string(options.seed)).c_str());
    // Replay reads the box's spec from here when not given one.
    writer_->writeText(0, (std::string(kTargetSpecText) + scenario.target_spec_json).c_str());
  }
}

Simulation::~Simulation() {
  finish();
  // comm_ and console_ die before runtime_ (member order): unbind first.
  if (runtime_) runtime_->unbindAll();
}

host::Runtime& Simulation::runtime() { return *runtime_; }

void Simulation::add(hal::Object& object) {
  if (!runtime_->add(object)) throw std::runtime_error(std::string("two objects named ") + object.name());
}

void Simulation::wire(const std::string& path) {
  host::WireOptions wo;
  wo.skip_absent_objects = true;
  config::Errors errors;
  if (!runtime_->wireFile(path.c_str(), wo, &errors)) {
    std::string all;
    for (std::size_t i = 0; i < errors.count(); ++i) {
      char buf[300];
      all += std::string(errors.format(i, buf, sizeof buf)) + "\n";
    }
    throw std::runtime_error(all.empty() ? path + ": cannot wire" : all);
  }
}

void Simulation::start() {
  if (started_) return;
  started_ = true;
  runtime_->init(loop_->clock());
  runtime_->start();
  loop_->every(ers7::kMotionFramePeriodUs, [this](std::uint64_t t) { motionFrame(t); }, 0);
  loop_->every(ers7::kMotionFramePeriodUs * ers7::kFramesPerSensorMessage, [this](std::uint64_t t) { sensorFrame(t); },
               ers7::kMotionFramePeriodUs * ers7::kFramesPerSensorMessage);
  loop_->every(ers7::kCameraFramePeriodUs, [this](std::uint64_t t) { cameraFrame(t); }, ers7::kCameraFramePeriodUs);
  for (const Fault& f : scenario_.faults) {
    if (f.kind == Fault::kNudgeBox || f.kind == Fault::kOdometrySlip || f.kind == Fault::kOcclude) {
      Fault copy = f;
      loop_->at(static_cast<std::uint64_t>(f.at_s * 1e6), [this, copy](std::uint64_t) { applyFault(copy); });
    }
  }
}

bool Simulation::sendRequest(const msg::PilotRequest& r) {
  if (!console_) return false;
  last_request_id_ = r.request_id;
  request_sent_ = console_->send(r);
  return request_sent_;
}

bool Simulation::requestDone() const {
  if (!console_ || !request_sent_) return false;
  for (const auto& e : console_->events())
    if (e.request_id == last_request_id_) return true;
  return false;
}

double Simulation::timeS() const { return loop_->nowUs() * 1e-6; }

void Simulation::advance(double seconds) {
  if (!started_) start();
  std::uint64_t until = loop_->nowUs() + static_cast<std::uint64_t>(seconds * 1e6 + 0.5);
  if (!options_.realtime) {
    loop_->runUntil(until);
    return;
  }
  auto wall0 = std::chrono::steady_clock::now();
  std::uint64_t sim0 = loop_->nowUs();
  while (loop_->nowUs() < until) {
    std::uint64_t next = std::min(until, loop_->nowUs() + 8000);
    loop_->runUntil(next);
    auto due = wall0 + std::chrono::microseconds(loop_->nowUs() - sim0);
    std::this_thread::sleep_until(due);
  }
}

void Simulation::finish() {
  if (finished_) return;
  finished_ = true;
  if (started_) {
    runtime_->stop();
    runtime_->destroy();
  }
  writer_.reset();
  sink_.reset();
  if (log_file_) std::fclose(log_file_);
  log_file_ = nullptr;
}

double Simulation::uniform() {
  rng_ ^= rng_ << 13; rng_ ^= rng_ >> 7; rng_ ^= rng_ << 17;
  return static_cast<double>(rng_ >> 11) / 9007199254740992.0;
}

control::WalkVelocity Simulation::scripted(double t_s) const {
  control::WalkVelocity v;
  for (const DriveStep& d : scenario_.drive) {
    if (d.at_s > t_s) break;
    v.vx_mm_s = d.vx_mm_s;
    v.vy_mm_s = d.vy_mm_s;
    v.omega_rad_s = d.omega_rad_s;
  }
  return v;
}

void Simulation::motionFrame(std::uint64_t now_us) {
  auto w0 = std::chrono::steady_clock::now();
  double from[ers7::kNumJoints];
  std::memcpy(from, joints_, sizeof from);
  comm_.nextFrame(joints_);
  if (legged_) {
    leggedFrame(now_us);
  } else {
  control::WalkVelocity cmd = walk_source_ ? walk_source_() : scripted(now_us * 1e-6);
  const double dt = ers7::kMotionFramePeriodUs * 1e-6;
  control::WalkVelocity v = walk_->achieved(cmd, dt);
  const int steps = static_cast<int>(std::lround(dt / kPhysicsStepS));
  // The joints reach the frame's angles linearly over its physics steps
  // (a servo does not jump), so the contacts see their real velocities.
  double q[ers7::kNumJoints];
  for (int i = 0; i < steps; ++i) {
    control::Pose2D p{pose_.x_mm, pose_.y_mm, pose_.theta_rad};
    p = control::integrateVelocity(p, v, kPhysicsStepS);
    pose_ = {p.x, p.y, p.theta};
    const double a = static_cast<double>(i + 1) / steps;
    for (int j = 0; j < ers7::kNumJoints; ++j) q[j] = i + 1 == steps ? joints_[j] : from[j] + a * (joints_[j] - from[j]);
    world_->placeRobot(pose_, q);
    world_->step();
  }
  }
  const double* reached = legged_ ? measured_ : joints_;
  if (world_->robotBoxContacts() > 0) ++stats_.contact_frames;
  // Joint sample for the sensor frame (what the joints reached: the command).
  if (sample_count_ == 0) first_sample_us_ = now_us;
  if (sample_count_ < ers7::kFramesPerSensorMessage) {
    for (int j = 0; j < ers7::kNumJoints; ++j)
      samples_[sample_count_][j] = static_cast<std::int32_t>(std::lround(reached[j] * 1e6));
    ++sample_count_;
  }
  ++motion_frame_;
  ++stats_.motion_frames;
  stats_.physics_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
}

void Simulation::sensorFrame(std::uint64_t) {
  msg::SensorFrame f{};
  f.frame_number = motion_frame_ - sample_count_;
  f.num_frames = sample_count_;
  f.timestamp_us = first_sample_us_;
  std::memcpy(f.joint_urad, samples_, sizeof samples_);
  // Standing still: gravity along body -z, tilted by the pitch.
  double pitch = world_->bodyPitchRad();
  f.accel_mm_s2[0] = static_cast<std::int32_t>(std::lround(9810.0 * std::sin(pitch)));
  f.accel_mm_s2[1] = 0;
  f.accel_mm_s2[2] = static_cast<std::int32_t>(std::lround(-9810.0 * std::cos(pitch)));
  if (legged_) {   // the body's attitude as the physics has it
    const Eigen::Vector3d g = legged_->gravityInBody();
    for (int k = 0; k < 3; ++k) f.accel_mm_s2[k] = static_cast<std::int32_t>(std::lround(-g[k]));
  }
  sample_count_ = 0;
  ++stats_.sensor_frames;
  if (writer_) writer_->write(loop_->nowUs(), f);
  comm_.sendSensor(f);
}

void Simulation::cameraFrame(std::uint64_t now_us) {
  std::uint32_t n = camera_frame_++;
  msg::GroundTruth gt = truth();
  gt.timestamp_us = now_us;
  if (writer_) writer_->write(now_us, gt);
  if (!camera_) return;
  bool drop = false;
  for (const Fault& f : scenario_.faults)
    if (f.kind == Fault::kFrameDrops && now_us * 1e-6 >= f.at_s && now_us * 1e-6 < f.at_s + f.duration_s &&
        uniform() < f.rate)
      drop = true;
  if (drop) {
    ++stats_.camera_dropped;
    return;
  }
  auto w0 = std::chrono::steady_clock::now();
  camera_->capture(*frame_, n, now_us);
  stats_.render_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  ++stats_.camera_frames;
  if (writer_ && (options_.log_frames_every <= 1 || n % static_cast<std::uint32_t>(options_.log_frames_every) == 0))
    writer_->write(now_us, *frame_);
  comm_.sendCamera(*frame_);
}

void Simulation::applyFault(const Fault& f) {
  if (writer_) writer_->writeText(loop_->nowUs(), ("fault: " + std::to_string(static_cast<int>(f.kind))).c_str());
  switch (f.kind) {
    case Fault::kNudgeBox: {
      PlanePose b = world_->boxPose();
      b.x_mm += f.dx_mm;
      b.y_mm += f.dy_mm;
      b.theta_rad += f.dtheta_rad;
      world_->setBoxPose(b);
      break;
    }
    case Fault::kOdometrySlip: {
      if (legged_) {   // the free body is moved (the legs do not know)
        legged_->slide(f.dx_mm, f.dy_mm, f.dtheta_rad);
        break;
      }
      // The body slides without the legs knowing: only the true pose moves.
      double c = std::cos(pose_.theta_rad), s = std::sin(pose_.theta_rad);
      pose_.x_mm += c * f.dx_mm - s * f.dy_mm;
      pose_.y_mm += s * f.dx_mm + c * f.dy_mm;
      pose_.theta_rad += f.dtheta_rad;
      break;
    }
    case Fault::kOcclude: {
      // A person's leg steps between the camera and the box (real geometry:
      // lines are cut and their ends occluded), and away after duration_s.
      occluded_until_s_ = f.at_s + f.duration_s;
      const Eigen::Vector3d cam = world_->cameraInWorld().translation();
      const PlanePose box = world_->boxPose();
      double dx = box.x_mm - cam.x(), dy = box.y_mm - cam.y();
      const double d = std::hypot(dx, dy);
      if (d < 1.0) { dx = std::cos(pose_.theta_rad); dy = std::sin(pose_.theta_rad); }
      else { dx /= d; dy /= d; }
      // Nearer the box than the lens (it cuts the lines rather than hide the
      // view), at least 250 mm from the lens, 150 mm short of the box centre.
      const double at = std::max(250.0, std::min(0.6 * d, d - 150.0));
      world_->placeOccluder(cam.x() + at * dx, cam.y() + at * dy);
      loop_->at(static_cast<std::uint64_t>(occluded_until_s_ * 1e6), [this](std::uint64_t) { world_->parkOccluder(); });
      break;
    }
    case Fault::kFrameDrops:
      break;
  }
}

// Legged mode: the played joint frame is the servos' target; the legs move
// the free body through their contacts with the floor.
void Simulation::leggedFrame(std::uint64_t now_us) {
  legged_->command(joints_);
  const int steps = static_cast<int>(std::lround(ers7::kMotionFramePeriodUs * 1e-6 / kPhysicsStepS));
  for (int i = 0; i < steps; ++i) world_->step();
  legged_->read(measured_);
  pose_ = legged_->egoPose();
  world_->track(pose_, legged_->heightMm(), legged_->pitchRad(), measured_);
  std::string why;
  if (legged_->fallen(&why)) {
    ++stats_.fallen_frames;
    if (stats_.first_fall_s < 0) {
      stats_.first_fall_s = now_us * 1e-6;
      stats_.first_fall = why;
    }
  }
}

msg::GroundTruth Simulation::truth() const {
  msg::GroundTruth g{};
  g.timestamp_us = loop_->nowUs();
  g.robot_x_mm = static_cast<float>(pose_.x_mm);
  g.robot_y_mm = static_cast<float>(pose_.y_mm);
  g.robot_theta_rad = static_cast<float>(std::remainder(pose_.theta_rad, 2 * ers7::kPi));
  PlanePose b = world_->boxPose();
  g.box_x_mm = static_cast<float>(b.x_mm);
  g.box_y_mm = static_cast<float>(b.y_mm);
  g.box_theta_rad = static_cast<float>(b.theta_rad);
  // GroundTruth: length along the heading (the front normal), width across it.
  g.box_length_mm = static_cast<float>(scenario_.world.box.width_mm);
  g.box_width_mm = static_cast<float>(scenario_.world.box.length_mm);
  g.box_height_mm = static_cast<float>(scenario_.world.box.height_mm);
  Eigen::Vector3d c = world_->cameraInWorld().translation();
  g.camera_x_mm = static_cast<float>(c.x());
  g.camera_y_mm = static_cast<float>(c.y());
  g.camera_z_mm = static_cast<float>(c.z());
  // Visible: a box corner or centre projects into the image in front of the camera.
  Eigen::Isometry3d cw = world_->cameraInWorld().inverse();
  const BoxSpec& bs = scenario_.world.box;
  for (int i = 0; i < 5 && scenario_.world.has_box; ++i) {
    double ox = i == 4 ? 0 : ((i & 1) ? 0.5 : -0.5) * bs.width_mm, oy = i == 4 ? 0 : ((i & 2) ? 0.5 : -0.5) * bs.length_mm;
    Eigen::Vector3d p(b.x_mm + std::cos(b.theta_rad) * ox - std::sin(b.theta_rad) * oy,
                      b.y_mm + std::sin(b.theta_rad) * ox + std::cos(b.theta_rad) * oy, bs.height_mm);
    Eigen::Vector3d q = cw * p;
    if (q.z() <= 10) continue;
    Eigen::Vector2d px;
    if (cameraModel().rayToImage(q, &px) == vision::ProjectStatus::kOk && cameraModel().inImage(px)) {
      g.flags |= msg::GroundTruth::kBoxVisible;
      break;
    }
  }
  if (world_->robotBoxContacts() > 0) g.flags |= msg::GroundTruth::kBoxTouched;
  return g;
}

}  // namespace hakobu::sim
