#include "tools/sim/camera.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>

#include "tools/sim/robot_geometry.h"

namespace hakobu::sim {
namespace {

constexpr int kW = ers7::kImageWidth, kH = ers7::kImageHeight;

// The undistorted normalised coordinates seen at image point uv, through the
// project's camera model (vision::CameraModel).
Eigen::Vector2d pixelToNormalised(const Eigen::Vector2d& uv) {
  Eigen::Vector2d n;
  if (!cameraModel().imageToNormalized(uv, &n))
    throw std::runtime_error("sim camera: the camera model cannot undistort image point (" +
                             std::to_string(uv.x()) + ", " + std::to_string(uv.y()) + ")");
  return n;
}

// Normalised coordinates reached by the image border, with a margin.
void borderExtent(double& max_x, double& max_y) {
  max_x = 0;
  max_y = 0;
  for (int i = 0; i <= kW; ++i) {
    for (double v : {0.0, static_cast<double>(kH)}) {
      Eigen::Vector2d n = pixelToNormalised({static_cast<double>(i), v});
      max_x = std::max(max_x, std::abs(n.x()));
      max_y = std::max(max_y, std::abs(n.y()));
    }
  }
  for (int j = 0; j <= kH; ++j) {
    for (double u : {0.0, static_cast<double>(kW)}) {
      Eigen::Vector2d n = pixelToNormalised({u, static_cast<double>(j)});
      max_x = std::max(max_x, std::abs(n.x()));
      max_y = std::max(max_y, std::abs(n.y()));
    }
  }
  max_x *= 1.03;
  max_y *= 1.03;
}

double threadCpuS() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + t.tv_nsec * 1e-9;
}

inline std::uint8_t clamp8(double v) {
  return static_cast<std::uint8_t>(v <= 0 ? 0 : v >= 255 ? 255 : static_cast<int>(v + 0.5));
}

// A table of standard-normal samples; frames index it with a fast generator.
const std::vector<float>& gaussTable() {
  static const std::vector<float> t = [] {
    std::vector<float> v(1 << 16);
    std::uint64_t s = 0x9E3779B97F4A7C15ull;
    auto uni = [&s] {
      s ^= s << 13; s ^= s >> 7; s ^= s << 17;
      return (static_cast<double>(s >> 11) + 0.5) / 9007199254740992.0;
    };
    for (std::size_t i = 0; i < v.size(); i += 2) {
      double u1 = uni(), u2 = uni();
      double r = std::sqrt(-2.0 * std::log(u1));
      v[i] = static_cast<float>(r * std::cos(2 * ers7::kPi * u2));
      v[i + 1] = static_cast<float>(r * std::sin(2 * ers7::kPi * u2));
    }
    return v;
  }();
  return t;
}

}  // namespace

void rgbToYcrcb(double r, double g, double b, double& y, double& cr, double& cb) {
  y = 0.3 * r + 0.588235 * g + 0.111765 * b;   // (0.51 R + G + 0.19 B) / 1.7
  cr = r - y + 128.0;
  cb = b - y + 128.0;
}

void ycrcbToRgb(double y, double cr, double cb, double& r, double& g, double& b) {
  double crp = cr - 128.0, cbp = cb - 128.0;
  r = y + crp;
  g = y - 0.51 * crp - 0.19 * cbp;
  b = y + cbp;
}

RenderSize renderSizeFor(double supersample) {
  double mx, my;
  borderExtent(mx, my);
  double f = ers7::kCamera.fx * supersample;
  int w = static_cast<int>(std::ceil(2 * mx * f));
  int h = static_cast<int>(std::ceil(2 * my * f));
  return {w + (w & 1), h + (h & 1), f};
}

struct Camera::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> dummy;   // OSMesa's default framebuffer (unused)
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  RenderSize size{};
  int ss = 2;                          // samples per output pixel per axis
  std::vector<std::uint8_t> raw;       // GL rows, bottom first
  // Remap: per output pixel and sample, a bilinear tap in the render.
  struct Tap { std::int32_t idx; std::uint16_t fx, fy; };   // fx, fy in 1/65536
  std::vector<Tap> taps;
  std::vector<float> vignette;   // brightness factor per pixel
  std::vector<float> corner;     // r^4 corner weight per pixel
};

Camera::Camera(World& world, const CameraEffects& fx, std::uint64_t seed, double supersample, int samples_per_axis)
    : impl_(new Impl), world_(world), fx_(fx), rng_(seed * 0x9E3779B97F4A7C15ull + 1) {
  Impl& im = *impl_;
  im.ss = std::max(1, std::min(4, samples_per_axis));
  im.size = renderSizeFor(supersample);
  mjModel* m = world.model();
  if (m->vis.global.offwidth < im.size.width || m->vis.global.offheight < im.size.height)
    throw std::runtime_error("offscreen buffer smaller than the camera needs");
  im.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!im.ctx) throw std::runtime_error("OSMesa: cannot create a context");
  im.dummy.resize(64 * 64 * 4);
  if (!OSMesaMakeCurrent(im.ctx, im.dummy.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: cannot make the context current");
  mjv_defaultScene(&im.scn);
  mjv_defaultCamera(&im.cam);
  mjv_defaultOption(&im.opt);
  mjr_defaultContext(&im.con);
  mjv_makeScene(m, &im.scn, 2000);
  mjr_makeContext(m, &im.con, mjFONTSCALE_50);
  mjr_setBuffer(mjFB_OFFSCREEN, &im.con);
  if (im.con.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo: no offscreen buffer");
  im.scn.flags[mjRND_SKYBOX] = 0;
  im.scn.flags[mjRND_REFLECTION] = 0;
  im.scn.flags[mjRND_SHADOW] = world.spec().light.shadows ? 1 : 0;
  im.cam.type = mjCAMERA_FIXED;
  im.cam.fixedcamid = world.cameraId();
  // The render is a centred pinhole with square pixels of focal length f.
  m->cam_fovy[world.cameraId()] = 2.0 * std::atan(0.5 * im.size.height / im.size.focal_px) * 180.0 / ers7::kPi;
  im.raw.resize(static_cast<std::size_t>(im.size.width) * im.size.height * 3);

  // Remap table: for each output pixel, ss x ss samples spread over the pixel.
  const int W = im.size.width, H = im.size.height;
  const double f = im.size.focal_px;
  im.taps.resize(static_cast<std::size_t>(kW) * kH * im.ss * im.ss);
  im.vignette.resize(static_cast<std::size_t>(kW) * kH);
  im.corner.resize(static_cast<std::size_t>(kW) * kH);
  std::size_t t = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      for (int sy = 0; sy < im.ss; ++sy) {
        for (int sx = 0; sx < im.ss; ++sx) {
          Eigen::Vector2d px(u + (sx + 0.5) / im.ss, v + (sy + 0.5) / im.ss);
          Eigen::Vector2d n = pixelToNormalised(px);
          // Render coordinates (corner origin, y down) -> GL sample indices.
          double X = W / 2.0 + f * n.x() - 0.5;
          double Y = H / 2.0 + f * n.y() - 0.5;
          X = std::min(std::max(X, 0.0), W - 1.001);
          Y = std::min(std::max(Y, 0.0), H - 1.001);
          int x0 = static_cast<int>(X), y0 = static_cast<int>(Y);
          int gl_row = H - 1 - y0;   // GL rows are bottom first; y0+1 is the row below
          Impl::Tap tap;
          tap.idx = (gl_row * W + x0) * 3;
          tap.fx = static_cast<std::uint16_t>((X - x0) * 65535.0);
          tap.fy = static_cast<std::uint16_t>((Y - y0) * 65535.0);
          im.taps[t++] = tap;
        }
      }
      // Vignetting and corner colour follow the distance from the principal point.
      const Eigen::Vector2d pp = cameraModel().principalPoint();
      double dx = (u + 0.5 - pp.x()) / (kW / 2.0);
      double dy = (v + 0.5 - pp.y()) / (kW / 2.0);
      double r2 = (dx * dx + dy * dy) / (1.0 + (static_cast<double>(kH) * kH) / (kW * kW));
      std::size_t p = static_cast<std::size_t>(v) * kW + u;
      im.vignette[p] = static_cast<float>(r2);
      im.corner[p] = static_cast<float>(r2 * r2);
    }
  }
  rgb_.resize(static_cast<std::size_t>(kW) * kH * 3);
}

Camera::~Camera() {
  if (impl_) {
    if (impl_->ctx) {
      OSMesaMakeCurrent(impl_->ctx, impl_->dummy.data(), GL_UNSIGNED_BYTE, 64, 64);
      mjr_freeContext(&impl_->con);
      mjv_freeScene(&impl_->scn);
      OSMesaDestroyContext(impl_->ctx);
    }
  }
}

const std::vector<std::uint8_t>& Camera::renderRgb() {
  Impl& im = *impl_;
  double t0 = threadCpuS();
  if (OSMesaGetCurrentContext() != im.ctx && !OSMesaMakeCurrent(im.ctx, im.dummy.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: cannot make the context current");
  mjModel* m = world_.model();
  mjData* d = world_.data();
  mj_kinematics(m, d);
  mj_camlight(m, d);
  mjrRect vp = {0, 0, im.size.width, im.size.height};
  mjv_updateScene(m, d, &im.opt, nullptr, &im.cam, mjCAT_ALL, &im.scn);
  mjr_render(vp, &im.scn, &im.con);
  mjr_readPixels(im.raw.data(), nullptr, vp, &im.con);
  double t1 = threadCpuS();
  render_cpu_s_ += t1 - t0;

  const int W = im.size.width;
  const std::uint8_t* raw = im.raw.data();
  const int n = im.ss * im.ss;
  const Impl::Tap* tap = im.taps.data();
  const int row_down = -W * 3;   // the next image row down is the previous GL row
  for (int p = 0; p < kW * kH; ++p) {
    std::uint32_t acc[3] = {0, 0, 0};
    for (int s = 0; s < n; ++s, ++tap) {
      const std::uint8_t* a = raw + tap->idx;
      const std::uint8_t* b = a + row_down;
      std::uint32_t fx = tap->fx >> 8, fy = tap->fy >> 8;   // 0..255
      for (int c = 0; c < 3; ++c) {
        std::uint32_t top = a[c] * (256 - fx) + a[c + 3] * fx;
        std::uint32_t bot = b[c] * (256 - fx) + b[c + 3] * fx;
        acc[c] += top * (256 - fy) + bot * fy;
      }
    }
    for (int c = 0; c < 3; ++c) rgb_[static_cast<std::size_t>(p) * 3 + c] = static_cast<std::uint8_t>((acc[c] / n + 32768) >> 16);
  }
  remap_cpu_s_ += threadCpuS() - t1;
  return rgb_;
}

void Camera::capture(msg::CameraFrame& out, std::uint32_t frame_number, std::uint64_t timestamp_us) {
  renderRgb();
  double t0 = threadCpuS();
  out.frame_number = frame_number;
  out.reserved = 0;
  out.timestamp_us = timestamp_us;
  const std::vector<float>& g = gaussTable();
  const std::size_t gmask = g.size() - 1;
  std::uint64_t s = rng_;
  auto next = [&s] {
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    return s;
  };
  const Impl& im = *impl_;
  for (int v = 0; v < kH; ++v) {
    std::uint8_t* yb = out.band(ers7::kBandY, v);
    std::uint8_t* crb = out.band(ers7::kBandCr, v);
    std::uint8_t* cbb = out.band(ers7::kBandCb, v);
    for (int u = 0; u < kW; ++u) {
      std::size_t p = static_cast<std::size_t>(v) * kW + u;
      double gain = fx_.exposure * (1.0 - fx_.vignetting * im.vignette[p]);
      double r = rgb_[p * 3] * fx_.wb_r * gain, gg = rgb_[p * 3 + 1] * fx_.wb_g * gain, b = rgb_[p * 3 + 2] * fx_.wb_b * gain;
      double y, cr, cb;
      rgbToYcrcb(r, gg, b, y, cr, cb);
      std::uint64_t rnd = next();
      y += fx_.noise_y * g[rnd & gmask];
      cr += fx_.corner_cr * im.corner[p] + fx_.noise_c * g[(rnd >> 16) & gmask];
      cb += fx_.corner_cb * im.corner[p] + fx_.noise_c * g[(rnd >> 32) & gmask];
      yb[u] = clamp8(y);
      crb[u] = clamp8(cr);
      cbb[u] = clamp8(cb);
    }
    // No detail finer than layer H is rendered: the high-frequency Y
    // sub-bands are flat at their 128 offset.
    std::memset(out.band(ers7::kBandYLH, v), 128, 3 * ers7::kImageWidth);
  }
  rng_ = s;
  remap_cpu_s_ += threadCpuS() - t0;
}

}  // namespace hakobu::sim
