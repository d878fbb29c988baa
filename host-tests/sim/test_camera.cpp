// The simulated head camera against the project's camera model and the real
// colour table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>

#include "control/head_kinematics.h"
#include "tools/sim/camera.h"
#include "tools/sim/colour_table.h"
#include "tools/sim/mjcf.h"
#include "tools/sim/robot_geometry.h"
#include "tools/sim/simulation.h"
#include "vision/camera_model.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {

WorldSpec specFor(double supersample) {
  WorldSpec s;
  RenderSize r = renderSizeFor(supersample);
  s.render_width = r.width;
  s.render_height = r.height;
  return s;
}

void stand(World& w, double tilt, double pan, double nod) {
  double j[ers7::kNumJoints] = {tilt, pan, nod};
  for (int i = 0; i < 12; ++i) j[3 + i] = kDefaultStanceRad[i];
  w.placeRobot(PlanePose{0, 0, 0}, j);
  w.step();
}

// The project's own projection: the world point into the body frame, then
// vision::CameraModel with the camera pose from control::bodyFromCamera for
// the robot's head joint angles (not the simulator's rendering camera).
Eigen::Vector2d project(const World& w, const Eigen::Vector3d& p_world) {
  static const vision::CameraModel model;
  const double* j = w.joints();
  const Eigen::Isometry3d body_from_camera =
      control::bodyFromCamera(control::HeadAngles{j[ers7::kHeadTilt], j[ers7::kHeadPan], j[ers7::kHeadNod]});
  Eigen::Vector2d uv(-1e9, -1e9);
  EXPECT_EQ(model.pointToImage(body_from_camera, w.bodyInWorld().inverse() * p_world, &uv),
            vision::ProjectStatus::kOk);
  return uv;
}

// The world direction of the viewing ray through image point (u, v).
Eigen::Vector3d rayAt(const World& w, double u, double v) {
  static const vision::CameraModel model;
  const double* j = w.joints();
  const Eigen::Isometry3d world_from_camera =
      w.bodyInWorld() *
      control::bodyFromCamera(control::HeadAngles{j[ers7::kHeadTilt], j[ers7::kHeadPan], j[ers7::kHeadNod]});
  Eigen::Vector3d ray_cam = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(model.imageToRay({u, v}, &ray_cam));
  return world_from_camera.linear() * ray_cam;
}

// The floor point seen at pixel (u, v).
Eigen::Vector3d floorAt(const World& w, double u, double v) {
  Eigen::Isometry3d cam = w.cameraInWorld();
  Eigen::Vector3d ray = rayAt(w, u, v);
  double t = -cam.translation().z() / ray.z();
  return cam.translation() + t * ray;
}

}  // namespace

// GIVEN red marker spheres at known world points all over the field of view
// WHEN the simulator renders them without camera effects
// THEN each blob's centroid is within 1 px of the camera model's projection.
TEST(SimCamera, MarkersLandWhereTheCameraModelProjectsThem) {
  const double ss = SimOptions().supersample;   // the simulator's own render scale
  WorldSpec spec = specFor(ss);
  spec.has_box = false;
  spec.light.shadows = false;
  struct Pose { double tilt, pan, nod; } poses[] = {{-0.35, 0.0, 0.0}, {-0.6, 0.5, 0.2}, {-0.2, -0.7, -0.1}};
  // Marker positions relative to the camera ray grid, filled per pose.
  for (const Pose& pose : poses) {
    // Choose marker points by back-projecting a grid of pixels to 500-700 mm.
    WorldSpec s = spec;
    World probe(s);
    stand(probe, pose.tilt, pose.pan, pose.nod);
    Eigen::Isometry3d cam = probe.cameraInWorld();
    std::vector<Eigen::Vector3d> points;
    for (double u : {18.0, 104.0, 190.0})
      for (double v : {16.0, 80.0, 144.0}) {
        double depth = 500 + 25 * points.size();   // along the ray (mm)
        Eigen::Vector3d ray = rayAt(probe, u, v);    // unit, world frame
        double z0 = cam.translation().z();
        if (z0 + ray.z() * depth < 40) depth = (40 - z0) / ray.z();   // stay above the floor
        points.push_back(cam.translation() + depth * ray);
      }
    for (const auto& p : points) s.markers.push_back({p.x(), p.y(), p.z(), 6.0, {1.0, 0.0, 0.0}});
    World w(s);
    stand(w, pose.tilt, pose.pan, pose.nod);
    Camera camera(w, CameraEffects::none(), 1, ss);
    const std::vector<std::uint8_t>& rgb = camera.renderRgb();
    for (const auto& p : points) {
      Eigen::Vector2d expect = project(w, p);
      double sx = 0, sy = 0, sw = 0;
      for (int y = 0; y < ers7::kImageHeight; ++y)
        for (int x = 0; x < ers7::kImageWidth; ++x) {
          if (std::abs(x + 0.5 - expect.x()) > 8 || std::abs(y + 0.5 - expect.y()) > 8) continue;
          const std::uint8_t* px = &rgb[(static_cast<std::size_t>(y) * ers7::kImageWidth + x) * 3];
          // Coverage, not brightness: the sun lights the spheres from above.
          double redness = std::min(1.0, std::max(0.0, (px[0] - 0.5 * (px[1] + px[2])) / 40.0));
          sx += redness * (x + 0.5);
          sy += redness * (y + 0.5);
          sw += redness;
        }
      ASSERT_GT(sw, 0) << "marker not rendered near " << expect.transpose();
      if (getenv("HAKOBU_TEST_VERBOSE")) printf("marker at %6.1f %6.1f: error %+.2f %+.2f px\n", expect.x(), expect.y(), sx / sw - expect.x(), sy / sw - expect.y());
      EXPECT_NEAR(sx / sw, expect.x(), 1.0) << "pose " << pose.tilt << " " << pose.pan << " " << pose.nod;
      EXPECT_NEAR(sy / sw, expect.y(), 1.0) << "pose " << pose.tilt << " " << pose.pan << " " << pose.nod;
    }
  }
}

// The tape, carpet and box colours land in their classes of the real table.
TEST(SimCamera, RenderedColoursSegmentWithTheRealColourTable) {
  const std::string tm = std::string(HAKOBU_SHARED_DATA) + "/ers7/7general.tm";
  const std::string col = std::string(HAKOBU_SHARED_DATA) + "/ers7/default.col";
  if (!std::ifstream(tm) || !std::ifstream(col)) GTEST_SKIP() << "no real colour table at " << tm;
  ColourTable table = ColourTable::load(tm, col);
  WorldSpec spec = specFor(1.5);
  spec.box.x_mm = 420;
  spec.box.y_mm = 0;
  spec.box.theta_rad = ers7::kPi;   // front line toward the robot
  World w(spec);
  stand(w, -0.6, 0.0, 0.3);
  Camera camera(w, CameraEffects(), 7, 1.5);
  static msg::CameraFrame f;
  camera.capture(f, 0, 0);
  const double top = spec.box.height_mm + kTapeThicknessMm, lx = 100 - 5 - 10;
  struct Probe { const char* what; Eigen::Vector3d p; const char* cls; } probes[] = {
      {"front line", {420 - lx, 0, top}, "pink"},
      {"back line", {420 + lx, 0, top}, "blue"},
      {"side line", {420, 75, top + kSideTapeRaiseMm}, "yellow"},
      {"carpet left", floorAt(w, 14, 30), "green"},
      {"carpet right", floorAt(w, 194, 30), "green"},
      {"box top", {420 - 40, -60, spec.box.height_mm}, "unsaturated"},
  };
  for (const auto& pr : probes) {
    Eigen::Vector2d px = project(w, pr.p);
    int u = static_cast<int>(px.x()), v = static_cast<int>(px.y());
    ASSERT_TRUE(u >= 1 && v >= 1 && u < 207 && v < 159) << pr.what << " out of view at " << px.transpose();
    int hits = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int x = u + dx, y = v + dy;
        int c = table.classify(f.band(ers7::kBandY, y)[x], f.band(ers7::kBandCb, y)[x], f.band(ers7::kBandCr, y)[x]);
        hits += c == table.classIndex(pr.cls);
      }
    EXPECT_GE(hits, 8) << pr.what << " should be " << pr.cls << ": Y " << int(f.band(ers7::kBandY, v)[u]) << " Cb " << int(f.band(ers7::kBandCb, v)[u]) << " Cr " << int(f.band(ers7::kBandCr, v)[u]);
  }
}

// GIVEN the box with its tape lines close in front of the camera, no noise
// WHEN a frame is captured
// THEN the Y sub-bands carry the detail of the 416x320 sensor elements as the
// ERS-7 does: Y_LH (bottom minus top) follows the vertical and Y_HL (right
// minus left) the horizontal Y gradient, at a quarter of it for a ramp,
// with the right sign; flat areas stay at 128; and 416x320 Y rebuilt with
// Sony's formula (LL + LH + HL + HH and so on) averages back to Y_LL.
TEST(SimCamera, HighPassSubBandsCarryTheSensorElementsDetail) {
  WorldSpec spec = specFor(SimOptions().supersample);
  spec.box.x_mm = 420;
  spec.box.y_mm = 0;
  spec.box.theta_rad = ers7::kPi;
  World w(spec);
  stand(w, -0.6, 0.0, 0.3);
  Camera camera(w, CameraEffects::none(), 7, SimOptions().supersample);
  static msg::CameraFrame f;
  camera.capture(f, 0, 0);
  auto Y = [&](int b, int x, int y) { return static_cast<double>(f.band(b, y)[x]); };
  struct Fit { double sxy = 0, sxx = 0, syy = 0; int n = 0; } fit[2];   // 0: LH vs d/dy, 1: HL vs d/dx
  int flat = 0, flat_off = 0;
  for (int y = 2; y < ers7::kImageHeight - 3; ++y)
    for (int x = 2; x < ers7::kImageWidth - 2; ++x) {
      const double gy = (Y(ers7::kBandY, x, y + 1) - Y(ers7::kBandY, x, y - 1)) / 2;
      const double gx = (Y(ers7::kBandY, x + 1, y) - Y(ers7::kBandY, x - 1, y)) / 2;
      const double lh = Y(ers7::kBandYLH, x, y) - 128, hl = Y(ers7::kBandYHL, x, y) - 128;
      if (std::abs(gy) > 4) { fit[0].sxy += gy * lh; fit[0].sxx += gy * gy; fit[0].syy += lh * lh; ++fit[0].n; }
      if (std::abs(gx) > 4) { fit[1].sxy += gx * hl; fit[1].sxx += gx * gx; fit[1].syy += hl * hl; ++fit[1].n; }
      bool quiet = true;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) quiet = quiet && std::abs(Y(ers7::kBandY, x + dx, y + dy) - Y(ers7::kBandY, x, y)) <= 1;
      if (quiet) {
        ++flat;
        for (int b : {ers7::kBandYLH, ers7::kBandYHL, ers7::kBandYHH}) flat_off += std::abs(Y(b, x, y) - 128) > 1;
      }
    }
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(fit[k].n, 200) << "too few edges in view";
    const double corr = fit[k].sxy / std::sqrt(fit[k].sxx * fit[k].syy + 1e-9), slope = fit[k].sxy / fit[k].sxx;
    EXPECT_GT(corr, 0.6) << (k ? "Y_HL against d/dx" : "Y_LH against d/dy");
    EXPECT_GT(slope, 0.1) << (k ? "Y_HL" : "Y_LH");
    EXPECT_LT(slope, 0.4) << (k ? "Y_HL" : "Y_LH");
  }
  ASSERT_GT(flat, 2000);
  EXPECT_LT(flat_off, flat / 50) << "sub-bands not flat where the picture is";
  // Sony's reconstruction of the full-resolution Y.
  int off = 0;
  for (int y = 0; y < ers7::kImageHeight - 1; ++y)
    for (int x = 0; x < ers7::kImageWidth; ++x) {
      const int ll = f.band(ers7::kBandY, y)[x], lh = f.band(ers7::kBandYLH, y)[x] - 128,
                hl = f.band(ers7::kBandYHL, y)[x] - 128, hh = f.band(ers7::kBandYHH, y)[x] - 128;
      const int p11 = ll + lh + hl + hh, p01 = 2 * (ll + lh) - p11, p10 = 2 * (ll + hl) - p11, p00 = 2 * (ll + hh) - p11;
      off += std::abs((p00 + p01 + p10 + p11) / 4.0 - ll) > 1.0;
    }
  EXPECT_EQ(off, 0);
}

// The last row carries the frame counter (ERS7.md): the row above repeated,
// as in the recorded real frames, with the frame number in its first four
// Y bytes (little-endian).
TEST(SimCamera, LastRowCarriesTheFrameCounter) {
  World w(specFor(1.0));
  stand(w, -0.4, 0, 0);
  Camera camera(w, CameraEffects(), 3, 1.0);
  static msg::CameraFrame f;
  camera.capture(f, 0x01020304u, 0);
  const int last = ers7::kImageHeight - 1;
  EXPECT_EQ(f.band(ers7::kBandY, last)[0], 0x04);
  EXPECT_EQ(f.band(ers7::kBandY, last)[3], 0x01);
  EXPECT_EQ(0, std::memcmp(f.band(ers7::kBandY, last) + 4, f.band(ers7::kBandY, last - 1) + 4, ers7::kRowStride - 4));
  EXPECT_NE(0, std::memcmp(f.band(ers7::kBandY, last - 1), f.band(ers7::kBandY, last - 2), ers7::kRowStride))
      << "the rows above are the picture (noise differs)";
}

TEST(SimCamera, SameSeedSameFrameOtherSeedOtherNoise) {
  WorldSpec spec = specFor(1.0);
  World w(spec);
  stand(w, -0.4, 0, 0);
  Camera a(w, CameraEffects(), 3, 1.0), b(w, CameraEffects(), 3, 1.0), c(w, CameraEffects(), 4, 1.0);
  static msg::CameraFrame fa, fb, fc;
  a.capture(fa, 1, 0);
  b.capture(fb, 1, 0);
  c.capture(fc, 1, 0);
  EXPECT_EQ(0, std::memcmp(fa.data, fb.data, sizeof fa.data));
  EXPECT_NE(0, std::memcmp(fa.data, fc.data, sizeof fa.data));
}

TEST(SimCamera, YcrcbConversionInvertsSonysFormula) {
  double y, cr, cb, r, g, b;
  rgbToYcrcb(200, 80, 40, y, cr, cb);
  ycrcbToRgb(y, cr, cb, r, g, b);
  EXPECT_NEAR(r, 200, 0.01);
  EXPECT_NEAR(g, 80, 0.01);
  EXPECT_NEAR(b, 40, 0.01);
}

// Mesa's OSMesa keeps per-buffer state it never frees; those are not ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa\n"; }
