#include "host-tests/viewplan/viewplan_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "hal/ers7/robot.h"
#include "hal/object.h"
#include "tools/sim/simulation.h"
#include "tools/sim/stack.h"

namespace hakobu::viewplan {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// Watches the loop from outside: every joint sample the simulated robot
// reports, every head command Cognition sends.
class Probe : public hal::Object {
 public:
  Probe() : hal::Object("ViewPlanProbe") {}
  hal::Observer<msg::SensorFrame> sensor{this, "Sensor", &Probe::onSensor, hal::Overflow::kNewestWins, 4};
  hal::Observer<msg::HeadCommand> head{this, "Head", &Probe::onHead, hal::Overflow::kReject, 8};
  hal::Observer<msg::LineSet> lines{this, "Lines", &Probe::onLines, hal::Overflow::kNewestWins, 4};
  hal::Observer<msg::TargetModel> target{this, "Target", &Probe::onTarget, hal::Overflow::kNewestWins, 4};

  double worst_excess = 0, max_speed = 0;
  std::uint32_t samples = 0, commands = 0;
  bool have_first = false;
  msg::TargetModel first{};

 private:
  void onSensor(const msg::SensorFrame& f) {
    for (std::uint32_t i = 0; i < f.num_frames && i < ers7::kFramesPerSensorMessage; ++i) {
      for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) {
        const double a = f.joint_urad[i][j] * 1e-6;
        const ers7::JointInfo& info = ers7::kJoints[j];
        worst_excess = std::max(worst_excess, std::max(info.min_rad - a, a - info.max_rad));
        if (have_prev_) {
          max_speed = std::max(max_speed, std::fabs(a - prev_[j]) / (ers7::kMotionFramePeriodUs * 1e-6));
        }
        prev_[j] = a;
      }
      have_prev_ = true;
      ++samples;
      Sample s;
      s.t_us = f.timestamp_us + std::uint64_t{i} * ers7::kMotionFramePeriodUs;
      for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) s.a[j] = f.joint_urad[i][j] * 1e-6;
      samples_seen.push_back(s);
    }
  }
  void onHead(const msg::HeadCommand&) { ++commands; }
  void onTarget(const msg::TargetModel& t) {
    if (!have_first && t.present) {
      first = t;
      have_first = true;
    }
    if (t.views > views_) merged_frames.push_back(t.frame_number);   // this frame's view went in
    views_ = t.views;
  }
  void onLines(const msg::LineSet& l) { line_sets.push_back(l); }

 public:
  struct Sample {
    std::uint64_t t_us = 0;
    double a[ers7::kNumHeadJoints] = {};
  };
  std::vector<Sample> samples_seen;
  std::vector<msg::LineSet> line_sets;
  std::vector<std::uint32_t> merged_frames;

  // The head the camera had at an exposure: the simulator renders with the
  // joints of the latest motion frame (sample) at or before it.
  bool rendered(std::uint64_t t_us, double out[ers7::kNumHeadJoints]) const {
    const Sample* best = nullptr;
    for (const Sample& s : samples_seen) {
      if (s.t_us <= t_us && (!best || s.t_us > best->t_us)) best = &s;
    }
    if (!best || t_us - best->t_us > 2 * ers7::kMotionFramePeriodUs) return false;
    for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) out[j] = best->a[j];
    return true;
  }

 private:
  std::uint32_t views_ = 0;
  double prev_[ers7::kNumHeadJoints] = {};
  bool have_prev_ = false;
};

std::string scenarioJson(const Start& s, const RunOptions& o) {
  std::ostringstream j;
  j << "{\"name\":\"viewplan_" << s.name << "\",\"duration_s\":" << o.max_s << ",\"box\":{\"length_mm\":"
    << s.box_length_mm << ",\"width_mm\":" << s.box_width_mm << ",\"x_mm\":" << s.box_x_mm << ",\"y_mm\":"
    << s.box_y_mm << ",\"theta_deg\":" << s.box_theta_deg << "},\"robot\":{\"x_mm\":" << s.robot_x_mm
    << ",\"y_mm\":" << s.robot_y_mm << ",\"theta_deg\":" << s.robot_theta_deg << ",\"head_deg\":[" << s.head_deg[0]
    << "," << s.head_deg[1] << "," << s.head_deg[2] << "]},\"lighting\":{\"shadows\":"
    << (s.shadows ? "true" : "false") << "}}";
  return j.str();
}

double wrapDeg(double a) { return std::remainder(a, 360.0); }

}  // namespace

void truePoints(const Start& s, double out[vision::kNumFeatures][2]) {
  // As tools/sim/mjcf.cpp lays the tape (spec: 20 mm tape, 10 mm end inset,
  // 5 mm edge inset, the side line a quarter of the length from the right).
  const double hl = s.box_length_mm / 2, hw = s.box_width_mm / 2;
  const double lx = hw - 5 - 10, ly = hl - 10, side_y = -hl + s.box_length_mm / 4;
  const double obj[vision::kNumFeatures][2] = {{lx, ly}, {lx, -ly}, {-lx, ly}, {-lx, -ly}, {lx, side_y}, {-lx, side_y}};
  const double c = std::cos(s.box_theta_deg * kDeg), sn = std::sin(s.box_theta_deg * kDeg);
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    out[i][0] = s.box_x_mm + c * obj[i][0] - sn * obj[i][1];
    out[i][1] = s.box_y_mm + sn * obj[i][0] + c * obj[i][1];
  }
}

Outcome run(const Start& s, const RunOptions& o) {
  Outcome out;
  const sim::Scenario scenario = sim::parseScenario(scenarioJson(s, o), "<viewplan " + s.name + ">");
  sim::SimOptions so;
  so.render = o.render;
  so.seed = o.seed;
  so.scripted_console = true;
  sim::Simulation simulation(scenario, so);
  sim::StackOptions sto;
  sto.target_spec_json = scenario.target_spec_json;
  // The objects are told the height of the surface the lines lie on: the
  // box height plus o.tape_top_mm (0 by default: the simulator's tape is
  // sim::kTapeThicknessMm = 0.3 mm thin, which the spec's height absorbs).
  {
    const std::size_t k = sto.target_spec_json.find("\"height_mm\":");
    const std::size_t e = sto.target_spec_json.find(',', k);
    if (k == std::string::npos || e == std::string::npos) throw std::runtime_error("viewplan: no height in the spec");
    char h[32];
    std::snprintf(h, sizeof h, "\"height_mm\":%.1f", scenario.world.box.height_mm + o.tape_top_mm);
    sto.target_spec_json.replace(k, e - k, h);
    if (std::getenv("HAKOBU_VIEWPLAN_VERBOSE")) std::printf("spec %s\n", sto.target_spec_json.c_str());
  }
  sim::Stack stack(sto);
  stack.addTo(simulation);
  Probe probe;
  simulation.add(probe);
  simulation.wire(std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG");
  std::string err;
  hal::SubjectBase* sensor = static_cast<hal::SubjectBase*>(
      simulation.runtime().find("OVirtualRobotComm")->findPort("Sensor", hal::Port::Kind::kSubject));
  hal::SubjectBase* head =
      static_cast<hal::SubjectBase*>(stack.cognition.findPort("Head", hal::Port::Kind::kSubject));
  hal::SubjectBase* lines = static_cast<hal::SubjectBase*>(
      simulation.runtime().find("Vision")->findPort("Lines", hal::Port::Kind::kSubject));
  hal::SubjectBase* target =
      static_cast<hal::SubjectBase*>(stack.cognition.findPort("Target", hal::Port::Kind::kSubject));
  if (!sensor || !head || !lines || !target || !simulation.runtime().connect(*sensor, probe.sensor, &err) ||
      !simulation.runtime().connect(*head, probe.head, &err) ||
      !simulation.runtime().connect(*lines, probe.lines, &err) ||
      !simulation.runtime().connect(*target, probe.target, &err)) {
    throw std::runtime_error("viewplan probe: cannot connect: " + err);
  }
  simulation.start();
  const double step = 0.1;
  const bool trace = std::getenv("HAKOBU_VIEWPLAN_TRACE") != nullptr;
  std::uint32_t traced = 0;
  while (simulation.timeS() < o.max_s) {
    simulation.advance(step);
    const vision::ViewPlan& p = stack.cognition.lastPlan();
    if (trace && stack.cognition.counters().head_commands != traced) {
      traced = stack.cognition.counters().head_commands;
      const control::HeadAngles& h = stack.locomotion.head().current();
      std::printf("  t %.1f look #%u at point %d, predicted %.0f %.0f (ego %.0f %.0f), head %.3f %.3f %.3f; now %.3f %.3f %.3f, "
                  "looks %u timeouts %u\n",
                  simulation.timeS(), traced, static_cast<int>(p.point), p.target_world.x, p.target_world.y,
                  p.target_ego.x, p.target_ego.y, p.head.tilt_rad, p.head.pan_rad, p.head.nod_rad, h.tilt, h.pan, h.nod,
                  stack.cognition.counters().looks, stack.cognition.counters().look_timeouts);
    }
    if (trace) {
      // The side colour's regions in the latest frame and whether a side
      // segment came out of it: why an intersection is (not) seen.
      const vision::SegmentBuffers& sb = stack.vision.segmentation();
      // HAKOBU_VIEWPLAN_ROLE=0/1/2: the front, back or side colour (side by default).
      const char* role_env = std::getenv("HAKOBU_VIEWPLAN_ROLE");
      const int role = role_env ? std::atoi(role_env) : static_cast<int>(vision::LineRole::kSide);
      const std::uint8_t side = stack.roles.colour[role >= 0 && role < 3 ? role : 2];
      const msg::LineSet& ls = stack.vision.lastLineSet();
      int side_segments = 0;
      for (std::uint32_t i = 0; i < ls.num_segments && i < msg::LineSet::kMaxSegments; ++i) {
        if (ls.segments[i].color == side) ++side_segments;
      }
      std::printf("  t %.1f frame %u: %d side segments; side regions:", simulation.timeS(), ls.frame_number,
                  side_segments);
      for (std::uint16_t r = sb.first_of_color[side]; r != vision::Run::kNone; r = sb.regions[r].next_of_color) {
        const vision::Region& g = sb.regions[r];
        if (g.area < 4) continue;
        std::printf(" [area %u box %u..%u x %u..%u]", g.area, g.x_min, g.x_max, g.y_min, g.y_max);
      }
      std::printf("\n");
      if (const char* win = std::getenv("HAKOBU_VIEWPLAN_WIN")) {   // x0,x1,y0,y1: that window of the class image
        int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
        if (std::sscanf(win, "%d,%d,%d,%d", &x0, &x1, &y0, &y1) == 4) {
          for (int y = std::max(0, y0); y <= std::min(sb.height - 1, y1); ++y) {
            std::printf("    %3d ", y);
            for (int x = std::max(0, x0); x <= std::min(sb.width - 1, x1); ++x) {
              const std::uint8_t c = sb.classAt(x, y);
              std::printf("%c", c == 0 ? '.' : c < 10 ? static_cast<char>('0' + c) : static_cast<char>('a' + c - 10));
            }
            std::printf("\n");
          }
        }
      }
      if (std::getenv("HAKOBU_VIEWPLAN_ASCII")) {
        // The class image around the largest side region, one character a pixel.
        std::uint16_t best = vision::Run::kNone;
        for (std::uint16_t r = sb.first_of_color[side]; r != vision::Run::kNone; r = sb.regions[r].next_of_color) {
          if (best == vision::Run::kNone || sb.regions[r].area > sb.regions[best].area) best = r;
        }
        if (best != vision::Run::kNone) {
          const vision::Region& g = sb.regions[best];
          for (int y = std::max(0, g.y_min - 6); y <= std::min(sb.height - 1, g.y_max + 6); ++y) {
            std::printf("    ");
            for (int x = std::max(0, g.x_min - 10); x <= std::min(sb.width - 1, g.x_max + 10); ++x) {
              const std::uint8_t c = sb.classAt(x, y);
              std::printf("%c", c == 0 ? '.' : c < 10 ? static_cast<char>('0' + c) : static_cast<char>('a' + c - 10));
            }
            std::printf("\n");
          }
          for (std::uint32_t i = 0; i < ls.num_segments && i < msg::LineSet::kMaxSegments; ++i) {
            const msg::LineSegment& l = ls.segments[i];
            std::printf("    segment colour %u: %.1f %.1f - %.1f %.1f width %.1f flags %u\n", l.color, l.x1_q8 / 256.0,
                        l.y1_q8 / 256.0, l.x2_q8 / 256.0, l.y2_q8 / 256.0, l.width_q8 / 256.0, l.flags);
          }
        }
      }
    }
    const vision::TargetEstimate& m = stack.cognition.tracker().model();
    bool all = m.present;
    for (int i = 0; i < vision::kNumFeatures && all; ++i) all = m.points[i].valid;
    if (all && out.complete_s < 0) out.complete_s = simulation.timeS();
    // Stopped: complete or stuck, and no look under way.  A second after the
    // planner stopped for good (more views merged meanwhile), the run ends.
    const bool stopped = (p.status == vision::ViewPlan::Status::kComplete ||
                          p.status == vision::ViewPlan::Status::kStuck) && !stack.cognition.looking();
    if (!stopped) out.stopped_s = -1;
    else if (out.stopped_s < 0) out.stopped_s = simulation.timeS();
    if (out.stopped_s >= 0 && simulation.timeS() > out.stopped_s + 1.0) break;
  }
  const msg::GroundTruth g = simulation.truth();
  simulation.finish();

  const vision::TargetEstimate& m = stack.cognition.tracker().model();
  const vision::ViewPlan& p = stack.cognition.lastPlan();
  const cognition::CognitionCounters& c = stack.cognition.counters();
  out.model = m.present;
  out.status = p.status;
  out.unseeable = p.unseeable;
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    out.reason[i] = p.reason[i];
    if (m.points[i].valid) out.valid = static_cast<std::uint8_t>(out.valid | (1u << i));
  }
  out.head_commands = c.head_commands;
  out.views = c.views;
  out.merged = c.merged;
  out.unsettled = c.unsettled_head;
  out.worst_limit_excess_rad = probe.worst_excess;
  out.joint_samples = probe.samples;
  out.max_head_speed_rad_s = probe.max_speed;
  // Each LineSet's head angles (what the projection used) against the head
  // the camera really had at that exposure.
  {
    std::size_t k = 0;
    std::vector<std::uint32_t> merged = probe.merged_frames;
    std::sort(merged.begin(), merged.end());
    for (const msg::LineSet& l : probe.line_sets) {
      double a[ers7::kNumHeadJoints];
      if (!probe.rendered(l.timestamp_us, a)) continue;
      double e = 0;
      for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) e = std::max(e, std::fabs(l.head_urad[j] * 1e-6 - a[j]));
      ++out.line_sets;
      out.exposure_err_rad = std::max(out.exposure_err_rad, e);
      if (e > 0.01) ++out.stale_line_sets;
      if (std::binary_search(merged.begin(), merged.end(), l.frame_number)) {
        ++out.merged_checked;
        out.merged_exposure_err_rad = std::max(out.merged_exposure_err_rad, e);
      }
      ++k;
    }
  }
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    if (probe.have_first && probe.first.points[i].valid) out.first_valid = static_cast<std::uint8_t>(out.first_valid | (1u << i));
  }
  out.first_partial = probe.have_first && out.first_valid != (1u << vision::kNumFeatures) - 1;
  out.resolved = m.orientation == vision::OrientationState::kResolved;
  // The model's length runs along the box's own y (the sim's length_mm).
  out.length_err_mm = m.length_mm - g.box_width_mm;
  out.width_err_mm = m.width_mm - g.box_length_mm;
  out.heading_err_deg = wrapDeg((m.heading_rad - g.box_theta_rad) / kDeg);
  if (!out.resolved) out.heading_err_deg = std::remainder(out.heading_err_deg, 180.0);
  out.centre_err_mm = std::hypot(m.centre.x - g.box_x_mm, m.centre.y - g.box_y_mm);
  double truth[vision::kNumFeatures][2];
  truePoints(s, truth);
  // Which true points no head pose can centre, robot standing at its start.
  const double rc = std::cos(s.robot_theta_deg * kDeg), rs = std::sin(s.robot_theta_deg * kDeg);
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    if (m.points[i].valid) out.point_err_mm[i] = std::hypot(m.points[i].p.x - truth[i][0], m.points[i].p.y - truth[i][1]);
    const double dx = truth[i][0] - s.robot_x_mm, dy = truth[i][1] - s.robot_y_mm;
    const Eigen::Vector3d ego(rc * dx + rs * dy, -rs * dx + rc * dy, 90.0);
    const Eigen::Isometry3d ego_from_body = control::egoFromBody(105, 0, 0);
    if (control::lookAt(ego_from_body.inverse() * ego).status != control::HeadIkStatus::kOk) {
      out.truly_unreachable = static_cast<std::uint8_t>(out.truly_unreachable | (1u << i));
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: status %s, valid %02x, unseeable %02x, complete at %.1f s, stopped at %.1f s, %u head commands, "
                "%u views (%u merged, %u head moving), length err %.1f width err %.1f heading err %.2f deg centre err "
                "%.1f mm, head limit excess %.4f rad over %u samples",
                s.name.c_str(), vision::viewStatusName(out.status), out.valid, out.unseeable, out.complete_s,
                out.stopped_s, out.head_commands, out.views, out.merged, out.unsettled, out.length_err_mm,
                out.width_err_mm, out.heading_err_deg, out.centre_err_mm, out.worst_limit_excess_rad,
                out.joint_samples);
  out.text = buf;
  if (std::getenv("HAKOBU_VIEWPLAN_VERBOSE")) {
    for (int i = 0; i < vision::kNumFeatures; ++i) {
      std::snprintf(buf, sizeof buf, "\n    point %d: model %7.1f %7.1f (%s, sigma %.1f, %u obs, seen as %02x) truth %7.1f %7.1f",
                    i, m.points[i].p.x, m.points[i].p.y, m.points[i].valid ? "valid" : "invalid", m.points[i].sigma_mm,
                    static_cast<unsigned>(m.points[i].observations), static_cast<unsigned>(m.points[i].seen_as),
                    truth[i][0], truth[i][1]);
      out.text += buf;
    }
    std::snprintf(buf, sizeof buf, "\n    model centre %.1f %.1f heading %.2f deg length %.1f width %.1f; truth %.1f %.1f %.2f deg %.1f %.1f",
                  m.centre.x, m.centre.y, m.heading_rad / kDeg, m.length_mm, m.width_mm, g.box_x_mm, g.box_y_mm,
                  g.box_theta_rad / kDeg, g.box_width_mm, g.box_length_mm);
    out.text += buf;
  }
  if (p.side_aspect > 0) {
    std::snprintf(buf, sizeof buf, "; side line predicted %.1f:1, %.0f px", p.side_aspect, p.side_px);
    out.text += buf;
  }
  for (int i = 0; i < vision::kNumFeatures; ++i) {
    if (out.unseeable & (1u << i)) {
      out.text += std::string("; point ") + std::to_string(i) + ": " + vision::unseeableName(out.reason[i]);
    }
  }
  return out;
}

std::vector<Start> fixedStarts() {
  std::vector<Start> v;
  {
    Start s;   // one end out of the image: the box across the view, off to the left
    s.name = "one_end_out";
    s.box_x_mm = 650;
    s.box_y_mm = -260;
    s.box_theta_deg = 0;
    s.head_deg[0] = -20;
    v.push_back(s);
  }
  {
    Start s;   // close and wide: both ends beyond the image's sides
    s.name = "close_wide";
    s.box_x_mm = 420;
    s.box_y_mm = 0;
    s.box_theta_deg = 0;
    s.box_length_mm = 350;
    s.head_deg[0] = 0;
    s.head_deg[2] = -15;
    v.push_back(s);
  }
  {
    Start s;   // off to one side near the pan limit
    s.name = "side_near_pan_limit";
    s.box_x_mm = 180;
    s.box_y_mm = 520;
    s.box_theta_deg = -60;
    s.head_deg[0] = -20;
    s.head_deg[1] = 45;
    v.push_back(s);
  }
  return v;
}

Start randomStart(std::uint64_t seed, int kind) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + 0x1234567ull;
  auto uni = [&](double lo, double hi) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return lo + (hi - lo) * static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 4; ++i) uni(0, 1);
  Start s;
  s.box_length_mm = uni(200, 350);
  s.box_width_mm = uni(100, std::min(200.0, s.box_length_mm));
  switch (kind % 3) {
    case 0: {   // one end out of the image
      s.name = "one_end_out_" + std::to_string(seed);
      const double r = uni(550, 800), b = uni(-0.35, 0.35);
      s.box_x_mm = r * std::cos(b);
      s.box_y_mm = r * std::sin(b);
      s.box_theta_deg = uni(-25, 25) + (uni(0, 1) < 0.5 ? 180 : 0);
      s.head_deg[0] = -20;
      s.head_deg[1] = (b > 0 ? -1 : 1) * uni(0, 12);
      break;
    }
    case 1: {   // close and wide
      s.name = "close_wide_" + std::to_string(seed);
      s.box_length_mm = uni(300, 350);
      s.box_x_mm = uni(380, 460);
      s.box_y_mm = uni(-60, 60);
      s.box_theta_deg = uni(-15, 15) + (uni(0, 1) < 0.5 ? 180 : 0);
      s.head_deg[0] = 0;   // a tilted neck lowers the camera to the box top
      s.head_deg[2] = -15;
      break;
    }
    default: {   // off to one side near the pan limit
      s.name = "side_" + std::to_string(seed);
      const double side = uni(0, 1) < 0.5 ? 1 : -1;
      const double r = uni(480, 650), b = side * uni(1.05, 1.25);
      s.box_x_mm = r * std::cos(b);
      s.box_y_mm = r * std::sin(b);
      s.box_theta_deg = b / kDeg + side * uni(30, 60) + (uni(0, 1) < 0.5 ? 180 : 0);
      s.head_deg[0] = -20;
      s.head_deg[1] = side * 55;
      break;
    }
  }
  return s;
}

}  // namespace hakobu::viewplan
