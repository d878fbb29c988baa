// hakobu walk: the locomotion figures.  `calibrate` fits the walk
// calibration to the walkcal measurements and prints its residuals;
// `table` walks the walk engine through commands across its speed envelope
// and prints commanded versus achieved speeds (achieved measured from the
// legs: the body motion the stance paws' joint trajectories imply, feet
// assumed not to slip), joint speed use and clipping counts.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "control/leg_kinematics.h"
#include "control/odometry.h"
#include "control/walk_calibration.h"
#include "control/walk_engine.h"
#include "tools/cli/command.h"
#include "tools/sim/legged_drive.h"

namespace {

using namespace hakobu;
using namespace hakobu::control;

const char* const kWalkcalFiles[] = {"final3fs.txt", "final3bs.txt", "final3fr.txt",
                                     "final3br.txt", "final3sr.txt", "final3rr.txt"};

void usage() {
  std::printf(
      "usage: hakobu walk calibrate [--walkcal DIR] [--json]\n"
      "       hakobu walk table [--json | --json-out FILE] [--locus ellipse|rectangle]\n"
      "       hakobu walk measure --legged [--quick] [--out TABLE] [--json | --json-out FILE]\n"
      "                           [--command VX,VY,W] [--params FX,RX,Y,FH,RH,T,LIFT,DUTY[,PAWVY]] [--trace]\n"
      "                           [--walkcal TABLE]\n\n"
      "calibrate  fits control::WalkCalibration to DIR/final3*.txt (default\n"
      "           ../shared/data/ers7/walkcal) and prints per-axis and per-file residuals,\n"
      "           the fitted gains and the odometry noise fractions they imply.\n"
      "table      commanded versus achieved speed of the walk engine for commands across\n"
      "           its envelope (achieved from the legs' joint trajectories, no slip), the\n"
      "           fastest joint as a share of its speed limit, clip counts, and a sweep of a\n"
      "           9x9x9 grid over the whole envelope.\n"
      "measure    the walk engine in the simulator's legged mode: commanded versus achieved\n"
      "           body speed over a grid of commands (exit 3 if any misses 20 %%); --out writes\n"
      "           the measured speeds as a calibration table (walkcal format, all axes);\n"
      "           --command measures one command (mm/s, mm/s, rad/s) instead of the grid;\n"
      "           --params tries other gait parameters (paw x front/rear, paw y, heights mm,\n"
      "           period s, lift mm, duty, the paws' sideways speed limit mm/s); --trace prints the body pose per step on stderr;\n"
      "           --walkcal loads a table --out wrote and walks compensated by its fit (the\n"
      "           commands are then the speeds to achieve, as the Locomotion object does with a\n"
      "           calibration); the calibration's residuals are printed.\n"
      "           A row is within 20 %% when every commanded axis is reached to 20 %% and each\n"
      "           axis not commanded stays under 20 %% of the commanded ones (in units of the limits).\n");
}

bool readFile(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  *out = s.str();
  return true;
}

int calibrate(int argc, char** argv) {
  std::string dir = std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal";
  bool json = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--walkcal") && i + 1 < argc) dir = argv[++i];
    else if (!std::strcmp(argv[i], "--json")) json = true;
    else {
      std::fprintf(stderr, "hakobu walk calibrate: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  std::vector<WalkCalSample> samples(1024);
  std::size_t n = 0;
  std::size_t file_begin[7] = {};
  for (int f = 0; f < 6; ++f) {
    const std::string path = dir + "/" + kWalkcalFiles[f];
    std::string text;
    file_begin[f] = n;
    if (!readFile(path, &text)) {
      std::fprintf(stderr, "hakobu walk calibrate: %s: cannot read\n", path.c_str());
      return 1;
    }
    WalkCalError err;
    if (!parseWalkCal(text.data(), text.size(), path.c_str(), walkCalMeasuredAxes(kWalkcalFiles[f]),
                      samples.data(), samples.size(), &n, &err)) {
      std::fprintf(stderr, "hakobu walk calibrate: %s\n", err.text);
      return 1;
    }
  }
  file_begin[6] = n;
  WalkCalibration cal;
  WalkCalFitReport rep;
  if (!cal.fit(samples.data(), n, &rep)) {
    std::fprintf(stderr, "hakobu walk calibrate: %s: too few measurements per axis to fit\n", dir.c_str());
    return 1;
  }
  const OdometryNoise noise = noiseFromFit(rep);
  const char* axis[3] = {"forward mm/s", "strafe mm/s", "turn rad/s"};
  if (json) {
    std::printf("{\"samples\":%zu,\"rows\":[%zu,%zu,%zu],", n, rep.rows[0], rep.rows[1], rep.rows[2]);
    std::printf("\"rms_uncalibrated\":[%.4f,%.4f,%.5f],", rep.rms_uncalibrated[0], rep.rms_uncalibrated[1],
                rep.rms_uncalibrated[2]);
    std::printf("\"rms_calibrated\":[%.4f,%.4f,%.5f],", rep.rms_calibrated[0], rep.rms_calibrated[1],
                rep.rms_calibrated[2]);
    std::printf("\"max_calibrated\":[%.4f,%.4f,%.5f],", rep.max_calibrated[0], rep.max_calibrated[1],
                rep.max_calibrated[2]);
    std::printf("\"gains\":[");
    for (int a = 0; a < 3; ++a)
      std::printf("%s[%.5f,%.5f,%.5f,%.5f]", a ? "," : "", cal.gain(a, 0), cal.gain(a, 1), cal.gain(a, 2),
                  cal.gain(a, 3));
    std::printf("],\"odometry_noise\":{\"xy_per_mm\":%.4f,\"theta_per_rad\":%.4f}}\n", noise.xy_per_mm,
                noise.theta_per_rad);
    return 0;
  }
  std::printf("walk calibration fitted to %zu measurements in %s\n\n", n, dir.c_str());
  std::printf("%-14s %5s %16s %14s %12s\n", "axis", "rows", "rms commanded", "rms fitted", "max fitted");
  for (int a = 0; a < 3; ++a)
    std::printf("%-14s %5zu %16.4f %14.4f %12.4f\n", axis[a], rep.rows[a], rep.rms_uncalibrated[a],
                rep.rms_calibrated[a], rep.max_calibrated[a]);
  std::printf("\nper file (rms residual of the measured axes, fitted; commanded in brackets)\n");
  for (int f = 0; f < 6; ++f) {
    std::printf("  %-13s", kWalkcalFiles[f]);
    for (int a = 0; a < 3; ++a) {
      double s0 = 0, s1 = 0;
      int m = 0;
      for (std::size_t i = file_begin[f]; i < file_begin[f + 1]; ++i) {
        const WalkCalSample& s = samples[i];
        if (!(s.measured_mask & axisBit(static_cast<WalkAxis>(a)))) continue;
        const WalkVelocity p = cal.predict({s.commanded[0], s.commanded[1], s.commanded[2]});
        const double pr[3] = {p.vx_mm_s, p.vy_mm_s, p.omega_rad_s};
        s0 += std::pow(s.measured[a] - s.commanded[a], 2);
        s1 += std::pow(s.measured[a] - pr[a], 2);
        ++m;
      }
      if (m) std::printf("  %s %8.3f (%8.3f)", a == 0 ? "fwd" : (a == 1 ? "str" : "trn"), std::sqrt(s1 / m),
                         std::sqrt(s0 / m));
      else std::printf("  %s %8s %10s", a == 0 ? "fwd" : (a == 1 ? "str" : "trn"), "-", "");
    }
    std::printf("\n");
  }
  std::printf("\ngains (achieved = g0 max(vx,0) + g1 min(vx,0) + g2 vy + g3 omega)\n");
  for (int a = 0; a < 3; ++a)
    std::printf("  %-13s %8.4f %8.4f %8.4f %8.4f\n", axis[a], cal.gain(a, 0), cal.gain(a, 1), cal.gain(a, 2),
                cal.gain(a, 3));
  std::printf("\nodometry noise from the residuals: %.3f of the distance walked, %.3f of the angle turned\n",
              noise.xy_per_mm, noise.theta_per_rad);
  return 0;
}

struct Walked {
  WalkVelocity commanded, envelope, achieved;
  double max_speed_ratio = 0;
  WalkCounters counters;
  double us_per_frame = 0;
};

// Walks `cmd` from a stand for `seconds`, measuring the body velocity from
// the stance paws over the last `measure_s` seconds, then stops.
Walked walkOnce(const WalkParams& p, const WalkVelocity& cmd, double seconds, double measure_s) {
  WalkEngine e(p);
  Walked w;
  w.commanded = cmd;
  bool clipped = false;
  w.envelope = e.clipToEnvelope(cmd, &clipped);
  double q[ers7::kNumJoints] = {}, prev[ers7::kNumJoints];
  e.step(0, q);
  std::copy(q, q + ers7::kNumJoints, prev);
  Eigen::Vector3d paw_prev[ers7::kNumLegs];
  bool stance_prev[ers7::kNumLegs] = {};
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  const int frames = static_cast<int>(seconds / WalkEngine::kFrameS);
  const int measure_from = frames - static_cast<int>(measure_s / WalkEngine::kFrameS);
  const auto t0 = std::chrono::steady_clock::now();
  int stepped = 0;
  for (int i = 1; i <= frames + 150; ++i) {
    const std::uint64_t t = static_cast<std::uint64_t>(i) * ers7::kMotionFramePeriodUs;
    e.setCommand(i <= frames ? cmd : WalkVelocity{}, t);
    e.step(t, q);
    ++stepped;
    for (int j = ers7::kLFRotator; j < ers7::kNumJoints; ++j) {
      const double r = std::fabs(q[j] - prev[j]) / (ers7::kJoints[j].max_speed_rad_s * WalkEngine::kFrameS);
      w.max_speed_ratio = std::fmax(w.max_speed_ratio, r);
      prev[j] = q[j];
    }
    for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
      const ers7::Leg leg = static_cast<ers7::Leg>(l);
      const int j0 = ers7::legJoint(leg, 0);
      LegAngles a;
      a.rotator = q[j0];
      a.elevator = q[j0 + 1];
      a.knee = q[j0 + 2];
      const Eigen::Vector3d paw = pawInBody(leg, a);
      const bool stance = e.pawTarget(leg).z() == e.neutral(leg).z();
      if (i > measure_from && i <= frames && stance && stance_prev[l]) {
        const Eigen::Vector3d d = (paw - paw_prev[l]) / WalkEngine::kFrameS;
        const Eigen::Vector3d mid = 0.5 * (paw + paw_prev[l]);
        // paw velocity = -(v + omega x p): two equations per stance paw.
        const Eigen::Vector3d rx(-1, 0, mid.y()), ry(0, -1, -mid.x());
        ata += rx * rx.transpose() + ry * ry.transpose();
        atb += rx * d.x() + ry * d.y();
      }
      paw_prev[l] = paw;
      stance_prev[l] = stance;
    }
  }
  w.us_per_frame = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / stepped;
  const Eigen::Vector3d v = ata.ldlt().solve(atb);
  w.achieved = {v[0], v[1], v[2]};
  w.counters = e.counters();
  return w;
}

double pct(double achieved, double wanted) {
  return std::fabs(wanted) < 1e-9 ? 0.0 : 100.0 * (achieved - wanted) / wanted;
}

int table(int argc, char** argv) {
  bool json = false;
  const char* json_out = nullptr;
  WalkParams p;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--json-out") && i + 1 < argc) json_out = argv[++i];
    else if (!std::strcmp(argv[i], "--locus") && i + 1 < argc) {
      const std::string l = argv[++i];
      if (l == "rectangle") p.locus = WalkParams::kRectangle;
      else if (l != "ellipse") {
        std::fprintf(stderr, "hakobu walk table: --locus: '%s' is not ellipse or rectangle\n", l.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "hakobu walk table: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const WalkVelocity cmds[] = {{60, 0, 0},    {120, 0, 0},  {180, 0, 0},   {-90, 0, 0},   {-180, 0, 0},
                               {0, 70, 0},    {0, 140, 0},  {0, -140, 0},  {0, 0, 0.9},   {0, 0, -1.8},
                               {120, 60, 0},  {150, 0, 0.5}, {100, 0, -1.0}, {0, 100, 0.6}, {-100, -80, 0.4}};
  std::vector<Walked> rows;
  for (const WalkVelocity& c : cmds) rows.push_back(walkOnce(p, c, 3.0, 1.65));
  // The sweep: a 9x9x9 grid over the whole envelope (scaled into it).
  int grid = 0;
  double worst_speed = 0, worst_err = 0;
  std::uint32_t clips = 0;
  const int n = 9;
  for (int ix = 0; ix < n; ++ix)
    for (int iy = 0; iy < n; ++iy)
      for (int iw = 0; iw < n; ++iw) {
        const double f = 2.0 / (n - 1);
        const WalkVelocity c{(ix * f - 1) * ers7::kMaxForwardMmS, (iy * f - 1) * ers7::kMaxSidewaysMmS,
                             (iw * f - 1) * ers7::kMaxTurnRadS};
        const Walked w = walkOnce(p, c, 2.2, 1.1);
        ++grid;
        worst_speed = std::fmax(worst_speed, w.max_speed_ratio);
        const WalkCounters& k = w.counters;
        clips += k.clipped_strokes + k.ik_failures + k.clipped_joints + k.rate_limited;
        const double e = std::hypot(std::hypot(w.achieved.vx_mm_s - w.envelope.vx_mm_s,
                                               w.achieved.vy_mm_s - w.envelope.vy_mm_s),
                                    100 * (w.achieved.omega_rad_s - w.envelope.omega_rad_s));
        worst_err = std::fmax(worst_err, e);
      }
  double us = 0;
  for (const Walked& w : rows) us += w.us_per_frame;
  us /= rows.size();
  std::FILE* jf = json ? stdout : (json_out ? std::fopen(json_out, "w") : nullptr);
  if (json_out && !jf) {
    std::fprintf(stderr, "hakobu walk table: %s: cannot write\n", json_out);
    return 1;
  }
  if (jf) {
    std::fprintf(jf, "{\"locus\":\"%s\",\"table\":[", p.locus == WalkParams::kRectangle ? "rectangle" : "ellipse");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Walked& w = rows[i];
      std::fprintf(jf, "%s{\"commanded\":[%.1f,%.1f,%.3f],\"envelope\":[%.1f,%.1f,%.3f],\"achieved\":[%.1f,%.1f,%.3f],"
                  "\"max_joint_speed_pct\":%.1f,\"clipped\":%u}",
                  i ? "," : "", w.commanded.vx_mm_s, w.commanded.vy_mm_s, w.commanded.omega_rad_s,
                  w.envelope.vx_mm_s, w.envelope.vy_mm_s, w.envelope.omega_rad_s, w.achieved.vx_mm_s,
                  w.achieved.vy_mm_s, w.achieved.omega_rad_s, 100 * w.max_speed_ratio,
                  w.counters.clipped_strokes + w.counters.ik_failures + w.counters.clipped_joints +
                      w.counters.rate_limited);
    }
    std::fprintf(jf, "],\"sweep\":{\"commands\":%d,\"max_joint_speed_pct\":%.1f,\"clipped\":%u,"
                "\"worst_achieved_error\":%.3f},\"host_us_per_frame\":%.2f,\"frame_budget_pct\":%.4f}\n",
                grid, 100 * worst_speed, clips, worst_err, us, 100 * us / ers7::kMotionFramePeriodUs);
    if (jf != stdout) std::fclose(jf);
    if (json) return 0;
  }
  std::printf("walk engine (%s locus): commanded vs achieved (from the legs, feet not slipping)\n\n",
              p.locus == WalkParams::kRectangle ? "rectangle" : "half-ellipse");
  std::printf("%26s  %26s  %26s  %18s  %6s  %4s\n", "commanded (mm/s mm/s rad/s)", "envelope", "achieved",
              "error % of envelope", "joint%", "clip");
  for (const Walked& w : rows) {
    std::printf("%8.1f %8.1f %8.3f  %8.1f %8.1f %8.3f  %8.1f %8.1f %8.3f  %5.1f %5.1f %5.1f  %6.1f  %4u\n",
                w.commanded.vx_mm_s, w.commanded.vy_mm_s, w.commanded.omega_rad_s, w.envelope.vx_mm_s,
                w.envelope.vy_mm_s, w.envelope.omega_rad_s, w.achieved.vx_mm_s, w.achieved.vy_mm_s,
                w.achieved.omega_rad_s, pct(w.achieved.vx_mm_s, w.envelope.vx_mm_s),
                pct(w.achieved.vy_mm_s, w.envelope.vy_mm_s), pct(w.achieved.omega_rad_s, w.envelope.omega_rad_s),
                100 * w.max_speed_ratio,
                w.counters.clipped_strokes + w.counters.ik_failures + w.counters.clipped_joints +
                    w.counters.rate_limited);
  }
  std::printf("\nsweep: %d commands over the envelope (9x9x9 grid), fastest joint at %.1f %% of its speed limit,\n"
              "       %u clipped joint values, worst |achieved - envelope| %.3f (mm/s; turn x100 mm)\n",
              grid, 100 * worst_speed, clips, worst_err);
  std::printf("host time: %.2f us per motion frame (%.3f %% of the 8 ms frame)\n", us,
              100 * us / ers7::kMotionFramePeriodUs);
  return 0;
}

// ---- hakobu walk measure --legged -------------------------------------

const char* kAxisName[3] = {"forward", "sideways", "turn"};

// The grid: each axis alone at a third, two thirds and all of its limit,
// both ways, then combinations inside the envelope.
std::vector<WalkVelocity> measureGrid(bool quick) {
  std::vector<WalkVelocity> g;
  const double fx = ers7::kMaxForwardMmS, fy = ers7::kMaxSidewaysMmS, fw = ers7::kMaxTurnRadS;
  const double steps[3] = {1.0 / 3, 2.0 / 3, 1.0};
  for (double k : steps) {
    if (quick && k < 0.5) continue;
    for (double sgn : {1.0, -1.0}) g.push_back({sgn * k * fx, 0, 0});
  }
  for (double k : steps) {
    if (quick && k < 0.5) continue;
    for (double sgn : {1.0, -1.0}) g.push_back({0, sgn * k * fy, 0});
  }
  for (double k : steps) {
    if (quick && k < 0.5) continue;
    for (double sgn : {1.0, -1.0}) g.push_back({0, 0, sgn * k * fw});
  }
  if (!quick) {
    g.push_back({120, 60, 0});
    g.push_back({-100, -60, 0});
    g.push_back({120, 0, 0.8});
    g.push_back({-90, 0, -0.6});
    g.push_back({0, 90, 0.8});
    g.push_back({90, -60, -0.5});
  }
  return g;
}

int measure(int argc, char** argv) {
  bool legged = false, quick = false, json = false, trace = false;
  std::string out_table, json_out, command, params, walkcal;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--legged") legged = true;
    else if (a == "--quick") quick = true;
    else if (a == "--json") json = true;
    else if (a == "--out" && i + 1 < argc) out_table = argv[++i];
    else if (a == "--json-out" && i + 1 < argc) json_out = argv[++i];
    else if (a == "--command" && i + 1 < argc) command = argv[++i];
    else if (a == "--params" && i + 1 < argc) params = argv[++i];
    else if (a == "--trace") trace = true;
    else if (a == "--walkcal" && i + 1 < argc) walkcal = argv[++i];
    else {
      std::fprintf(stderr, "hakobu walk measure: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (!legged) {
    std::fprintf(stderr, "hakobu walk measure: only --legged is implemented (the MuJoCo legged mode); "
                         "for the legs-only figures use hakobu walk table\n");
    return 2;
  }
  std::vector<WalkVelocity> grid = measureGrid(quick);
  if (!command.empty()) {
    WalkVelocity v;
    char tail = 0;
    if (std::sscanf(command.c_str(), "%lf,%lf,%lf%c", &v.vx_mm_s, &v.vy_mm_s, &v.omega_rad_s, &tail) != 3) {
      std::fprintf(stderr, "hakobu walk measure: --command needs VX,VY,W (mm/s, mm/s, rad/s), not '%s'\n",
                   command.c_str());
      return 2;
    }
    grid.assign(1, v);
  }
  sim::MeasureOptions mo;
  if (trace) mo.trace = stderr;
  WalkParams wp;
  if (!params.empty()) {
    char tail = 0;
    const int got = std::sscanf(params.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf%c", &wp.front_x_mm, &wp.rear_x_mm,
                                &wp.paw_y_mm, &wp.front_height_mm, &wp.rear_height_mm, &wp.period_s, &wp.lift_mm,
                                &wp.duty, &wp.max_paw_speed_y_mm_s, &tail);
    if (got != 8 && got != 9) {
      std::fprintf(stderr,
                   "hakobu walk measure: --params needs eight or nine numbers FX,RX,Y,FH,RH,T,LIFT,DUTY[,PAWVY], "
                   "not '%s'\n",
                   params.c_str());
      return 2;
    }
  }
  WalkCalibration cal;
  WalkCalFitReport cal_rep;
  if (!walkcal.empty()) {
    try {
      cal = sim::loadLeggedCalibration(walkcal, &cal_rep);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hakobu walk measure: --walkcal: %s\n", e.what());
      return 1;
    }
    mo.calibration = &cal;
  }
  const std::vector<sim::LeggedMeasurement> rows = sim::measureLegged(grid, mo, wp);
  double sim_s = 0, cpu_s = 0;
  int within = 0, judged = 0, falls = 0;
  for (const auto& m : rows) {
    sim_s += m.sim_s;
    cpu_s += m.cpu_s;
    falls += m.fell;
  }
  // A row is within 20 % when every commanded axis (non-zero in the
  // envelope) is reached to 20 % of its value, and the axes not commanded
  // stay below 20 % of the largest commanded one in units of the limits
  // (walking straight must not turn).  worst: the largest of those errors
  // as a share of what was allowed, times 20 %.
  // Against the envelope (what the walk was able to be asked), or, with
  // against_command, against the command itself (clipping counts as error).
  auto rowErr = [](const sim::LeggedMeasurement& m, bool against_command) {
    const double c[3] = {m.commanded.vx_mm_s, m.commanded.vy_mm_s, m.commanded.omega_rad_s};
    const double env[3] = {m.envelope.vx_mm_s, m.envelope.vy_mm_s, m.envelope.omega_rad_s};
    const double* e = against_command ? c : env;
    const double a[3] = {m.achieved.vx_mm_s, m.achieved.vy_mm_s, m.achieved.omega_rad_s};
    const double lim[3] = {ers7::kMaxForwardMmS, ers7::kMaxSidewaysMmS, ers7::kMaxTurnRadS};
    double w = 0, largest = 0;
    for (int k = 0; k < 3; ++k) largest = std::fmax(largest, std::fabs(e[k]) / lim[k]);
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(c[k]) > 1e-9 && std::fabs(e[k]) > 1e-9) w = std::fmax(w, std::fabs(a[k] - e[k]) / std::fabs(e[k]));
      else if (largest > 0) w = std::fmax(w, std::fabs(a[k]) / lim[k] / largest);
    }
    return w;
  };
  auto rowOk = [&rowErr](const sim::LeggedMeasurement& m, double* worst) {
    *worst = rowErr(m, false);
    return *worst <= 0.2 && !m.fell;
  };
  int within_command = 0;
  for (const auto& m : rows) within_command += rowErr(m, true) <= 0.2 && !m.fell;
  if (!json) {
    std::printf("walk engine in the simulator's legged mode: commanded vs achieved (body pose, steady state;\n"
                "%.1f s settling, %.1f s measured per command)\n", mo.settle_s, mo.measure_s);
    if (mo.calibration)
      std::printf("compensated by the calibration fitted to %s (%zu rows; rms residual %.2f mm/s, %.2f mm/s,\n"
                  "%.4f rad/s; uncalibrated %.2f, %.2f, %.4f): commanded = the speed to achieve,\n"
                  "envelope = the part of it the walk can achieve\n",
                  walkcal.c_str(), cal_rep.rows[0], cal_rep.rms_calibrated[0], cal_rep.rms_calibrated[1],
                  cal_rep.rms_calibrated[2], cal_rep.rms_uncalibrated[0], cal_rep.rms_uncalibrated[1],
                  cal_rep.rms_uncalibrated[2]);
    std::printf("\n");
    std::printf("%-27s  %-27s  %-27s  %-20s  %s\n", "commanded (mm/s mm/s rad/s)", "envelope", "achieved",
                "achieved/envelope %", "ok");
  }
  for (const auto& m : rows) {
    double worst = 0;
    const bool ok = rowOk(m, &worst);
    ++judged;
    within += ok;
    if (json) continue;
    auto ratio = [](double a, double e, double c) -> std::string {
      if (std::fabs(e) < 1e-9 || std::fabs(c) < 1e-9) return "    -";
      char b[16];
      std::snprintf(b, sizeof b, "%5.0f", 100 * a / e);
      return b;
    };
    std::printf("%8.1f %8.1f %8.3f   %8.1f %8.1f %8.3f   %8.1f %8.1f %8.3f   %s %s %s   %s%s\n",
                m.commanded.vx_mm_s, m.commanded.vy_mm_s, m.commanded.omega_rad_s, m.envelope.vx_mm_s,
                m.envelope.vy_mm_s, m.envelope.omega_rad_s, m.achieved.vx_mm_s, m.achieved.vy_mm_s,
                m.achieved.omega_rad_s, ratio(m.achieved.vx_mm_s, m.envelope.vx_mm_s, m.commanded.vx_mm_s).c_str(),
                ratio(m.achieved.vy_mm_s, m.envelope.vy_mm_s, m.commanded.vy_mm_s).c_str(),
                ratio(m.achieved.omega_rad_s, m.envelope.omega_rad_s, m.commanded.omega_rad_s).c_str(),
                ok ? "yes" : "NO",
                m.fell ? ("  fell: " + m.fall).c_str() : "");
  }
  const double speed = sim_s / std::fmax(cpu_s, 1e-9);
  if (!json) {
    std::printf("\n%d of %d commands within 20 %% on every commanded axis; %d fell\n", within, judged, falls);
    std::printf("%d of %d within 20 %% of the command itself (the envelope's clipping counted as error)\n",
                within_command, judged);
    std::printf("legged mode ran %.1f simulated s in %.2f CPU s: %.0fx real time per CPU second\n", sim_s, cpu_s, speed);
  }
  if (!out_table.empty()) {
    std::string err;
    if (!sim::writeLeggedCalibrationTable(out_table, rows, &err)) {
      std::fprintf(stderr, "hakobu walk measure: %s\n", err.c_str());
      return 1;
    }
    if (!json) std::printf("calibration table: %s\n", out_table.c_str());
  }
  std::FILE* jf = json ? stdout : (json_out.empty() ? nullptr : std::fopen(json_out.c_str(), "w"));
  if (!json_out.empty() && !jf) {
    std::fprintf(stderr, "hakobu walk measure: %s: cannot write\n", json_out.c_str());
    return 1;
  }
  if (jf) {
    std::fprintf(jf, "{\"rows\":[");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& m = rows[i];
      double worst = 0;
      const bool ok = rowOk(m, &worst);
      std::fprintf(jf, "%s{\"commanded\":[%.1f,%.1f,%.3f],\"envelope\":[%.1f,%.1f,%.3f],\"achieved\":[%.1f,%.1f,%.3f],"
                   "\"worst_error_pct\":%.1f,\"within_20pct\":%s,\"fell\":%s,\"clipped\":[%u,%u,%u,%u]}",
                   i ? "," : "", m.commanded.vx_mm_s, m.commanded.vy_mm_s, m.commanded.omega_rad_s, m.envelope.vx_mm_s,
                   m.envelope.vy_mm_s, m.envelope.omega_rad_s, m.achieved.vx_mm_s, m.achieved.vy_mm_s,
                   m.achieved.omega_rad_s, 100 * worst, ok ? "true" : "false", m.fell ? "true" : "false",
                   m.counters.clipped_strokes, m.counters.ik_failures, m.counters.clipped_joints, m.counters.rate_limited);
    }
    std::fprintf(jf, "],\"within\":%d,\"commands\":%d,\"falls\":%d,\"sim_s\":%.2f,\"cpu_s\":%.3f,"
                 "\"sim_s_per_cpu_s\":%.1f,\"compensated\":%s,\"within_command\":%d}\n", within, judged, falls, sim_s,
                 cpu_s, speed,
                 mo.calibration ? "true" : "false", within_command);
    if (jf != stdout) std::fclose(jf);
  }
  (void)kAxisName;
  return within == judged ? 0 : 3;
}

int runWalk(int argc, char** argv) {
  if (argc < 2 || hakobu::cli::wantsHelp(argc, argv)) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  if (sub == "calibrate") return calibrate(argc, argv);
  if (sub == "table") return table(argc, argv);
  if (sub == "measure") return measure(argc, argv);
  std::fprintf(stderr, "hakobu walk: unknown subcommand '%s' (calibrate, table)\n", sub.c_str());
  return 2;
}

}  // namespace

HAKOBU_COMMAND(walk, "walk calibration residuals and the walk engine's commanded-vs-achieved table", runWalk);
