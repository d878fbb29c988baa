// The head camera: renders the MuJoCo scene offscreen on the CPU (OSMesa),
// wider than the real field of view and finer than 208x160, remaps it
// through the ERS-7's calibrated intrinsics and lens distortion, applies what
// the real camera does (white balance and exposure, vignetting and colour
// shift toward the corners, sensor noise) and writes a msg::CameraFrame in
// the robot's band layout (Y, Cr, Cb, Y_LH, Y_HL, Y_HH per row).  The Y
// sub-bands are real: each pixel's four sensor elements (the 416x320 grid)
// are sampled from the render and combined as the ERS-7 does (Y_LL their
// mean; LH, HL, HH their Haar differences / 4 + 128), so 416x320 Y can be
// rebuilt from them.  The last row carries the frame counter (ERS7.md).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "firmware/msg/CameraFrame.h"
#include "tools/sim/world.h"

namespace hakobu::sim {

// Defaults toward the real frames in ../shared/data/ers7/frames (docs/sim.md):
// there carpet Y noise is 3-4 (texture included; 1.2 on a flat wall), chroma
// 2.3-3.1; the carpet in a bottom corner is 0.72 as bright as at the bottom
// middle, with Cb +13 and Cr +6 (the simulator stays milder: see docs/sim.md).
struct CameraEffects {
  double noise_y = 2.5;          // sensor noise, 1-sigma (Y levels; each Y sub-band too)
  double noise_c = 2.5;          // (chroma levels)
  double vignetting = 0.45;      // fraction of brightness lost at the image corners
  double corner_cr = 6.0;        // chroma shift at the corners (levels)
  double corner_cb = 12.0;
  double exposure = 1.0;         // overall gain
  double wb_r = 1.0, wb_g = 1.0, wb_b = 1.0;   // white balance gains
  static CameraEffects none() {
    CameraEffects e;
    e.noise_y = e.noise_c = e.vignetting = e.corner_cr = e.corner_cb = 0.0;
    return e;
  }
};

// The offscreen buffer size a camera at this supersampling needs (px).
struct RenderSize {
  int width, height;
  double focal_px;
};
RenderSize renderSizeFor(double supersample);

class Camera {
 public:
  // `world` must have been built with spec.render_width/height >= the size
  // renderSizeFor(supersample) gives.  One OSMesa context per camera.
  Camera(World& world, const CameraEffects& fx, std::uint64_t seed, double supersample = 1.5, int samples_per_axis = 1);
  ~Camera();
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  // Renders the world as it is now.  RGB 0..255 at 208x160, top row first,
  // before the camera effects (tests use it).
  const std::vector<std::uint8_t>& renderRgb();
  // Renders, applies the effects and converts to the band layout.
  void capture(msg::CameraFrame& out, std::uint32_t frame_number, std::uint64_t timestamp_us);
  void setEffects(const CameraEffects& fx) { fx_ = fx; }
  // CPU seconds spent so far: MuJoCo/OSMesa rendering and read-back, and the
  // remap with the camera effects.
  double renderCpuS() const { return render_cpu_s_; }
  double remapCpuS() const { return remap_cpu_s_; }

 private:
  void render();   // the scene into the read-back buffer
  struct Impl;
  std::unique_ptr<Impl> impl_;
  World& world_;
  CameraEffects fx_;
  std::uint64_t rng_;
  std::vector<std::uint8_t> rgb_;    // 208x160x3 after remap
  double render_cpu_s_ = 0, remap_cpu_s_ = 0;
};

// Sony's conversion (ERS7.md): R = Y + Cr', G = Y - 0.51 Cr' - 0.19 Cb', B = Y + Cb'.
void rgbToYcrcb(double r, double g, double b, double& y, double& cr, double& cb);
void ycrcbToRgb(double y, double cr, double cb, double& r, double& g, double& b);

}  // namespace hakobu::sim
