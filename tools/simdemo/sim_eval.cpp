#include "tools/simdemo/sim_eval.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "control/pilot.h"
#include "tools/sim/simulation.h"
#include "tools/sim/stack.h"

namespace hakobu::simdemo {

namespace {

using control::pilot::Box;
using control::pilot::Pose;
using Phase = control::Pilot::Phase;

constexpr double kStepS = 0.032;      // the loop's step (one sensor frame)
constexpr double kRequestAtS = 0.5;   // the request goes out after the first frames
constexpr double kHungMarginS = 20;   // no event this long after the request's own limit: hung
constexpr double kTippedRad = 0.5;    // the box tilted further than this: it fell over

Box trueBox(sim::Simulation& s, const eval::TrialSpec& spec) {
  Box b = spec.world.box;   // sizes
  const sim::PlanePose p = s.world().boxPose();
  b.pose = Pose(p.x_mm, p.y_mm, p.theta_rad);
  return b;
}

Pose trueRobot(const sim::Simulation& s) {
  const sim::PlanePose p = s.trueRobotPose();
  return Pose(p.x_mm, p.y_mm, std::remainder(p.theta_rad, 2 * 3.14159265358979323846));
}

}  // namespace

bool simHasLeggedMode(std::string* why) {
  why->clear();
  return true;   // tools/sim/legged.h: the walk engine's joint commands drive the legs
}

std::vector<sim::FloorTape> landmarkGrid() {
  // Lines 500 mm apart both ways over the workspace (boxes within 200 mm of
  // the origin, robots up to about 1.3 m from it): wherever the head looks
  // at a box, some line crosses the view.
  std::vector<sim::FloorTape> g;
  for (int k = -2; k <= 2; ++k) {
    sim::FloorTape t;
    t.colour = "orange";
    t.width_mm = 40;
    t.x1_mm = t.x2_mm = 500.0 * k;
    t.y1_mm = -1400;
    t.y2_mm = 1400;
    g.push_back(t);
    std::swap(t.x1_mm, t.y1_mm);
    std::swap(t.x2_mm, t.y2_mm);
    g.push_back(t);
  }
  return g;
}

std::string simWorldName(const SimEvalOptions& o) {
  char b[240];
  std::snprintf(b, sizeof b, "MuJoCo simulator, %s mode, closed loop Vision -> Cognition (Pilot) -> Locomotion%s%s%s",
                o.legged ? "legged" : "kinematic", o.shadows ? ", shadows" : ", no shadows",
                o.landmarks ? ", floor landmarks" : "",
                o.walk_noise == 1.0 ? "" : (", walk noise x" + std::to_string(o.walk_noise).substr(0, 4)).c_str());
  return b;
}

std::string trialScenarioJson(const eval::TrialSpec& spec, const SimEvalOptions& o) {
  const eval::WorldConfig& w = spec.world;
  const eval::SimParams& p = spec.sim;
  std::ostringstream j;
  j.precision(17);
  char name[64];
  std::snprintf(name, sizeof name, "eval-%s-%llu-%d", eval::suiteName(spec.suite),
                static_cast<unsigned long long>(spec.suite_seed), spec.index);
  const double limit = spec.request.time_limit_s > 0 ? spec.request.time_limit_s : 180.0;
  j << "{\"name\":\"" << name << "\",\"description\":\"hakobu eval trial\",\"duration_s\":"
    << kRequestAtS + limit + kHungMarginS << ",";
  // BoxSpec: length along the object's y (eval's size_y), width along x.
  j << "\"box\":{\"length_mm\":" << w.box.size_y_mm << ",\"width_mm\":" << w.box.size_x_mm
    << ",\"height_mm\":" << p.box_height_mm << ",\"mass_kg\":" << p.box_mass_kg << ",\"friction\":" << p.box_friction
    << ",\"x_mm\":" << w.box.pose.x << ",\"y_mm\":" << w.box.pose.y << ",\"theta_rad\":" << w.box.pose.theta << "},";
  j << "\"robot\":{\"x_mm\":" << w.robot.x << ",\"y_mm\":" << w.robot.y << ",\"theta_rad\":" << w.robot.theta
    << ",\"head_deg\":[-20,0,0]},";
  j << "\"camera\":{\"noise_y\":" << p.camera_noise_y << ",\"noise_c\":" << p.camera_noise_c
    << ",\"vignetting\":" << p.vignetting << "},";
  j << "\"odometry\":{\"noise_scale\":" << o.walk_noise * p.odometry_noise_scale << "},";
  j << "\"lighting\":{\"sun_azimuth_deg\":35,\"sun_elevation_deg\":63,\"sun\":" << p.sun << ",\"ambient\":" << p.ambient
    << ",\"shadows\":" << (o.shadows ? "true" : "false") << "}";
  // Time-scheduled faults (from the request's start); the nudge and the box's
  // removal depend on the Pilot's phase and are done by the trial loop.
  std::string faults;
  auto add = [&](const std::string& f) { faults += (faults.empty() ? "" : ",") + f; };
  char f[256];
  if (w.frame_drop > 0) {
    std::snprintf(f, sizeof f, "{\"kind\":\"frame_drops\",\"rate\":%.3f}", w.frame_drop);
    add(f);
  }
  if (w.occlusion_from_s >= 0) {
    std::snprintf(f, sizeof f, "{\"kind\":\"occlude\",\"at_s\":%.3f,\"duration_s\":%.3f}", kRequestAtS + w.occlusion_from_s,
                  w.occlusion_to_s - w.occlusion_from_s);
    add(f);
  }
  if (w.slip_at_s >= 0) {
    std::snprintf(f, sizeof f, "{\"kind\":\"odometry_slip\",\"at_s\":%.3f,\"dx_mm\":%.2f,\"dy_mm\":%.2f,\"dtheta_rad\":%.5f}",
                  kRequestAtS + w.slip_at_s, w.slip.x, w.slip.y, w.slip.theta);
    add(f);
  }
  if (!faults.empty()) j << ",\"faults\":[" << faults << "]";
  if (o.landmarks) {
    j << ",\"floor_tapes\":[";
    const std::vector<sim::FloorTape> g = landmarkGrid();
    for (std::size_t i = 0; i < g.size(); ++i) {
      j << (i ? "," : "") << "{\"colour\":\"" << g[i].colour << "\",\"from_mm\":[" << g[i].x1_mm << "," << g[i].y1_mm
        << "],\"to_mm\":[" << g[i].x2_mm << "," << g[i].y2_mm << "],\"width_mm\":" << g[i].width_mm << "}";
    }
    j << "]";
  }
  j << "}";
  return j.str();
}

sim::Scenario trialScenario(const eval::TrialSpec& spec, const SimEvalOptions& o) {
  const eval::WorldConfig& w = spec.world;
  char name[64];
  std::snprintf(name, sizeof name, "<eval %s seed %llu trial %d>", eval::suiteName(spec.suite),
                static_cast<unsigned long long>(spec.suite_seed), spec.index);
  sim::Scenario sc = sim::parseScenario(trialScenarioJson(spec, o), name);
  sc.has_request = true;
  sc.request = spec.request;
  if (spec.request.kind == msg::PilotRequest::kPushToPose) {
    // The request's "world" frame is the robot's odometry frame, which
    // starts at the robot's start pose.
    const Pose g = w.robot.inverse() * Pose(spec.request.world_x_mm, spec.request.world_y_mm, spec.request.world_theta_rad);
    sc.request.world_x_mm = static_cast<float>(g.x);
    sc.request.world_y_mm = static_cast<float>(g.y);
    sc.request.world_theta_rad = static_cast<float>(control::normalizeAngle(g.theta));
  }
  sc.world.legged = o.legged;
  return sc;
}

eval::TrialResult runSimTrial(const eval::TrialSpec& spec, bool record_path, const SimEvalOptions& o) {
  eval::TrialResult res;
  res.index = spec.index;
  res.fault = spec.fault;
  const sim::Scenario sc = trialScenario(spec, o);
  sim::SimOptions so;
  so.seed = spec.sim.seed;
  so.render = o.render;
  so.supersample = o.supersample;
  so.log_path = o.log_path;
  so.log_frames_every = std::max(1, o.log_frames_every);
  so.scripted_console = false;
  so.legged = o.legged;
  // Objects and console outlive the simulation (its runtime unbinds them).
  sim::StackOptions sto;
  sto.target_spec_json = sc.target_spec_json;
  sto.floor_tapes = sc.world.floor_tapes;
  sto.robot_start = sc.robot_start;
  sim::Stack stack(sto);
  sim::ScriptedConsole console;
  sim::Simulation s(sc, so);
  stack.addTo(s);
  s.add(console);
  s.wire(std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG");
  s.start();
  const control::Pilot& pilot = stack.pilot.pilot();
  const bool is_goto = spec.request.kind == msg::PilotRequest::kGotoTarget;
  const eval::WorldConfig& w = spec.world;
  eval::TrialOutcome out;
  out.box_start = trueBox(s, spec);
  bool requested = false, push_began = false, nudged = false, removed = false, prev_touch = false;
  double approach_from = -1, next_sample = 0, next_trace = 0;
  // The robot's belief in the world frame: its odometry from the start pose.
  const auto believed = [&] {
    const control::Pose2D& p = stack.locomotion.odometry().pose();
    return w.robot * Pose(p.x, p.y, p.theta);
  };
  // The Pilot's belief of the box in the true world: its drift-corrected
  // world frame is the odometry frame the request began in.
  const auto believedBox = [&] {
    const control::Pose2D& wo = pilot.worldFromOdom();
    const control::Pose2D& pb = pilot.box().pose;
    return w.robot * Pose(wo.x, wo.y, wo.theta) * Pose(pb.x, pb.y, pb.theta);
  };
  int last_phase = -1, last_state = -1, last_cycles = -1;
  eval::BeliefAttribution attribution;
  double max_tilt = 0;   // the box's up axis from vertical, the most it reached (rad)
  std::uint64_t contacts_seen = 0;
  const double budget = kRequestAtS + (spec.request.time_limit_s > 0 ? spec.request.time_limit_s : 180.0) + kHungMarginS;
  while (s.timeS() < budget && !out.ended) {
    s.advance(kStepS);
    const double t = s.timeS();
    if (!requested && t >= kRequestAtS) {
      requested = true;
      if (!console.send(sc.request)) throw std::runtime_error("nobody took the PilotRequest (no Cognition object wired)");
    }
    const Phase ph = pilot.phase();
    // Contact onsets from MuJoCo's robot-box contacts in the step's motion frames.
    const std::uint64_t c = s.stats().contact_frames;
    const bool touch = c > contacts_seen;
    contacts_seen = c;
    const bool approaching = is_goto || ph == Phase::kApproach;
    if (approaching && touch && !prev_touch) ++out.approach_contacts;
    prev_touch = touch;
    if (!push_began && ph == Phase::kPush) {
      push_began = true;
      if (spec.request.kind == msg::PilotRequest::kPushTarget) out.box_start = trueBox(s, spec);
    }
    attribution.step(push_began && pilot.haveBox(), pilot.cycles(), touch, believedBox(), trueBox(s, spec).pose);
    // Faults that depend on the phase: the nudge a while into the approach.
    if (ph == Phase::kApproach && approach_from < 0) approach_from = t;
    if (w.nudge_at_s >= 0 && !nudged && approach_from >= 0 && t >= approach_from + w.nudge_at_s) {
      nudged = true;
      const sim::PlanePose b = s.world().boxPose();
      const Pose nb = Pose(b.x_mm, b.y_mm, b.theta_rad) * w.nudge;
      s.world().setBoxPose({nb.x, nb.y, nb.theta});
    }
    if (w.box_removed_at_s >= 0 && !removed && t >= kRequestAtS + w.box_removed_at_s) {
      removed = true;   // behind the room's wall, out of any view
      s.world().setBoxPose({5500.0, 0.0, 0.0});
    }
    if (o.trace && requested) {
      const int st = static_cast<int>(pilot.state());
      if (static_cast<int>(ph) != last_phase || st != last_state || pilot.cycles() != last_cycles || t >= next_trace) {
        next_trace = std::floor(t) + 1.0;
        last_phase = static_cast<int>(ph);
        last_state = st;
        last_cycles = pilot.cycles();
        const Pose r = trueRobot(s);
        const Box b = trueBox(s, spec);
        const msg::TargetModel& m = console.lastTarget();
        const Pose bel = believed();
        const Pose bb = believedBox();
        // What cognition sees against the truth, both in the robot's own
        // frame (the box's heading taken modulo a half turn).
        const Pose rel = r.inverse() * b.pose;
        Pose seen = (w.robot.inverse() * bel).inverse() * Pose(m.x_mm, m.y_mm, m.orientation_rad);
        if (std::fabs(control::angleDiff(seen.theta, rel.theta)) > 1.5707963) seen.theta += 3.14159265358979;
        // The latest single view (egocentric), likewise.
        const vision::TargetEstimate& lv = stack.cognition.lastView();
        Pose view(lv.centre.x, lv.centre.y, lv.heading_rad);
        if (std::fabs(control::angleDiff(view.theta, rel.theta)) > 1.5707963) view.theta += 3.14159265358979;
        std::fprintf(o.trace,
                     "t %6.2f phase %d state %d cycles %3d | truth robot (%5.0f %5.0f %6.1f) box (%5.0f %5.0f %6.1f)"
                     " touch %d | odometry off %3.0f mm %5.1f deg | model %s views %u (%5.0f %5.0f %6.1f) %3.0fx%3.0f"
                     " res %d missing %02x view %u | belief box (%5.0f %5.0f %6.1f) | seen off %3.0f mm %5.1f deg range %+4.0f at %4.0f | view %s off %3.0f mm %5.1f deg range %+4.0f\n",
                     t, last_phase, st, last_cycles, r.x, r.y, r.theta * 57.2958, b.pose.x, b.pose.y,
                     b.pose.theta * 57.2958, touch ? 1 : 0, std::hypot(bel.x - r.x, bel.y - r.y),
                     control::angleDiff(bel.theta, r.theta) * 57.2958, console.haveTarget() && m.present ? "yes" : "no ",
                     m.views, m.x_mm, m.y_mm, m.orientation_rad * 57.2958, m.length_mm, m.width_mm, m.resolved,
                     m.missing, m.view_status, bb.x, bb.y, bb.theta * 57.2958, std::hypot(seen.x - rel.x, seen.y - rel.y),
                     control::angleDiff(seen.theta, rel.theta) * 57.2958, std::hypot(seen.x, seen.y) - std::hypot(rel.x, rel.y),
                     std::hypot(rel.x, rel.y), lv.present ? "yes" : "no ",
                     std::hypot(view.x - rel.x, view.y - rel.y), control::angleDiff(view.theta, rel.theta) * 57.2958,
                     std::hypot(view.x, view.y) - std::hypot(rel.x, rel.y));
        const vision::Localiser& loc = stack.cognition.localiser();
        if (loc.active()) {
          // The localiser's robot against the truth (its world is the start frame).
          const control::Pose2D lr = loc.robot();
          const Pose lw = w.robot * Pose(lr.x, lr.y, lr.theta);
          std::fprintf(o.trace, "    loc off %3.0f mm %5.1f deg sd %3.0f mm %4.1f deg | segments %u accepted %u rejected %u ambiguous %u\n",
                       std::hypot(lw.x - r.x, lw.y - r.y), control::angleDiff(lw.theta, r.theta) * 57.2958,
                       loc.positionSigma(), loc.headingSigma() * 57.2958, loc.counters().segments,
                       loc.counters().accepted, loc.counters().rejected, loc.counters().ambiguous);
          const vision::LandmarkObservation& lo = loc.lastObservation();
          if (lo.line >= 0) {
            // The last merged segment through the true robot pose: how far off the map line it lies.
            const vision::FloorLine& L = loc.map().line[lo.line];
            const Pose tr = w.robot.inverse() * r;
            const Eigen::Vector2d la(L.a.x, L.a.y), lb(L.b.x, L.b.y);
            const Eigen::Vector2d u = (lb - la).normalized(), n(-u.y(), u.x());
            const Eigen::Vector2d qa = tr.transform(Eigen::Vector2d(lo.seg.a.x, lo.seg.a.y));
            const Eigen::Vector2d qb = tr.transform(Eigen::Vector2d(lo.seg.b.x, lo.seg.b.y));
            std::fprintf(o.trace, "    last seg line %d d2 %.1f ends at %4.0f/%4.0f mm (sd %2.0f/%2.0f): off the line truly %+4.0f %+4.0f, believed %+4.0f %+4.0f\n",
                         lo.line, lo.d2, std::hypot(lo.seg.a.x, lo.seg.a.y), std::hypot(lo.seg.b.x, lo.seg.b.y),
                         lo.seg.sigma_a_mm, lo.seg.sigma_b_mm, (qa - la).dot(n), (qb - la).dot(n), lo.offset_a_mm,
                         lo.offset_b_mm);
          }
        }
      }
    }
    max_tilt = std::max(max_tilt, s.world().boxTilt());
    if (record_path && t >= next_sample) {
      next_sample += 0.5;
      res.path.push_back({t, trueRobot(s), trueBox(s, spec).pose, static_cast<std::uint8_t>(ph)});
      res.believed_path.push_back(believed());
    }
    for (const msg::PilotEvent& e : console.events())
      if (e.request_id == sc.request.request_id) {
        out.ended = true;
        out.event = e;
      }
  }
  // Exactly one event per request: a second one shortly after is a fault of its own.
  int events = 0;
  if (out.ended) {
    s.advance(0.3);
    for (const msg::PilotEvent& e : console.events()) events += e.request_id == sc.request.request_id;
  }
  out.box_end = trueBox(s, spec);
  out.robot_end = trueRobot(s);
  {
    const Pose bel = believed();
    res.odo_err_mm = std::hypot(bel.x - out.robot_end.x, bel.y - out.robot_end.y);
    res.odo_err_deg = std::fabs(control::angleDiff(bel.theta, out.robot_end.theta)) * 57.29577951308232;
    if (pilot.haveBox()) {
      const Pose bb = believedBox();
      double dth = std::fabs(control::angleDiff(bb.theta, out.box_end.pose.theta));
      if (dth > 1.5707963267948966) dth = 3.141592653589793 - dth;
      res.belief_err_mm = std::hypot(bb.x - out.box_end.pose.x, bb.y - out.box_end.pose.y);
      res.belief_err_deg = dth * 57.29577951308232;
    }
    attribution.finish(believedBox(), out.box_end.pose, &res);
  }
  res.time_s = s.timeS() - kRequestAtS;
  if (record_path) res.path.push_back({s.timeS(), out.robot_end, out.box_end.pose, 0});
  s.finish();
  eval::judge(spec, out, &res);
  // A box that tipped over has no meaningful heading: the truth says failed, whatever the numbers.
  if (max_tilt > kTippedRad && !removed && (spec.suite != eval::Suite::kFaults || res.pilot_success)) {
    res.success = false;
    res.within = false;
    res.claim_wrong = res.pilot_success;
    char why[48];
    std::snprintf(why, sizeof why, " (box tilted %.0f deg)", max_tilt * 57.29577951308232);
    res.failure = "BOX_TIPPED";
    res.text += why;
  }
  // Legged mode: a robot that fell has failed, whatever the box did.
  if (s.stats().first_fall_s >= 0) {
    res.success = false;
    res.within = false;
    res.claim_wrong = res.pilot_success;
    char why[96];
    std::snprintf(why, sizeof why, " (robot fell at %.1f s: %s)", s.stats().first_fall_s,
                  s.stats().first_fall.substr(0, 40).c_str());
    res.failure = "FELL";
    res.text += why;
  }
  if (events > 1) {
    res.success = false;
    res.failure = "EXTRA_EVENTS";
  }
  if (removed && spec.fault == "removed") res.box_end = out.box_start;   // keep the plot readable
  return res;
}

eval::TrialRunner simTrialRunner(const SimEvalOptions& o) {
  return [o](const eval::TrialSpec& spec, bool record_path) { return runSimTrial(spec, record_path, o); };
}

}  // namespace hakobu::simdemo
