// Measuring the walk in legged mode (host only): a WalkDriver stands in for
// the Locomotion object's walking half.  It runs the same walk engine
// (control::WalkEngine with the same WalkParams) and sends the same
// EffectorCommands (4 frames of 8 ms, two messages in flight, the next one
// on the robot comm's ready) through the simulated OVirtualRobotComm, but
// takes its body velocity directly instead of from the waypoint executor:
// what is measured is the walk engine's commanded-versus-achieved response,
// the relation control::WalkCalibration models.
//
//   sim::Simulation s(scenario, options);      // options.legged = true
//   sim::WalkDriver d;
//   s.add(d);
//   sim::wireWalkDriver(s);                    // the robot comm's two lines
//   s.start();
//   d.setVelocity({120, 0, 0});
//   s.advance(4.0);
//
// measureLegged() walks a list of commands that way and fits the achieved
// body velocity from the simulated body pose in steady state.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "control/walk_calibration.h"
#include "control/walk_engine.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/SensorFrame.h"
#include "hal/object.h"
#include "tools/sim/scenario.h"

namespace hakobu::sim {

class Simulation;

class WalkDriver : public hal::Object {
 public:
  static constexpr const char* kName = "WalkDriver";
  static constexpr std::uint32_t kFramesPerMessage = 4;
  static constexpr std::uint32_t kMessagesInFlight = 2;
  explicit WalkDriver(const control::WalkParams& params = control::WalkParams{});

  void setVelocity(const control::WalkVelocity& v) { velocity_ = v; }
  // With a calibration the velocity set is what the walk should achieve:
  // the engine is commanded cal.commandFor(v), as the Locomotion object
  // does when it is compensated (LocomotionObject::setCalibration).
  void setCalibration(const control::WalkCalibration& cal) {
    cal_ = cal;
    compensate_ = !cal.isIdentity();
  }
  const control::WalkEngine& engine() const { return walk_; }
  std::uint32_t messagesSent() const { return sent_; }
  void doStart() override;

 private:
  void onReady();
  void onSensor(const msg::SensorFrame& f);
  void pump();

  hal::Subject<msg::EffectorCommand> effector_{this, "Effector", &WalkDriver::onReady};
  hal::Observer<msg::SensorFrame> sensor_{this, "Sensor", &WalkDriver::onSensor, hal::Overflow::kNewestWins, 2};
  control::WalkEngine walk_;
  control::WalkVelocity velocity_;
  control::WalkCalibration cal_;
  bool compensate_ = false;
  double joints_[ers7::kNumJoints] = {};
  bool have_posture_ = false;
  std::uint32_t credits_ = 0, frame_ = 0, sent_ = 0;
  std::uint64_t t0_us_ = 0;
};

// Connects a WalkDriver added to s with the robot comm (Effector and
// Sensor); throws std::runtime_error if it cannot.
void wireWalkDriver(Simulation& s);

struct LeggedMeasurement {
  control::WalkVelocity commanded;   // what the walk engine was told (with a calibration: what it should achieve)
  control::WalkVelocity envelope;    // the command after the engine's envelope (with a calibration: the
                                     // achievable part, predict(envelope(commandFor(commanded))))
  control::WalkVelocity engine;      // what the walk engine executed (after its envelope); the
                                     // calibration table's "commanded" columns
  control::WalkVelocity achieved;    // fitted from the simulated body pose
  bool fell = false;
  std::string fall;                  // why, when it fell
  double sim_s = 0, cpu_s = 0;       // simulated and CPU time for this command
  control::WalkCounters counters;    // the walk engine's clip counts over the run
};

struct MeasureOptions {
  double settle_s = 1.5;    // walk this long before measuring (acceleration, transients)
  double measure_s = 3.3;   // then measure over this long (6 gait cycles of 0.55 s)
  std::uint64_t seed = 1;
  std::FILE* trace = nullptr;   // when set: one line per sensor frame (pose, attitude, contacts)
  // When set, the commands are velocities to achieve: the walk engine is
  // commanded calibration->commandFor(command) (WalkDriver::setCalibration).
  const control::WalkCalibration* calibration = nullptr;
};

// Writes the measured speeds as a calibration table (walkcal format, all
// axes: measured fwd, strafe, turn, then what the engine executed); rows
// that fell are left out.  False with err set when the file cannot be written.
bool writeLeggedCalibrationTable(const std::string& path, const std::vector<LeggedMeasurement>& rows,
                                 std::string* err);

// The walk calibration fitted to a table that hakobu walk measure --legged
// --out wrote (walkcal format: measured fwd, strafe, turn, commanded fwd,
// strafe, turn per line; every axis measured).  Throws std::runtime_error
// naming the file, line and field at fault, or saying that too few rows
// measured an axis to fit it.  report (optional) gets the fit's residuals.
control::WalkCalibration loadLeggedCalibration(const std::string& path,
                                               control::WalkCalFitReport* report = nullptr);

// Walks each command from a stand on an empty floor (a fresh world each) and
// measures it.  The achieved velocity: the body's displacement over the
// measuring window in the frame of its heading at the window's start for
// translation... precisely, the least-squares constant twist (vx, vy, omega)
// whose integration best matches the sampled ego poses (sampled every 32 ms).
std::vector<LeggedMeasurement> measureLegged(const std::vector<control::WalkVelocity>& commands,
                                             const MeasureOptions& options = MeasureOptions{},
                                             const control::WalkParams& params = control::WalkParams{});

// The body-frame twist that, held constant from poses[0], best explains the
// poses sampled every dt_s: omega from a line fit to the unwrapped heading,
// (vx, vy) from the displacements rotated back by the fitted heading.
control::WalkVelocity fitTwist(const std::vector<double>& x_mm, const std::vector<double>& y_mm,
                               const std::vector<double>& theta_rad, double dt_s);

}  // namespace hakobu::sim
