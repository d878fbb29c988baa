#include "tools/sim/legged_drive.h"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include <Eigen/Dense>

#include "hal/config/errors.h"
#include "tools/sim/simulation.h"

namespace hakobu::sim {
namespace {

std::int32_t toUrad(double rad) { return static_cast<std::int32_t>(std::lround(rad * 1e6)); }

double cpuS() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

}  // namespace

WalkDriver::WalkDriver(const control::WalkParams& params) : hal::Object(kName), walk_(params) {}

void WalkDriver::doStart() {
  t0_us_ = nowUs();
  credits_ = kMessagesInFlight;
  pump();
}

void WalkDriver::onReady() {
  if (credits_ < kMessagesInFlight) ++credits_;
  pump();
}

void WalkDriver::onSensor(const msg::SensorFrame& f) {
  if (have_posture_ || f.num_frames == 0 || f.num_frames > ers7::kFramesPerSensorMessage) return;
  for (int j = 0; j < ers7::kNumJoints; ++j) joints_[j] = f.joint_urad[f.num_frames - 1][j] * 1e-6;
  walk_.reset(joints_);
  have_posture_ = true;
  pump();
}

void WalkDriver::pump() {
  while (credits_ > 0 && have_posture_) {
    msg::EffectorCommand c{};
    c.first_frame = frame_;
    c.num_frames = kFramesPerMessage;
    c.timestamp_us = t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs;
    c.joint_mask = (1u << ers7::kNumJoints) - 1;
    for (std::uint32_t i = 0; i < kFramesPerMessage; ++i) {
      const std::uint64_t t = t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs;
      walk_.setCommand(compensate_ ? cal_.commandFor(velocity_) : velocity_, t);
      walk_.step(t, joints_);
      for (int j = 0; j < ers7::kNumJoints; ++j) c.joint_urad[i][j] = toUrad(joints_[j]);
      ++frame_;
    }
    if (!effector_.send(c)) return;   // cannot happen with the credits kept; the frames are lost
    ++sent_;
    --credits_;
  }
}

void wireWalkDriver(Simulation& s) {
  static const char kLines[] =
      "WalkDriver.Effector.OCommandVectorData.S OVirtualRobotComm.Effector.OCommandVectorData.O\n"
      "OVirtualRobotComm.Sensor.OSensorFrameVectorData.S WalkDriver.Sensor.OSensorFrameVectorData.O\n";
  host::WireOptions wo;
  config::Errors errors;
  if (!s.runtime().wireText(kLines, sizeof kLines - 1, "<walk driver>", wo, &errors)) {
    std::string all;
    for (std::size_t i = 0; i < errors.count(); ++i) {
      char buf[300];
      all += std::string(errors.format(i, buf, sizeof buf)) + "\n";
    }
    throw std::runtime_error("cannot wire the walk driver: " + all);
  }
}

bool writeLeggedCalibrationTable(const std::string& path, const std::vector<LeggedMeasurement>& rows,
                                 std::string* err) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    *err = path + ": cannot write";
    return false;
  }
  std::fprintf(f, "# hakobu walk measure --legged: the walk engine in the simulator's legged mode\n");
  std::fprintf(f, "# measured fwd mm/s, strafe mm/s, turn rad/s; commanded fwd, strafe, turn (walkcal format, all axes)\n");
  for (const LeggedMeasurement& m : rows) {
    if (m.fell) continue;
    std::fprintf(f, "%.3f %.3f %.5f %.3f %.3f %.5f\n", m.achieved.vx_mm_s, m.achieved.vy_mm_s, m.achieved.omega_rad_s,
                 m.engine.vx_mm_s, m.engine.vy_mm_s, m.engine.omega_rad_s);
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) *err = path + ": write failed";
  return ok;
}

control::WalkCalibration loadLeggedCalibration(const std::string& path, control::WalkCalFitReport* report) {
  // Every axis is measured in the legged mode's tables, whatever the file is called.
  control::WalkCalibration cal;
  std::size_t rows = 0;
  control::WalkCalError err;
  if (!control::loadWalkCalTable(path.c_str(), &cal, report, &rows, &err)) throw std::runtime_error(err.text);
  return cal;
}

control::WalkVelocity fitTwist(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& theta, double dt) {
  const std::size_t n = theta.size();
  if (n < 3 || x.size() != n || y.size() != n) return {};
  // Heading: unwrap, fit a line.
  std::vector<double> th(n);
  th[0] = theta[0];
  for (std::size_t i = 1; i < n; ++i) th[i] = th[i - 1] + std::remainder(theta[i] - theta[i - 1], 2 * ers7::kPi);
  double st = 0, stt = 0, sh = 0, sth = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * dt;
    st += t; stt += t * t; sh += th[i]; sth += t * th[i];
  }
  const double nn = static_cast<double>(n);
  const double omega = (nn * sth - st * sh) / (nn * stt - st * st);
  const double th0 = (sh - omega * st) / nn;
  // Position: p_i = p0 + A_i v, A_i = integral of R(theta(s)) ds from 0 to t_i.
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  auto rot = [](double q) {
    Eigen::Matrix2d r;
    r << std::cos(q), -std::sin(q), std::sin(q), std::cos(q);
    return r;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const double ta = (i - 1) * dt, tb = i * dt;
      a += 0.5 * dt * (rot(th0 + omega * ta) + rot(th0 + omega * tb));
    }
    Eigen::Matrix<double, 2, 4> row;
    row << 1, 0, a(0, 0), a(0, 1), 0, 1, a(1, 0), a(1, 1);
    ata += row.transpose() * row;
    atb += row.transpose() * Eigen::Vector2d(x[i], y[i]);
  }
  const Eigen::Vector4d s = ata.ldlt().solve(atb);
  return {s[2], s[3], omega};
}

std::vector<LeggedMeasurement> measureLegged(const std::vector<control::WalkVelocity>& commands,
                                             const MeasureOptions& o, const control::WalkParams& params) {
  std::vector<LeggedMeasurement> out;
  Scenario sc;
  sc.name = "walk_measure";
  sc.world.has_box = false;
  sc.world.light.shadows = false;
  sc.world.legged = true;
  sc.head_rad[0] = -0.35;
  SimOptions so;
  so.render = false;
  so.scripted_console = false;
  so.seed = o.seed;
  so.legged = true;
  for (const control::WalkVelocity& cmd : commands) {
    LeggedMeasurement m;
    m.commanded = cmd;
    WalkDriver d(params);
    bool clipped = false;
    if (o.calibration) {
      d.setCalibration(*o.calibration);
      m.engine = d.engine().clipToEnvelope(o.calibration->commandFor(cmd), &clipped);
      m.envelope = o.calibration->predict(m.engine);
    } else {
      m.engine = m.envelope = d.engine().clipToEnvelope(cmd, &clipped);
    }
    const double c0 = cpuS();
    Simulation s(sc, so);
    s.add(d);
    wireWalkDriver(s);
    s.start();
    s.advance(0.3);   // first sensor frame, legs to the stance
    if (o.trace && s.leggedBody()) {
      const Eigen::Vector3d c = s.leggedBody()->centreOfMassInBody();
      std::fprintf(o.trace, "mass %.3f kg, centre of mass in the body frame %.1f %.1f %.1f mm\n",
                   s.leggedBody()->massKg(), c.x(), c.y(), c.z());
    }
    d.setVelocity(cmd);
    s.advance(o.settle_s);
    std::vector<double> x, y, th;
    const double dt = ers7::kMotionFramePeriodUs * ers7::kFramesPerSensorMessage * 1e-6;
    const int samples = static_cast<int>(std::lround(o.measure_s / dt));
    for (int i = 0; i <= samples; ++i) {
      const PlanePose p = s.trueRobotPose();
      x.push_back(p.x_mm);
      y.push_back(p.y_mm);
      th.push_back(p.theta_rad);
      if (o.trace && s.leggedBody()) {
        const LeggedBody& b = *s.leggedBody();
        unsigned swing = 0;
        for (int l = 0; l < 4; ++l)
          if (d.engine().pawTarget(static_cast<ers7::Leg>(l)).z() > d.engine().neutral(static_cast<ers7::Leg>(l)).z() + 0.01)
            swing |= 1u << l;
        std::fprintf(o.trace, "t %.3f x %.1f y %.1f th %.3f h %.1f pitch %.2f roll %.2f paws %x swing %x phase %.2f %s\n",
                     s.timeS(), p.x_mm, p.y_mm, p.theta_rad, b.heightMm(), b.pitchRad() * 57.3, b.rollRad() * 57.3,
                     b.pawContacts(), swing, d.engine().phase(), b.nonPawFloorGeoms().c_str());
      }
      if (i < samples) s.advance(dt);
    }
    m.achieved = fitTwist(x, y, th, dt);
    m.fell = s.stats().first_fall_s >= 0;
    m.fall = s.stats().first_fall;
    m.sim_s = s.timeS();
    m.counters = d.engine().counters();
    s.finish();
    m.cpu_s = cpuS() - c0;
    out.push_back(m);
  }
  return out;
}

}  // namespace hakobu::sim
