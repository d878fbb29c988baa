#include "tools/sim/scenario.h"

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hal/ers7/robot.h"
#include "tools/sim/json.h"

namespace hakobu::sim {
namespace {

double angle(const Json& j, const std::string& base, double dflt_rad) {
  if (j.has(base + "_deg")) return j[base + "_deg"].number() * ers7::kPi / 180.0;
  if (j.has(base + "_rad")) return j[base + "_rad"].number();
  return dflt_rad;
}

void positive(const Json& j, const std::string& key, double v) {
  if (!(v > 0)) j[key].fail("must be positive");
}

}  // namespace

msg::PilotRequest defaultRequest() {
  msg::PilotRequest r{};
  r.request_id = 1;
  r.kind = msg::PilotRequest::kGotoTarget;
  r.reacquire = msg::PilotRequest::kHeadScanThenTurn;
  r.points_needed = 0;
  r.max_retries = 5;
  r.goal_x_mm = -350;
  r.goal_y_mm = 0;
  r.goal_theta_rad = NAN;
  r.safe_distance_mm = 300;
  r.subtend_angle_rad = 0.2f;
  r.approach_angle_rad = 0.1f;
  r.push_angle_rad = 0;
  r.push_distance_mm = 0;
  r.push_rotation_rad = 0;
  r.max_walk_mm = 200;
  r.time_limit_s = 0;
  return r;
}

Scenario parseScenario(const std::string& text, const std::string& source) {
  Json j = Json::parse(text, source);
  j.checkKeys({"name", "description", "duration_s", "box", "target", "robot", "camera", "odometry", "lighting",
               "faults", "request", "drive", "locomotion", "floor_tapes"});
  Scenario s;
  s.source = source;
  s.name = j.getString("name", s.name);
  s.description = j.getString("description", "");
  s.duration_s = j.get("duration_s", s.duration_s);
  if (j.has("duration_s")) positive(j, "duration_s", s.duration_s);

  if (j.has("locomotion")) {
    const std::string loco = j["locomotion"].string();
    if (loco == "legged") s.world.legged = true;
    else if (loco != "kinematic") j["locomotion"].fail("kinematic or legged");
  }
  BoxSpec& b = s.world.box;
  if (j.has("box")) {
    const Json& x = j["box"];
    x.checkKeys({"length_mm", "width_mm", "height_mm", "mass_kg", "friction", "x_mm", "y_mm", "theta_deg",
                 "theta_rad", "side_from_right_mm", "present"});
    b.length_mm = x.get("length_mm", b.length_mm);
    b.width_mm = x.get("width_mm", b.width_mm);
    b.height_mm = x.get("height_mm", b.height_mm);
    b.mass_kg = x.get("mass_kg", b.mass_kg);
    b.friction = x.get("friction", b.friction);
    for (const char* k : {"length_mm", "width_mm", "height_mm", "mass_kg", "friction"})
      if (x.has(k)) positive(x, k, x[k].number());
    if (b.length_mm < b.width_mm) x.fail("length_mm (along the lines) must be at least width_mm");
    b.x_mm = x.get("x_mm", b.x_mm);
    b.y_mm = x.get("y_mm", b.y_mm);
    b.theta_rad = angle(x, "theta", b.theta_rad);
    b.tape.side_from_right_mm = x.get("side_from_right_mm", -1);
    s.world.has_box = x.getBool("present", true);
  }
  if (j.has("target")) {
    const Json& t = j["target"];
    t.checkKeys({"height_mm", "front", "back", "side", "tape_width_mm", "end_inset_mm", "edge_inset_mm"});
    TapeLayout& l = b.tape;
    l.front = t.getString("front", l.front);
    l.back = t.getString("back", l.back);
    l.side = t.getString("side", l.side);
    for (const char* k : {"front", "back", "side"}) {
      try {
        tapeColour(t.getString(k, "pink"));
      } catch (const std::runtime_error& e) {
        t[k].fail(e.what());
      }
    }
    l.tape_width_mm = t.get("tape_width_mm", l.tape_width_mm);
    l.end_inset_mm = t.get("end_inset_mm", l.end_inset_mm);
    l.edge_inset_mm = t.get("edge_inset_mm", l.edge_inset_mm);
    if (t.has("height_mm")) b.height_mm = t["height_mm"].number();
  }
  {
    std::ostringstream spec;
    spec << "{\"height_mm\":" << b.height_mm << ",\"front\":\"" << b.tape.front << "\",\"back\":\"" << b.tape.back
         << "\",\"side\":\"" << b.tape.side << "\",\"tape_width_mm\":" << b.tape.tape_width_mm
         << ",\"end_inset_mm\":" << b.tape.end_inset_mm << ",\"edge_inset_mm\":" << b.tape.edge_inset_mm << "}";
    s.target_spec_json = spec.str();
  }
  if (j.has("robot")) {
    const Json& r = j["robot"];
    r.checkKeys({"x_mm", "y_mm", "theta_deg", "theta_rad", "head_deg"});
    s.robot_start.x_mm = r.get("x_mm", 0);
    s.robot_start.y_mm = r.get("y_mm", 0);
    s.robot_start.theta_rad = angle(r, "theta", 0);
    if (r.has("head_deg")) {
      const auto& h = r["head_deg"].array();
      if (h.size() != 3) r["head_deg"].fail("expected [tilt, pan, nod]");
      for (int i = 0; i < 3; ++i) {
        s.head_rad[i] = h[static_cast<std::size_t>(i)].number() * ers7::kPi / 180.0;
        const ers7::JointInfo& ji = ers7::kJoints[i];
        if (s.head_rad[i] < ji.min_rad - 1e-9 || s.head_rad[i] > ji.max_rad + 1e-9)
          h[static_cast<std::size_t>(i)].fail(std::string("outside the limits of ") + ji.name);
      }
    }
  }
  if (j.has("camera")) {
    const Json& c = j["camera"];
    c.checkKeys({"noise_y", "noise_c", "vignetting", "corner_cr", "corner_cb", "exposure", "white_balance"});
    CameraEffects& e = s.camera;
    e.noise_y = c.get("noise_y", e.noise_y);
    e.noise_c = c.get("noise_c", e.noise_c);
    e.vignetting = c.get("vignetting", e.vignetting);
    e.corner_cr = c.get("corner_cr", e.corner_cr);
    e.corner_cb = c.get("corner_cb", e.corner_cb);
    e.exposure = c.get("exposure", e.exposure);
    if (c.has("white_balance")) {
      const auto& w = c["white_balance"].array();
      if (w.size() != 3) c["white_balance"].fail("expected [r, g, b] gains");
      e.wb_r = w[0].number();
      e.wb_g = w[1].number();
      e.wb_b = w[2].number();
    }
    if (e.noise_y < 0 || e.noise_c < 0) c.fail("noise must not be negative");
    if (e.vignetting < 0 || e.vignetting >= 1) c.fail("vignetting must be in [0, 1)");
  }
  if (j.has("odometry")) {
    const Json& o = j["odometry"];
    o.checkKeys({"noise_scale"});
    s.odometry_noise_scale = o.get("noise_scale", 1.0);
    if (s.odometry_noise_scale < 0) o["noise_scale"].fail("must not be negative");
  }
  if (j.has("lighting")) {
    const Json& l = j["lighting"];
    l.checkKeys({"sun_azimuth_deg", "sun_elevation_deg", "sun", "ambient", "shadows"});
    Lighting& li = s.world.light;
    li.sun_azimuth_rad = angle(l, "sun_azimuth", li.sun_azimuth_rad);
    li.sun_elevation_rad = angle(l, "sun_elevation", li.sun_elevation_rad);
    li.sun_intensity = l.get("sun", li.sun_intensity);
    li.ambient = l.get("ambient", li.ambient);
    li.shadows = l.getBool("shadows", li.shadows);
  }
  if (j.has("floor_tapes")) {
    // Landmark tape lines on the floor: [{"colour":"orange","from_mm":[x,y],"to_mm":[x,y],"width_mm":20}]
    for (const Json& t : j["floor_tapes"].array()) {
      t.checkKeys({"colour", "from_mm", "to_mm", "width_mm"});
      FloorTape f;
      f.colour = t.getString("colour", f.colour);
      tapeColour(f.colour);   // throws on an unknown name
      const auto& a = t["from_mm"].array();
      const auto& b = t["to_mm"].array();
      if (a.size() != 2) t["from_mm"].fail("[x, y] in mm");
      if (b.size() != 2) t["to_mm"].fail("[x, y] in mm");
      f.x1_mm = a[0].number();
      f.y1_mm = a[1].number();
      f.x2_mm = b[0].number();
      f.y2_mm = b[1].number();
      f.width_mm = t.get("width_mm", f.width_mm);
      if (!(f.width_mm > 0)) t["width_mm"].fail("must be positive");
      if (std::hypot(f.x2_mm - f.x1_mm, f.y2_mm - f.y1_mm) < 100.0) t.fail("a floor tape shorter than 100 mm");
      s.world.floor_tapes.push_back(f);
    }
  }
  if (j.has("faults")) {
    for (const Json& f : j["faults"].array()) {
      f.checkKeys({"kind", "at_s", "duration_s", "rate", "dx_mm", "dy_mm", "dtheta_deg", "dtheta_rad"});
      Fault x{};
      std::string k = f["kind"].string();
      if (k == "frame_drops") x.kind = Fault::kFrameDrops;
      else if (k == "nudge_box") x.kind = Fault::kNudgeBox;
      else if (k == "occlude") x.kind = Fault::kOcclude;
      else if (k == "odometry_slip") x.kind = Fault::kOdometrySlip;
      else f["kind"].fail("unknown fault (frame_drops, nudge_box, occlude, odometry_slip)");
      x.at_s = f.get("at_s", 0);
      x.duration_s = f.get("duration_s", x.kind == Fault::kFrameDrops ? 1e9 : 0);
      x.rate = f.get("rate", 0);
      if (x.rate < 0 || x.rate > 1) f["rate"].fail("must be in [0, 1]");
      if (x.kind == Fault::kOcclude && !(x.duration_s > 0)) f.fail("occlude needs a positive duration_s");
      x.dx_mm = f.get("dx_mm", 0);
      x.dy_mm = f.get("dy_mm", 0);
      x.dtheta_rad = angle(f, "dtheta", 0);
      s.faults.push_back(x);
    }
  }
  if (j.has("request")) {
    const Json& r = j["request"];
    r.checkKeys({"kind", "goal_x_mm", "goal_y_mm", "goal_theta_deg", "safe_distance_mm", "subtend_angle_deg",
                 "approach_angle_deg", "push_angle_deg", "push_distance_mm", "push_rotation_deg", "world_x_mm",
                 "world_y_mm", "world_theta_deg", "max_walk_mm", "time_limit_s", "max_retries", "reacquire"});
    msg::PilotRequest q = defaultRequest();
    std::string k = r["kind"].string();
    if (k == "goto_target") q.kind = msg::PilotRequest::kGotoTarget;
    else if (k == "push_target") q.kind = msg::PilotRequest::kPushTarget;
    else if (k == "push_to_pose") q.kind = msg::PilotRequest::kPushToPose;
    else if (k == "look") q.kind = msg::PilotRequest::kLook;
    else r["kind"].fail("unknown request (goto_target, push_target, push_to_pose, look)");
    const double d = ers7::kPi / 180.0;
    q.goal_x_mm = static_cast<float>(r.get("goal_x_mm", q.goal_x_mm));
    q.goal_y_mm = static_cast<float>(r.get("goal_y_mm", q.goal_y_mm));
    if (r.has("goal_theta_deg")) q.goal_theta_rad = static_cast<float>(r["goal_theta_deg"].number() * d);
    q.safe_distance_mm = static_cast<float>(r.get("safe_distance_mm", q.safe_distance_mm));
    q.subtend_angle_rad = static_cast<float>(r.get("subtend_angle_deg", q.subtend_angle_rad / d) * d);
    q.approach_angle_rad = static_cast<float>(r.get("approach_angle_deg", q.approach_angle_rad / d) * d);
    q.push_angle_rad = static_cast<float>(r.get("push_angle_deg", q.push_angle_rad / d) * d);
    q.push_distance_mm = static_cast<float>(r.get("push_distance_mm", q.push_distance_mm));
    q.push_rotation_rad = static_cast<float>(r.get("push_rotation_deg", q.push_rotation_rad / d) * d);
    q.world_x_mm = static_cast<float>(r.get("world_x_mm", 0));
    q.world_y_mm = static_cast<float>(r.get("world_y_mm", 0));
    q.world_theta_rad = static_cast<float>(r.get("world_theta_deg", 0) * d);
    q.max_walk_mm = static_cast<float>(r.get("max_walk_mm", q.max_walk_mm));
    q.time_limit_s = static_cast<float>(r.get("time_limit_s", q.time_limit_s));
    q.max_retries = static_cast<std::uint8_t>(r.get("max_retries", q.max_retries));
    std::string re = r.getString("reacquire", "head_scan_then_turn");
    if (re == "head_scan") q.reacquire = msg::PilotRequest::kHeadScan;
    else if (re == "head_scan_then_turn") q.reacquire = msg::PilotRequest::kHeadScanThenTurn;
    else if (re == "none") q.reacquire = msg::PilotRequest::kNone;
    else r["reacquire"].fail("head_scan, head_scan_then_turn or none");
    s.request = q;
    s.has_request = true;
  }
  if (j.has("drive")) {
    for (const Json& st : j["drive"].array()) {
      st.checkKeys({"at_s", "vx_mm_s", "vy_mm_s", "omega_rad_s"});
      DriveStep d;
      d.at_s = st.get("at_s", 0);
      d.vx_mm_s = st.get("vx_mm_s", 0);
      d.vy_mm_s = st.get("vy_mm_s", 0);
      d.omega_rad_s = st.get("omega_rad_s", 0);
      if (!s.drive.empty() && d.at_s < s.drive.back().at_s) st["at_s"].fail("drive steps must be in time order");
      s.drive.push_back(d);
    }
  }
  return s;
}

Scenario loadScenario(const std::string& name_or_file) {
  std::string path = name_or_file;
  if (path.find('/') == std::string::npos && path.find(".json") == std::string::npos)
    path = std::string(HAKOBU_SCENARIO_DIR) + "/" + name_or_file + ".json";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::string names;
    for (const auto& n : scenarioNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error(path + ": cannot open scenario (shipped: " + names + ")");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

std::vector<std::string> scenarioNames() {
  std::vector<std::string> out;
  if (DIR* d = opendir(HAKOBU_SCENARIO_DIR)) {
    while (dirent* e = readdir(d)) {
      std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".json") out.push_back(n.substr(0, n.size() - 5));
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hakobu::sim
