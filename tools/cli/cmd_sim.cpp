// hakobu sim: run a scenario in the MuJoCo simulator, closed loop through
// the hakobu objects, optionally logging everything.
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "firmware/console/ConsoleObject.h"
#include "firmware/locomotion/LocomotionObject.h"
#include "hal/host/tcp_console.h"
#include "tools/cli/command.h"
#include "tools/imageio/imageio.h"
#include "tools/sim/robot_geometry.h"
#include "tools/sim/simulation.h"
#include "tools/sim/stack.h"

namespace {

using namespace hakobu;

void usage() {
  std::printf(
      "usage: hakobu sim --scenario NAME|FILE [--log OUT.hlog] [--headless] [--realtime]\n"
      "                  [--console 127.0.0.1:PORT] [--seed S] [--duration S] [--no-render] [--no-shadows]\n"
      "                  [--log-frames-every N] [--walkcal DIR] [--tm FILE --col FILE]\n"
      "                  [--target-spec FILE] [--list] [--fit]\n"
      "                  [--side-by-side OUT.png [--real FRAME.yuv.png]]\n\n"
      "Runs a scenario (tools/sim/scenarios/NAME.json, or a JSON file) in the MuJoCo world:\n"
      "the simulated OVirtualRobotComm delivers camera frames every 33.4 ms and sensor frames\n"
      "every 32 ms and plays the locomotion object's effector commands every 8 ms, all wired\n"
      "by MS/OPEN-R/MW/CONF/CONNECT.CFG.  Kinematic mode: the body follows the executed walk\n"
      "through a response fitted to the real walkcal measurements.  The scenario's request is\n"
      "sent as a PilotRequest at 0.5 s (or type it in the console with --console).\n\n"
      "  --log OUT       write camera, sensor, effector, odometry, every message and the\n"
      "                  ground truth to OUT (hakobu log format; replay with hakobu replay)\n"
      "  --headless      no window (the default; this build has no window)\n"
      "  --realtime      pace to the wall clock (default: as fast as possible)\n"
      "  --no-render     no camera frames (physics and timing only)\n"
      "  --no-shadows    the sun casts no shadows (renders about twice as fast)\n"
      "  --legged        legged mode: the effector commands drive the legs' servos and the\n"
      "                  body walks on its paws (also \"locomotion\": \"legged\" in a scenario)\n"
      "  --legged-walkcal TABLE  the Locomotion object's walk calibration (odometry, and the\n"
      "                  walk compensated) from a table hakobu walk measure --legged --out wrote\n"
      "  --seed S        noise seed (default 1): same seed, same run, same log\n"
      "  --duration S    simulated seconds (default: the scenario's)\n");
}

}  // namespace

static int runSim(int argc, char** argv) {
  if (cli::wantsHelp(argc, argv)) {
    usage();
    return 0;
  }
  std::string scenario_name, console_spec, tm, col, spec_path;
  sim::SimOptions o;
  double duration = -1;
  bool no_shadows = false;
  std::string legged_walkcal;
  std::string side_by_side, real_frame = std::string(HAKOBU_SHARED_DATA) + "/ers7/frames/frame3.yuv.png";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hakobu sim: %s needs a value\n", what);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") scenario_name = value("--scenario");
    else if (a == "--log") o.log_path = value("--log");
    else if (a == "--headless") {}
    else if (a == "--realtime") o.realtime = true;
    else if (a == "--no-render") o.render = false;
    else if (a == "--no-shadows") no_shadows = true;
    else if (a == "--legged") o.legged = true;
    else if (a == "--console") console_spec = value("--console");
    else if (a == "--seed") o.seed = std::strtoull(value("--seed").c_str(), nullptr, 10);
    else if (a == "--duration") duration = std::atof(value("--duration").c_str());
    else if (a == "--log-frames-every") o.log_frames_every = std::atoi(value("--log-frames-every").c_str());
    else if (a == "--walkcal") o.walkcal_dir = value("--walkcal");
    else if (a == "--legged-walkcal") legged_walkcal = value("--legged-walkcal");
    else if (a == "--tm") tm = value("--tm");
    else if (a == "--col") col = value("--col");
    else if (a == "--target-spec") spec_path = value("--target-spec");
    else if (a == "--side-by-side") side_by_side = value("--side-by-side");
    else if (a == "--real") real_frame = value("--real");
    else if (a == "--fit") {
      // The kinematic walk's response and error, fitted to walkcal.
      sim::WalkFit f = o.walkcal_dir.empty() ? sim::fitWalkcal(std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal")
                                             : sim::fitWalkcal(o.walkcal_dir);
      const char* axes[3] = {"forward mm/s", "strafe mm/s", "turn rad/s"};
      std::printf("walk response fitted to %s (%zu samples)\n", f.source.c_str(), f.samples);
      std::printf("%-13s %5s %22s %18s %10s %14s\n", "axis", "rows", "rms commanded-measured", "rms after the fit",
                  "max after", "sim error rms");
      for (int k = 0; k < 3; ++k)
        std::printf("%-13s %5zu %22.3f %18.3f %10.3f %14.3f\n", axes[k], f.report.rows[k],
                    f.report.rms_uncalibrated[k], f.report.rms_calibrated[k], f.report.max_calibrated[k], f.sigma[k]);
      return 0;
    } else if (a == "--list") {
      for (const auto& n : sim::scenarioNames()) {
        sim::Scenario s = sim::loadScenario(n);
        std::printf("%-14s %s\n", n.c_str(), s.description.c_str());
      }
      return 0;
    } else {
      std::fprintf(stderr, "hakobu sim: unknown argument '%s' (try --help)\n", a.c_str());
      return 2;
    }
  }
  if (scenario_name.empty()) {
    std::fprintf(stderr, "hakobu sim: --scenario NAME|FILE is required (try --list)\n");
    return 2;
  }
  try {
    sim::Scenario scenario = sim::loadScenario(scenario_name);
    if (duration > 0) scenario.duration_s = duration;
    if (no_shadows) scenario.world.light.shadows = false;
    o.scripted_console = console_spec.empty();
    if (!side_by_side.empty()) {
      // One rendered frame (the scenario's start) beside a real ERS-7 frame,
      // both shown through the same BT.601 view of their YUV.
      sim::WorldSpec spec = scenario.world;
      sim::RenderSize rs = sim::renderSizeFor(o.supersample);
      spec.render_width = rs.width;
      spec.render_height = rs.height;
      sim::World w(spec);
      double j[ers7::kNumJoints] = {scenario.head_rad[0], scenario.head_rad[1], scenario.head_rad[2]};
      for (int i = 0; i < 12; ++i) j[3 + i] = sim::kDefaultStanceRad[i];
      w.placeRobot(scenario.robot_start, j);
      w.step();
      sim::Camera cam(w, scenario.camera, o.seed, o.supersample);
      std::unique_ptr<msg::CameraFrame> f(new msg::CameraFrame());
      cam.capture(*f, 0, 0);
      imageio::YuvImage yuv;
      imageio::fromBands(f->data, yuv);
      imageio::RgbImage left = imageio::toRgb(yuv);
      imageio::RgbImage out;
      const int gap = 8;
      imageio::YuvImage real;
      std::string err;
      bool have_real = imageio::readYuvPng(real_frame, real, err);
      imageio::RgbImage right = have_real ? imageio::toRgb(real) : imageio::RgbImage();
      out.resize(left.width + (have_real ? gap + right.width : 0), std::max(left.height, have_real ? right.height : 0));
      for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
          std::uint8_t* p = out.at(x, y);
          p[0] = p[1] = p[2] = 255;
          const imageio::RgbImage* src = nullptr;
          int sx = x;
          if (x < left.width) src = &left;
          else if (have_real && x >= left.width + gap) { src = &right; sx = x - left.width - gap; }
          if (src && y < src->height) {
            const std::uint8_t* q = src->at(sx, y);
            p[0] = q[0]; p[1] = q[1]; p[2] = q[2];
          }
        }
      if (!imageio::writeRgbPng(side_by_side, out, err)) {
        std::fprintf(stderr, "hakobu sim: %s\n", err.c_str());
        return 1;
      }
      std::printf("%s: simulated frame (left)%s\n", side_by_side.c_str(),
                  have_real ? (" beside " + real_frame + " (right)").c_str() : " (no real frame found)");
      return 0;
    }
    sim::Simulation s(scenario, o);
    sim::StackOptions so;
    so.tm_path = tm;
    so.col_path = col;
    so.target_spec_json = scenario.target_spec_json;
    so.target_spec_path = spec_path;
    so.legged_walkcal_path = legged_walkcal;
    sim::Stack stack(so);
    stack.addTo(s);
    std::unique_ptr<console::ConsoleObject> console_obj;
    std::unique_ptr<host::TcpConsole> tcp;
    if (!console_spec.empty()) {
      console_obj.reset(new console::ConsoleObject());
      s.add(*console_obj);
      tcp.reset(new host::TcpConsole(console_obj->sessions()));
      std::string err;
      if (!tcp->listen(console_spec, &err)) {
        std::fprintf(stderr, "hakobu sim: --console %s: %s\n", console_spec.c_str(), err.c_str());
        return 1;
      }
      std::printf("console on %s (port %u)\n", console_spec.c_str(), tcp->port());
    }
    if (!scenario.drive.empty()) s.setWalkSource(nullptr);   // the scenario's script moves the body
    s.wire(std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG");
    s.start();
    auto cpu = [] {
      timespec t;
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
      return t.tv_sec + t.tv_nsec * 1e-9;
    };
    auto wall0 = std::chrono::steady_clock::now();
    double cpu0 = cpu();
    bool requested = false;
    while (s.timeS() < scenario.duration_s) {
      s.advance(0.1);
      if (tcp) tcp->poll(0);
      if (!requested && scenario.has_request && s.timeS() >= 0.5 && s.console()) {
        requested = true;
        if (!s.sendRequest(scenario.request)) std::fprintf(stderr, "hakobu sim: nobody took the request (no Cognition object in this build)\n");
      }
      if (requested && s.requestDone()) break;
    }
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    double cpu_s = cpu() - cpu0;
    s.finish();
    const sim::SimStats& st = s.stats();
    msg::GroundTruth g = s.truth();
    std::printf("scenario %s: %.1f s simulated in %.2f s wall (%.1fx real time), %.2f s CPU (%.1fx real time per CPU second)\n",
                scenario.name.c_str(), s.timeS(), wall, s.timeS() / std::max(wall, 1e-9), cpu_s,
                s.timeS() / std::max(cpu_s, 1e-9));
    std::printf("wall time in rendering %.2f s (%.2f ms per frame), in motion frames %.2f s\n", st.render_wall_s,
                st.camera_frames ? 1e3 * st.render_wall_s / st.camera_frames : 0.0, st.physics_wall_s);
    std::printf("frames: %llu motion, %llu sensor, %llu camera rendered, %llu dropped by faults\n",
                static_cast<unsigned long long>(st.motion_frames), static_cast<unsigned long long>(st.sensor_frames),
                static_cast<unsigned long long>(st.camera_frames), static_cast<unsigned long long>(st.camera_dropped));
    std::printf("robot  at x %.0f y %.0f mm, heading %.1f deg (true)\n", g.robot_x_mm, g.robot_y_mm,
                g.robot_theta_rad * 180 / M_PI);
    std::printf("box    at x %.0f y %.0f mm, heading %.1f deg (true; started at %.0f %.0f %.1f)\n", g.box_x_mm,
                g.box_y_mm, g.box_theta_rad * 180 / M_PI, scenario.world.box.x_mm, scenario.world.box.y_mm,
                scenario.world.box.theta_rad * 180 / M_PI);
    std::printf("contact with the box in %llu of %llu motion frames\n",
                static_cast<unsigned long long>(st.contact_frames), static_cast<unsigned long long>(st.motion_frames));
    std::printf("walk response: %s (%zu samples)\n", s.walkFit().source.c_str(), s.walkFit().samples);
    if (s.console()) {
      for (const auto& e : s.console()->events())
        std::printf("event: request %u result %u reason %u: %s\n", e.request_id, e.result, e.reason, e.text);
      if (scenario.has_request && !s.requestDone()) std::printf("the request did not end within %.0f s\n", scenario.duration_s);
    }
    if (!o.log_path.empty()) std::printf("log: %s\n", o.log_path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hakobu sim: %s\n", e.what());
    return 1;
  }
}

HAKOBU_COMMAND(sim, "run a scenario in the MuJoCo simulator (closed loop, logged)", runSim);
