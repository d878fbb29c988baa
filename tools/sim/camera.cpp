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

// A bilinear tap in the render: the top-left sample and the fractions (1/256).
struct Tap {
  std::int32_t idx;
  float fx, fy;   // 0..1
};

// R, G, B, Y of one render sample (GCC/Clang vector extension: SIMD where
// the target has it, plain floats elsewhere).
typedef float Rgby __attribute__((vector_size(16)));

// A table of standard-normal samples; frames index it with a fast generator.
const std::vector<float>& gaussTable() {
  static const std::vector<float> t = [] {
    std::vector<float> v(1 << 12);   // small enough to stay in the L1 cache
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
  int ss = 2;                          // samples per output pixel per axis (renderRgb)
  std::vector<std::uint8_t> raw;       // GL rows, bottom first, RGBA
  std::vector<Rgby> plane;             // the render balanced and exposed, with its Y, top row first (capture)
  std::vector<Tap> taps;         // renderRgb: ss x ss RGB taps per output pixel, into `raw`
  std::vector<Tap> quarter;      // capture: the 2x2 sensor elements' taps, into `plane`
  std::vector<float> vignette;   // r^2 (normalised distance from the principal point) per pixel
  std::vector<float> corner;     // r^4 corner weight per pixel
};

namespace {

// The render sample position (corner origin, y down) of image point uv.
void renderPoint(const RenderSize& rs, const Eigen::Vector2d& uv, double& X, double& Y) {
  Eigen::Vector2d n = pixelToNormalised(uv);
  X = rs.width / 2.0 + rs.focal_px * n.x() - 0.5;
  Y = rs.height / 2.0 + rs.focal_px * n.y() - 0.5;
  X = std::min(std::max(X, 0.0), rs.width - 1.001);
  Y = std::min(std::max(Y, 0.0), rs.height - 1.001);
}

// A tap into the GL read-back (rows bottom first, RGBA).
Tap glTap(const RenderSize& rs, const Eigen::Vector2d& uv) {
  double X, Y;
  renderPoint(rs, uv, X, Y);
  int x0 = static_cast<int>(X), y0 = static_cast<int>(Y);
  Tap t;
  t.idx = ((rs.height - 1 - y0) * rs.width + x0) * 4;   // y0 + 1 is the GL row before
  t.fx = static_cast<float>(X - x0);
  t.fy = static_cast<float>(Y - y0);
  return t;
}

// A tap into the capture plane (rows top first, one sample each).
Tap planeTap(const RenderSize& rs, const Eigen::Vector2d& uv) {
  double X, Y;
  renderPoint(rs, uv, X, Y);
  int x0 = static_cast<int>(X), y0 = static_cast<int>(Y);
  Tap t;
  t.idx = y0 * rs.width + x0;
  t.fx = static_cast<float>(X - x0);
  t.fy = static_cast<float>(Y - y0);
  return t;
}

}  // namespace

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
  im.raw.resize(static_cast<std::size_t>(im.size.width) * im.size.height * 4);

  // Remap tables.  renderRgb: ss x ss samples spread over each output pixel.
  // capture: the four sensor elements behind each pixel (the 416x320 Y the
  // sub-bands are made from; their mean colour gives the chroma).
  // it (the 416x320 Y the sub-bands are made from).
  im.taps.resize(static_cast<std::size_t>(kW) * kH * im.ss * im.ss);
  im.quarter.resize(static_cast<std::size_t>(kW) * kH * 4);
  im.vignette.resize(static_cast<std::size_t>(kW) * kH);
  im.corner.resize(static_cast<std::size_t>(kW) * kH);
  im.plane.resize(static_cast<std::size_t>(im.size.width) * im.size.height);
  std::size_t t = 0;
  const Eigen::Vector2d pp = cameraModel().principalPoint();
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      for (int sy = 0; sy < im.ss; ++sy)
        for (int sx = 0; sx < im.ss; ++sx)
          im.taps[t++] = glTap(im.size, {u + (sx + 0.5) / im.ss, v + (sy + 0.5) / im.ss});
      std::size_t p = static_cast<std::size_t>(v) * kW + u;
      // Elements in the order the sub-bands combine them: (x, y) = 00, 10, 01, 11.
      for (int e = 0; e < 4; ++e) im.quarter[p * 4 + e] = planeTap(im.size, {u + 0.25 + 0.5 * (e & 1), v + 0.25 + 0.5 * (e >> 1)});
      // Vignetting and corner colour follow the distance from the principal point.
      double dx = (u + 0.5 - pp.x()) / (kW / 2.0);
      double dy = (v + 0.5 - pp.y()) / (kW / 2.0);
      double r2 = (dx * dx + dy * dy) / (1.0 + (static_cast<double>(kH) * kH) / (kW * kW));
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

void Camera::render() {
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
  // Colour only (no depth), RGBA: the framebuffer's own format, read
  // without conversion (mjr_readPixels' RGB costs a quarter of the render).
  // mjr_setBuffer left MuJoCo's offscreen framebuffer bound for reading.
  glReadPixels(0, 0, im.size.width, im.size.height, GL_RGBA, GL_UNSIGNED_BYTE, im.raw.data());
  render_cpu_s_ += threadCpuS() - t0;
}

const std::vector<std::uint8_t>& Camera::renderRgb() {
  render();
  Impl& im = *impl_;
  double t1 = threadCpuS();
  const int W = im.size.width;
  const std::uint8_t* raw = im.raw.data();
  const int n = im.ss * im.ss;
  const Tap* tap = im.taps.data();
  const int row_down = -W * 4;   // the next image row down is the previous GL row
  for (int p = 0; p < kW * kH; ++p) {
    std::uint32_t acc[3] = {0, 0, 0};
    for (int s = 0; s < n; ++s, ++tap) {
      const std::uint8_t* a = raw + tap->idx;
      const std::uint8_t* b = a + row_down;
      const std::uint32_t fx = static_cast<std::uint32_t>(tap->fx * 256.0f), fy = static_cast<std::uint32_t>(tap->fy * 256.0f);
      for (int c = 0; c < 3; ++c) {
        std::uint32_t top = a[c] * (256 - fx) + a[c + 4] * fx;
        std::uint32_t bot = b[c] * (256 - fx) + b[c + 4] * fx;
        acc[c] += top * (256 - fy) + bot * fy;
      }
    }
    for (int c = 0; c < 3; ++c) rgb_[static_cast<std::size_t>(p) * 3 + c] = static_cast<std::uint8_t>((acc[c] / n + 32768) >> 16);
  }
  remap_cpu_s_ += threadCpuS() - t1;
  return rgb_;
}

void Camera::capture(msg::CameraFrame& out, std::uint32_t frame_number, std::uint64_t timestamp_us) {
  render();
  double t0 = threadCpuS();
  Impl& im = *impl_;
  out.frame_number = frame_number;
  out.reserved = 0;
  out.timestamp_us = timestamp_us;
  const int W = im.size.width, H = im.size.height;

  // White balance and exposure act on the sensor's RGB (Sony's
  // Y = (0.51 R + G + 0.19 B) / 1.7 of the balanced, exposed colour).
  const float gr = static_cast<float>(std::max(0.0, fx_.exposure * fx_.wb_r)),
              gg = static_cast<float>(std::max(0.0, fx_.exposure * fx_.wb_g)),
              gb = static_cast<float>(std::max(0.0, fx_.exposure * fx_.wb_b));
  const float cyr = 0.3f * gr, cyg = 0.588235f * gg, cyb = 0.111765f * gb;
  // The capture plane, top row first.
  const std::uint8_t* raw = im.raw.data();
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* src = raw + static_cast<std::size_t>(H - 1 - y) * W * 4;
    Rgby* dst = im.plane.data() + static_cast<std::size_t>(y) * W;
    for (int x = 0; x < W; ++x, src += 4) {
      const float r = src[0], gc = src[1], b = src[2];
      dst[x] = Rgby{gr * r, gg * gc, gb * b, cyr * r + cyg * gc + cyb * b};
    }
  }

  const std::vector<float>& g = gaussTable();
  const std::size_t gmask = g.size() - 1;
  std::uint64_t s = rng_;
  auto next = [&s] {
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    return s;
  };
  const float ny = static_cast<float>(fx_.noise_y), nc = static_cast<float>(fx_.noise_c);
  const float vig = static_cast<float>(fx_.vignetting);
  const float ccr = static_cast<float>(fx_.corner_cr), ccb = static_cast<float>(fx_.corner_cb);
  const Rgby* plane = im.plane.data();
  const Tap* q = im.quarter.data();
  auto clampByte = [](float v) {   // round, then clamp with conditional moves
    int i = static_cast<int>(v + 0.5f);
    i = i < 0 ? 0 : i;
    return static_cast<std::uint8_t>(i > 255 ? 255 : i);
  };
  for (int v = 0; v < kH; ++v) {
    std::uint8_t* yb = out.band(ers7::kBandY, v);
    std::uint8_t* crb = out.band(ers7::kBandCr, v);
    std::uint8_t* cbb = out.band(ers7::kBandCb, v);
    std::uint8_t* lhb = out.band(ers7::kBandYLH, v);
    std::uint8_t* hlb = out.band(ers7::kBandYHL, v);
    std::uint8_t* hhb = out.band(ers7::kBandYHH, v);
    for (int u = 0; u < kW; ++u, q += 4) {
      const std::size_t p = static_cast<std::size_t>(v) * kW + u;
      // The four sensor elements (bilinear in the plane).
      float e[4];
      Rgby sum = {0, 0, 0, 0};
      for (int i = 0; i < 4; ++i) {
        const Rgby* a = plane + q[i].idx;
        const Rgby top = a[0] + (a[1] - a[0]) * q[i].fx;
        const Rgby bot = a[W] + (a[W + 1] - a[W]) * q[i].fx;
        const Rgby el = top + (bot - top) * q[i].fy;
        e[i] = el[3];
        sum += el;
      }
      const float r = 0.25f * sum[0], bl = 0.25f * sum[2], yc = 0.25f * sum[3];
      const float gain = 1.0f - vig * im.vignette[p];
      const std::uint64_t r1 = next(), r2 = next();
      // Layer H: Y_LL is the elements' mean; Y_LH (bottom minus top), Y_HL
      // (right minus left) and Y_HH (diagonal) are their Haar differences / 4,
      // offset 128, so that 416x320 Y = LL + LH + HL + HH and so on.  The
      // element noise is independent: each band gets the same sigma.
      const float ll = yc;
      const float lh = 0.25f * (e[2] + e[3] - e[0] - e[1]);
      const float hl = 0.25f * (e[1] + e[3] - e[0] - e[2]);
      const float hh = 0.25f * (e[0] + e[3] - e[1] - e[2]);
      yb[u] = clampByte(gain * ll + ny * g[r1 & gmask]);
      lhb[u] = clampByte(128.f + gain * lh + ny * g[(r1 >> 16) & gmask]);
      hlb[u] = clampByte(128.f + gain * hl + ny * g[(r1 >> 32) & gmask]);
      hhb[u] = clampByte(128.f + gain * hh + ny * g[(r2 >> 32) & gmask]);
      const float corner = im.corner[p];
      crb[u] = clampByte(128.f + gain * (r - yc) + ccr * corner + nc * g[r2 & gmask]);
      cbb[u] = clampByte(128.f + gain * (bl - yc) + ccb * corner + nc * g[(r2 >> 16) & gmask]);
    }
  }
  // The last row carries the frame counter (ERS7.md).  Recorded real frames
  // repeat the row above there; the simulator does the same and puts the
  // frame number, little-endian, in its first four Y bytes.
  std::memcpy(out.data + (kH - 1) * ers7::kRowStride, out.data + (kH - 2) * ers7::kRowStride, ers7::kRowStride);
  std::uint8_t* last = out.band(ers7::kBandY, kH - 1);
  for (int i = 0; i < 4; ++i) last[i] = static_cast<std::uint8_t>(frame_number >> (8 * i));
  rng_ = s;
  remap_cpu_s_ += threadCpuS() - t0;
}

}  // namespace hakobu::sim
