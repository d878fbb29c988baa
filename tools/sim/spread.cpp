#include "tools/sim/spread.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "control/leg_kinematics.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/Odometry.h"
#include "hal/ers7/robot.h"
#include "tools/sim/locomotion_standin.h"
#include "tools/sim/robot_geometry.h"
#include "tools/sim/simulation.h"

namespace hakobu::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGapS = 0.13;   // frames dropped after a head move (the jump, then sensor frames catching up)
constexpr double kFirstS = 0.02;

struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x243F6A8885A308D3ull) {}
  std::uint64_t next() {   // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (next() >> 11) * (1.0 / 9007199254740992.0); }
};

// The body frame in the egocentric frame, standing in the simulator's stance.
Eigen::Isometry3d egoFromStandingBody() {
  double joints[ers7::kNumJoints] = {};
  for (int i = 0; i < 12; ++i) joints[ers7::kLFRotator + i] = kDefaultStanceRad[i];
  return control::egoFromBody(control::bodyPosture(control::LegSet::fromJoints(joints)));
}

control::HeadAngles lookAtEgo(const Eigen::Isometry3d& body_from_ego, double x, double y, double z) {
  const control::HeadIkResult r = control::lookAt(body_from_ego * Eigen::Vector3d(x, y, z), -0.35);
  return r.angles;
}

// Moves the head when told (one 8 ms frame: a jump) and publishes the still
// odometry, through a do-nothing Locomotion's ports.
class HeadDriver {
 public:
  hal::Object& object() { return loco_; }
  bool setHead(const control::HeadAngles& h, std::uint64_t now_us) {
    msg::EffectorCommand c{};
    c.first_frame = 0;
    c.num_frames = 1;
    c.timestamp_us = now_us;
    c.joint_mask = (1u << ers7::kHeadTilt) | (1u << ers7::kHeadPan) | (1u << ers7::kHeadNod);
    c.joint_urad[0][ers7::kHeadTilt] = static_cast<std::int32_t>(std::lround(h.tilt * 1e6));
    c.joint_urad[0][ers7::kHeadPan] = static_cast<std::int32_t>(std::lround(h.pan * 1e6));
    c.joint_urad[0][ers7::kHeadNod] = static_cast<std::int32_t>(std::lround(h.nod * 1e6));
    return loco_.sendEffector(c);
  }
  void publishOdometry(std::uint64_t now_us, double body_height_mm, double pitch_rad) {
    msg::Odometry o{};
    o.timestamp_us = now_us;
    o.body_height_mm = static_cast<float>(body_height_mm);
    o.body_pitch_rad = static_cast<float>(pitch_rad);
    loco_.sendOdometry(o);
  }

 private:
  LocomotionStandIn loco_;
};

double lookSeconds(int frames_per_look) { return frames_per_look * ers7::kCameraFramePeriodUs * 1e-6 + 0.005; }

// Look k starts at this time (s): look 0 at once, the others after the
// previous look's frames; its first kGapS seconds are not rendered.
double lookStart(int k, int frames_per_look) {
  const double look = lookSeconds(frames_per_look);
  return k == 0 ? 0.0 : kFirstS + look + (k - 1) * (kGapS + look);
}

SpreadScene makeScene(int index, bool push, const SpreadOptions& o, Rng& rng) {
  SpreadScene s;
  s.index = index;
  s.push = push;
  s.length_mm = rng.uniform(o.min_length_mm, o.max_length_mm);
  s.width_mm = rng.uniform(o.min_width_mm, std::fmin(o.max_width_mm, s.length_mm));
  s.height_mm = rng.uniform(o.min_height_mm, o.max_height_mm);
  // Round to 0.1 mm so the JSON text carries the exact numbers.
  s.length_mm = std::round(s.length_mm * 10) / 10;
  s.width_mm = std::round(s.width_mm * 10) / 10;
  s.height_mm = std::round(s.height_mm * 10) / 10;
  if (push) {
    // Behind the box's back, its back face 140-260 mm ahead of the body origin.
    const double gap = rng.uniform(140, 260);
    s.range_mm = gap + 0.5 * s.width_mm;
    s.bearing_rad = rng.uniform(-0.15, 0.15);
    s.view_rad = kPi + rng.uniform(-0.35, 0.35);
  } else {
    s.range_mm = rng.uniform(o.min_range_mm, o.max_range_mm);
    s.bearing_rad = rng.uniform(-o.max_bearing_rad, o.max_bearing_rad);
    s.view_rad = rng.uniform(-kPi, kPi);
  }
  const double box_theta = std::remainder(s.bearing_rad + kPi - s.view_rad, 2 * kPi);
  const double bx = s.range_mm * std::cos(s.bearing_rad), by = s.range_mm * std::sin(s.bearing_rad);
  const double sun_az = rng.uniform(-kPi, kPi), sun_el = rng.uniform(0.85, 1.25);
  char name[32];
  std::snprintf(name, sizeof name, "spread_%03d", index);
  std::ostringstream j;
  j.precision(10);
  j << "{\"name\":\"" << name << "\",\"description\":\"box model spread scene\",\"duration_s\":10,"
    << "\"box\":{\"length_mm\":" << s.length_mm << ",\"width_mm\":" << s.width_mm << ",\"height_mm\":" << s.height_mm
    << ",\"x_mm\":" << bx << ",\"y_mm\":" << by << ",\"theta_rad\":" << box_theta << "},"
    << "\"lighting\":{\"sun_azimuth_deg\":" << sun_az * 180 / kPi << ",\"sun_elevation_deg\":" << sun_el * 180 / kPi
    << "}}";
  s.scenario = parseScenario(j.str(), std::string("spread scene ") + name);
  // The box's own height: the simulated tape is 0.3 mm thick (mjcf.cpp), as
  // thin as the spec can ignore.
  {
    std::ostringstream spec;
    spec.precision(10);
    spec << "{\"height_mm\":" << s.height_mm << ",\"front\":\"pink\",\"back\":\"blue\","
         << "\"side\":\"yellow\",\"tape_width_mm\":20,\"end_inset_mm\":10,\"edge_inset_mm\":5}";
    s.scenario.target_spec_json = spec.str();
  }

  // The look-around: the box's centre, then each end of the lines (and,
  // close behind the box, the near line).
  const Eigen::Isometry3d body_from_ego = egoFromStandingBody().inverse();
  const double c = std::cos(box_theta), sn = std::sin(box_theta);
  const double along = std::fmax(0.0, 0.5 * s.length_mm - 30);
  const double z = s.height_mm;
  s.looks.push_back(lookAtEgo(body_from_ego, bx, by, z));
  s.looks.push_back(lookAtEgo(body_from_ego, bx - sn * along, by + c * along, z));   // the box's left end
  s.looks.push_back(lookAtEgo(body_from_ego, bx + sn * along, by - c * along, z));   // its right end
  if (push) {
    const double back = 0.5 * s.width_mm - 20;
    s.looks.push_back(lookAtEgo(body_from_ego, bx - c * back, by - sn * back, z));
  }
  return s;
}

}  // namespace

std::string SpreadScene::describe() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s%03d: box %.0fx%.0fx%.0f mm at %.0f mm, bearing %+.0f deg, seen from %+.0f deg, %zu looks",
                push ? "push " : "scene ", index, length_mm, width_mm, height_mm, range_mm, bearing_rad * 180 / kPi,
                view_rad * 180 / kPi, looks.size());
  return buf;
}

std::vector<SpreadScene> makeSpread(const SpreadOptions& o) {
  if (o.scenes < 0 || o.push_scenes < 0) throw std::runtime_error("spread: negative scene count");
  if (o.frames_per_look < 1) throw std::runtime_error("spread: frames_per_look must be at least 1");
  Rng rng(o.seed);
  std::vector<SpreadScene> out;
  for (int i = 0; i < o.scenes; ++i) out.push_back(makeScene(i, false, o, rng));
  for (int i = 0; i < o.push_scenes; ++i) out.push_back(makeScene(o.scenes + i, true, o, rng));
  return out;
}

double sceneDuration(const SpreadScene& s, int frames_per_look) {
  return lookStart(static_cast<int>(s.looks.size()), frames_per_look);
}

void recordScene(const SpreadScene& scene, const std::string& log_path, int frames_per_look, std::uint64_t seed) {
  Scenario sc = scene.scenario;
  if (scene.looks.empty()) throw std::runtime_error(log_path + ": scene without head poses");
  sc.head_rad[0] = scene.looks[0].tilt;
  sc.head_rad[1] = scene.looks[0].pan;
  sc.head_rad[2] = scene.looks[0].nod;
  const int n = static_cast<int>(scene.looks.size());
  for (int k = 1; k < n; ++k) {
    Fault f{};
    f.kind = Fault::kFrameDrops;
    f.at_s = lookStart(k, frames_per_look);
    f.duration_s = kGapS;
    f.rate = 1.0;
    sc.faults.push_back(f);
  }
  sc.duration_s = sceneDuration(scene, frames_per_look);
  SimOptions so;
  so.seed = seed * 1000003ull + static_cast<std::uint64_t>(scene.index);
  so.log_path = log_path;
  so.scripted_console = false;
  Simulation sim(sc, so);
  HeadDriver driver;
  sim.add(driver.object());
  sim.wire(std::string(HAKOBU_SCENARIO_DIR) + "/../../../MS/OPEN-R/MW/CONF/CONNECT.CFG");
  sim.start();
  const Stance st = stanceFor(kDefaultStanceRad);
  driver.publishOdometry(0, st.height_mm, st.pitch_rad);
  for (int k = 1; k <= n; ++k) {
    const double until = lookStart(k, frames_per_look);
    while (sim.timeS() + 1e-9 < until) {
      sim.advance(std::fmin(0.1, until - sim.timeS()));
      driver.publishOdometry(sim.loop().nowUs(), st.height_mm, st.pitch_rad);
    }
    if (k < n && !driver.setHead(scene.looks[static_cast<std::size_t>(k)], sim.loop().nowUs()))
      throw std::runtime_error(log_path + ": the simulated robot refused a head command");
  }
  sim.finish();
}

}  // namespace hakobu::sim
