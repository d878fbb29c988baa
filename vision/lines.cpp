#include "vision/lines.h"

#include <cstring>

#include "vision/fixed_math.h"

namespace hakobu::vision {
namespace {

using fx::floorDiv;

inline std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }
// floor(v / 2^14): an arithmetic shift (floorDiv by a power of two without
// the 64-bit division, a library call on the R7000).
inline std::int64_t floorQ14(std::int64_t v) { return v >> 14; }
inline std::int32_t absi(std::int32_t v) { return v < 0 ? -v : v; }
inline std::int64_t absl(std::int64_t v) { return v < 0 ? -v : v; }

// Restricts [xa, xb] to the x for which lo <= a + b*x <= hi.
inline void clipLinear(std::int64_t a, std::int64_t b, std::int64_t lo, std::int64_t hi,
                       std::int32_t& xa, std::int32_t& xb) {
  if (b == 0) {
    if (a < lo || a > hi) xb = xa - 1;
    return;
  }
  if (xa > xb) return;
  // Most runs lie wholly inside or outside: no division (64-bit division is
  // a library call on the R7000).
  const std::int64_t va = a + b * xa, vb = a + b * xb;
  const std::int64_t vmin = va < vb ? va : vb, vmax = va < vb ? vb : va;
  if (vmin >= lo && vmax <= hi) return;
  if (vmax < lo || vmin > hi) {
    xb = xa - 1;
    return;
  }
  std::int64_t from, to;
  if (b > 0) {
    from = ceilDiv(lo - a, b);
    to = floorDiv(hi - a, b);
  } else {
    from = ceilDiv(a - hi, -b);
    to = floorDiv(a - lo, -b);
  }
  if (from > xa) xa = from > xb + 1 ? xb + 1 : static_cast<std::int32_t>(from);
  if (to < xb) xb = to < xa - 1 ? xa - 1 : static_cast<std::int32_t>(to);
}

// The pixels of run r that lie in the piece's band: [xa, xb] (empty if xa > xb).
inline void runSpan(const LinePiece& p, const Run& r, std::int32_t& xa, std::int32_t& xb) {
  xa = r.x0;
  xb = r.x1 - 1;
  if (p.band_hw_q8 == 0) return;
  // d(x) = nx*(256x+128) + ny*(256y+128) - rho*4096, in 1/2^20 px.
  const std::int64_t b = std::int64_t{p.band_nx_q12} * 256;
  const std::int64_t a = std::int64_t{p.band_nx_q12} * 128 +
                         std::int64_t{p.band_ny_q12} * (256 * std::int64_t{r.y} + 128) -
                         std::int64_t{p.band_rho_q8} * 4096;
  const std::int64_t hw = std::int64_t{p.band_hw_q8} * 4096;
  // Wholly inside or outside the band, decided in 32 bits: |nx|, |ny| <=
  // 4096, pixel coordinates < 240*256 and |rho| < 340*256 keep every term of
  // d and their sum below 2^31 (as in inBand), and bands are narrower.
  if (hw < (std::int64_t{1} << 30)) {
    const std::int32_t a32 = static_cast<std::int32_t>(a), b32 = static_cast<std::int32_t>(b);
    const std::int32_t hw32 = static_cast<std::int32_t>(hw);
    const std::int32_t va = a32 + b32 * xa, vb = a32 + b32 * xb;
    const std::int32_t vmin = va < vb ? va : vb, vmax = va < vb ? vb : va;
    if (vmin >= -hw32 && vmax <= hw32) return;
    if (vmax < -hw32 || vmin > hw32) {
      xb = xa - 1;
      return;
    }
  }
  clipLinear(a, b, -hw, hw, xa, xb);
}

void accumulate(const SegmentBuffers& seg, LinePiece& p) {
  const Region& g = seg.regions[p.region];
  if (p.band_hw_q8 == 0) {   // the whole region: its own moments are these sums
    p.n = g.area;
    p.sx = g.sum_x;
    p.sy = g.sum_y;
    p.sxx = g.sum_xx;
    p.syy = g.sum_yy;
    p.sxy = g.sum_xy;
    return;
  }
  // The sums fit 32 bits as the region's own do: at most 240*240 pixels,
  // each adding less than 240^2 (the reason Region's sums are 32-bit).
  std::uint32_t n_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, syy_ = 0, sxy_ = 0;
  for (std::uint16_t i = g.first_run; i != Run::kNone; i = seg.runs[i].next) {
    const Run& r = seg.runs[i];
    std::int32_t xa, xb;
    runSpan(p, r, xa, xb);
    if (xa > xb) continue;
    const std::uint32_t n = static_cast<std::uint32_t>(xb - xa + 1), y = r.y;
    const std::uint32_t sx = fx::kPrefix.sum[xb + 1] - fx::kPrefix.sum[xa];
    n_ += n;
    sx_ += sx;
    sy_ += n * y;
    sxx_ += fx::kPrefix.sum_sq[xb + 1] - fx::kPrefix.sum_sq[xa];
    syy_ += n * y * y;
    sxy_ += sx * y;
  }
  p.n = n_;
  p.sx = sx_;
  p.sy = sy_;
  p.sxx = sxx_;
  p.syy = syy_;
  p.sxy = sxy_;
}

// Axis from the moments: centroid, direction, eigenvalues (1/256 px^2).
bool fitAxis(LinePiece& p, std::int32_t& lambda1_q8, std::int32_t& lambda2_q8) {
  if (p.n < 3) return false;
  const std::int64_t n = p.n;
  p.cx_q8 = static_cast<std::int32_t>(floorDiv(p.sx * 256 + n / 2, n)) + 128;
  p.cy_q8 = static_cast<std::int32_t>(floorDiv(p.sy * 256 + n / 2, n)) + 128;
  const std::int64_t nn = n * n;
  const std::int64_t vxx = (p.sxx * n - p.sx * p.sx) * 256 / nn;
  const std::int64_t vyy = (p.syy * n - p.sy * p.sy) * 256 / nn;
  const std::int64_t vxy = (p.sxy * n - p.sx * p.sy) * 256 / nn;
  const std::int32_t angle2 = fx::atan2Q12(2 * vxy, vxx - vyy);
  std::int32_t c, s;
  fx::sinCosQ14(angle2 / 2, c, s);
  p.c_q14 = c;
  p.s_q14 = s;
  const std::int64_t d = vxx - vyy;
  const std::int64_t disc = fx::isqrt64(static_cast<std::uint64_t>(d * d + 4 * vxy * vxy));
  lambda1_q8 = static_cast<std::int32_t>((vxx + vyy + disc) / 2);
  std::int64_t l2 = (vxx + vyy - disc) / 2;
  lambda2_q8 = static_cast<std::int32_t>(l2 < 0 ? 0 : l2);
  return true;
}

// Projection along the axis of pixel x of row y: t(x) = a + b*x (1/2^22 px).
inline void projection(const LinePiece& p, int y, std::int64_t& a, std::int64_t& b) {
  b = std::int64_t{p.c_q14} * 256;
  a = std::int64_t{128 - p.cx_q8} * p.c_q14 + std::int64_t{256 * y + 128 - p.cy_q8} * p.s_q14;
}

// Pixel areas of the piece beyond sign*t = t0[k] (1/256 px^2), for K
// thresholds in one walk over the runs.  A pixel counts by the fraction of
// its square beyond, approximated by a ramp over its projected size
// h = |c| + |s|, so the estimate does not alias with the pixel lattice.
template <int K>
void areasBeyond(const SegmentBuffers& seg, const LinePiece& p, int sign, const std::int32_t (&t0_q8)[K],
                 std::int64_t (&area)[K]) {
  const Region& g = seg.regions[p.region];
  const std::int64_t big = std::int64_t{1} << 50;
  const std::int64_t h = (std::int64_t{absi(p.c_q14)} + absi(p.s_q14)) * 256;   // 1/2^22 px
  // |a + b*x - t0| < h/2 <= 2^23 where the ramp applies, so its quotient is
  // exact in 32 bits (a 64-bit division is a library call on the R7000).
  const std::int32_t h32 = static_cast<std::int32_t>(h);
  std::int64_t t0[K];
  for (int k = 0; k < K; ++k) {
    t0[k] = std::int64_t{t0_q8[k]} * 16384;
    area[k] = 0;
  }
  for (std::uint16_t i = g.first_run; i != Run::kNone; i = seg.runs[i].next) {
    const Run& r = seg.runs[i];
    std::int32_t xa, xb;
    runSpan(p, r, xa, xb);
    if (xa > xb) continue;
    std::int64_t a, b;
    projection(p, r.y, a, b);
    if (sign < 0) {
      a = -a;
      b = -b;
    }
    const std::int64_t va = a + b * xa, vb = a + b * xb;
    const std::int64_t vmin = va < vb ? va : vb, vmax = va < vb ? vb : va;
    for (int k = 0; k < K; ++k) {
      // The whole run before the ramp, or wholly beyond it: no clipping.
      if (vmax < t0[k] - h / 2 + 1) continue;
      if (vmin >= t0[k] + h / 2) {
        area[k] += std::int64_t{xb - xa + 1} * 256;
        continue;
      }
      std::int32_t fa = xa, fb = xb;   // wholly beyond: t >= t0 + h/2
      clipLinear(a, b, t0[k] + h / 2, big, fa, fb);
      if (fa <= fb) area[k] += std::int64_t{fb - fa + 1} * 256;
      std::int32_t ra = xa, rb = xb;   // partly beyond
      clipLinear(a, b, t0[k] - h / 2 + 1, t0[k] + h / 2 - 1, ra, rb);
      for (std::int32_t x = ra; x <= rb; ++x)
        area[k] += static_cast<std::int32_t>((a + b * x - t0[k]) * 256) / h32 + 128;
    }
  }
}

// Extreme projections of the piece's pixel centres (1/256 px).
void extent(const SegmentBuffers& seg, const LinePiece& p, std::int32_t& lo, std::int32_t& hi) {
  lo = 1 << 30;
  hi = -(1 << 30);
  const Region& g = seg.regions[p.region];
  for (std::uint16_t i = g.first_run; i != Run::kNone; i = seg.runs[i].next) {
    const Run& r = seg.runs[i];
    std::int32_t xa, xb;
    runSpan(p, r, xa, xb);
    if (xa > xb) continue;
    std::int64_t a, b;
    projection(p, r.y, a, b);
    const std::int32_t ta = static_cast<std::int32_t>(floorQ14(a + b * xa));
    const std::int32_t tb = static_cast<std::int32_t>(floorQ14(a + b * xb));
    const std::int32_t mn = ta < tb ? ta : tb, mx = ta < tb ? tb : ta;
    if (mn < lo) lo = mn;
    if (mx > hi) hi = mx;
  }
}

// The end along `sign` to a fraction of a pixel: from a point t_in well
// inside, the pixel area beyond it divided by the width there.  The width
// and its taper (perspective) come from two slabs just inside t_in:
//   A = w_in * L + g * L^2 / 2   solved for L.
std::int32_t endAlong(const SegmentBuffers& seg, const LinePiece& p, int sign, std::int32_t extreme_q8,
                      std::int32_t middle_q8, std::int32_t width_q8) {
  // Sign-flipped coordinates: the end is on the large side.
  const std::int32_t e = sign * extreme_q8, mid = sign * middle_q8;
  std::int32_t t_in = e - width_q8 - 3 * 256;
  if (t_in < mid) t_in = mid;
  const std::int32_t slab = 4 * 256;
  const std::int32_t floor_t = mid - (e - mid);   // the far end, roughly
  if (t_in - slab < floor_t) return sign * (e + 128);
  // Areas beyond t_in, t_in - slab and the middle, in one walk.
  const std::int32_t ts[3] = {t_in, t_in - slab, mid};
  std::int64_t areas[3];
  areasBeyond(seg, p, sign, ts, areas);
  const std::int64_t a0 = areas[0];
  const std::int64_t a1 = areas[1];
  const std::int64_t s1 = a1 - a0;                 // 1/256 px^2
  if (s1 <= 0) return sign * (e + 128);
  // Width taper (perspective) from the two halves of the piece, which is
  // steadier than local slabs: for w(t) = w0 + g t on [-H, H],
  // A+ - A- = g H^2.  g in 1/65536 px per px.
  std::int64_t g_q16 = 0;
  const std::int64_t half = e - mid;   // 1/256 px
  if (half > 8 * 256) {
    const std::int64_t a_plus = areas[2];
    const std::int64_t a_minus = p.n * 256 - a_plus;
    g_q16 = (a_plus - a_minus) * 65536 * 256 / (half * half);
  }
  // Width at t_in: the slab's mean width is the width half a slab inside.
  std::int64_t w_in = s1 * 256 / slab + g_q16 * (slab / 2) / 65536;
  if (w_in < s1 * 128 / slab) w_in = s1 * 128 / slab;
  // A sliver of less than 1/256 px width in the slab: no width to divide by,
  // so no extrapolation either.
  if (w_in <= 0) return sign * (e + 128);
  // L = A / (w_in + g L / 2), two rounds from L = A / w_in.  A in 1/256 px^2.
  std::int64_t len = a0 * 256 / w_in;                       // 1/256 px
  for (int k = 0; k < 2; ++k) {
    const std::int64_t w_mean = w_in + g_q16 * len / 2 / 65536;
    if (w_mean <= 0) break;
    len = a0 * 256 / w_mean;
  }
  std::int64_t end = t_in + len;
  if (end > e + 256) end = e + 256;   // never beyond the outermost pixel's far side
  return sign * static_cast<std::int32_t>(end);
}

// Fits axis, ends, width and residual of a piece; false if it is no line.
bool finishPiece(const SegmentBuffers& seg, const LineParams& prm, LinePiece& p) {
  accumulate(seg, p);
  std::int32_t l1, l2;
  if (!fitAxis(p, l1, l2)) return false;
  const std::int32_t w_m = static_cast<std::int32_t>(fx::isqrt64(std::uint64_t(12) * l2 * 256));
  std::int32_t lo, hi;
  extent(seg, p, lo, hi);
  if (hi - lo < prm.min_length_q8 / 2) return false;
  const std::int32_t mid = (lo + hi) / 2;
  p.hi_q8 = endAlong(seg, p, 1, hi, mid, w_m);
  p.lo_q8 = endAlong(seg, p, -1, lo, mid, w_m);
  const std::int32_t len = p.hi_q8 - p.lo_q8;
  if (len < prm.min_length_q8) return false;
  p.width_q8 = static_cast<std::int32_t>(p.n * 65536 / len);
  p.residual_q8 = static_cast<std::int32_t>(fx::isqrt64(std::uint64_t(l2) * 256));
  if (p.width_q8 > prm.max_width_q8) return false;
  if (std::int64_t{len} * 256 < std::int64_t{prm.min_aspect_q8} * p.width_q8) return false;
  // Filled like a strip: the pixels cover most of length x moment width.
  if (p.n * 65536 * 10 < std::int64_t{len} * (w_m > 256 ? w_m : 256) * 6) return false;
  return true;
}

LinePiece* newPiece(LineBuffers& out, std::uint16_t region, std::uint8_t color) {
  if (out.num_pieces >= LineBuffers::kMaxPieces) {
    ++out.pieces_dropped;
    return nullptr;
  }
  LinePiece* p = &out.pieces[out.num_pieces++];
  std::memset(p, 0, sizeof *p);
  p->region = region;
  p->color = color;
  p->alive = 1;
  return p;
}

// Normal direction table for the Hough vote: (cos, sin) of k*pi/kAngles, 1/4096.
struct HoughDirs {
  std::int32_t c[LineBuffers::kAngles], s[LineBuffers::kAngles];
};
const HoughDirs& houghDirs() {
  static HoughDirs d;
  static bool ready = false;
  if (!ready) {
    for (int k = 0; k < LineBuffers::kAngles; ++k) {
      std::int32_t c, s;
      fx::sinCosQ14(fx::kPiQ12 * k / LineBuffers::kAngles, c, s);
      d.c[k] = (c + 2) >> 2;
      d.s[k] = (s + 2) >> 2;
    }
    ready = true;
  }
  return d;
}

// 32-bit on purpose (per sample in the vote): |n| <= 4096, |p| < 240*256,
// |rho| < 340*256, so every term and the sum stay below 2^31.
bool inBand(const LinePiece& b, std::int32_t px_q8, std::int32_t py_q8) {
  const std::int32_t d = b.band_nx_q12 * px_q8 + b.band_ny_q12 * py_q8 - b.band_rho_q8 * 4096;
  return absi(d) <= b.band_hw_q8 * 4096;
}

// Pixels of the piece's region in the two strips, one width wide, beside its band.
std::int64_t flankPixels(const SegmentBuffers& seg, const LinePiece& p) {
  std::int64_t count = 0;
  const std::int32_t w = p.width_q8 > 256 ? p.width_q8 : 256;
  for (int side = -1; side <= 1; side += 2) {
    LinePiece strip = p;
    strip.band_rho_q8 = p.band_rho_q8 + side * (p.band_hw_q8 + w / 2 + 128);
    strip.band_hw_q8 = w / 2;
    const Region& g = seg.regions[p.region];
    for (std::uint16_t i = g.first_run; i != Run::kNone; i = seg.runs[i].next) {
      std::int32_t xa, xb;
      runSpan(strip, seg.runs[i], xa, xb);
      if (xa <= xb) count += xb - xa + 1;
    }
  }
  return count;
}

// Splits a region that is not one bar into bands of strong Hough support.
void peelRegion(const SegmentBuffers& seg, const LineParams& prm, std::uint16_t ri, LineBuffers& out) {
  const Region& g = seg.regions[ri];
  const HoughDirs& dirs = houghDirs();
  const std::int32_t ox = (g.x_min + g.x_max + 1) * 128, oy = (g.y_min + g.y_max + 1) * 128;
  const int half = LineBuffers::kRhoBins / 2;
  // Only the bins the region can reach: +-(half its bounding box diagonal).
  const std::int32_t bw = g.x_max - g.x_min + 1, bh = g.y_max - g.y_min + 1;
  std::int32_t reach = static_cast<std::int32_t>(fx::isqrt64(std::uint64_t(bw * bw + bh * bh))) / 2 + 2;
  if (reach > half - 1) reach = half - 1;
  const int bin_lo = half - reach, bin_hi = half + reach;   // inclusive
  // A sample is at most (bw, bh) * 128 / 256 px from the box centre, so
  // |rho| <= diagonal / 2 * |(c, s)| / 4096 + 1 < reach (|(c, s)| exceeds
  // 4096 by rounding only): every vote lands in [bin_lo, bin_hi].  And no
  // bin can saturate with fewer samples than 0xFFFF.  Then the vote needs
  // neither check (the checked loop is kept for regions beyond that).
  const bool exact_bins = reach < half - 1 && g.area < 0xFFFF;
  LinePiece used[8];
  int num_used = 0;
  for (int iter = 0; iter < prm.max_peel && num_used < 8; ++iter) {
    for (int k = 0; k < LineBuffers::kAngles; ++k)
      std::memset(&out.hough[k][bin_lo], 0, sizeof(out.hough[0][0]) * static_cast<std::size_t>(bin_hi - bin_lo + 1));
    std::uint32_t samples = 0;
    for (std::uint16_t i = g.first_run; i != Run::kNone; i = seg.runs[i].next) {
      const Run& r = seg.runs[i];
      const std::int32_t py = r.y * 256 + 128;
      // Every third pixel, staggered from row to row.
      for (int x = r.x0 + (r.y + r.x0) % 3; x < r.x1; x += 3) {
        const std::int32_t px = x * 256 + 128;
        bool taken = false;
        for (int u = 0; u < num_used && !taken; ++u) taken = inBand(used[u], px, py);
        if (taken) continue;
        ++samples;
        const std::int32_t dx = px - ox, dy = py - oy;
        if (exact_bins) {
          std::uint16_t* bins = &out.hough[0][half];
          for (int k = 0; k < LineBuffers::kAngles; ++k, bins += LineBuffers::kRhoBins)
            ++bins[(dx * dirs.c[k] + dy * dirs.s[k]) >> 20];
        } else {
          for (int k = 0; k < LineBuffers::kAngles; ++k) {
            const std::int32_t rho = (dx * dirs.c[k] + dy * dirs.s[k]) >> 20;   // px
            const int bin = rho + half;
            if (bin >= bin_lo && bin <= bin_hi && out.hough[k][bin] < 0xFFFF) ++out.hough[k][bin];
          }
        }
      }
    }
    const std::uint32_t need = static_cast<std::uint32_t>(prm.min_length_q8 / 768);
    if (samples < need + 2) break;
    int bk = 0, bb = 0;
    std::uint32_t best = 0;
    for (int k = 0; k < LineBuffers::kAngles; ++k)
      for (int b = bin_lo; b <= bin_hi; ++b)
        if (out.hough[k][b] > best) {
          best = out.hough[k][b];
          bk = k;
          bb = b;
        }
    if (best < (need > 4 ? need : 4)) break;
    int b0 = bb, b1 = bb;
    while (b0 > bin_lo && out.hough[bk][b0 - 1] * 2 >= best) --b0;
    while (b1 < bin_hi && out.hough[bk][b1 + 1] * 2 >= best) ++b1;
    LinePiece band;
    std::memset(&band, 0, sizeof band);
    band.region = ri;
    band.band_nx_q12 = dirs.c[bk];
    band.band_ny_q12 = dirs.s[bk];
    // rho of the band centre in image coordinates (1/256 px).
    const std::int32_t rho_c = ((b0 - half) + (b1 - half) + 1) * 128;
    band.band_rho_q8 = rho_c + static_cast<std::int32_t>(
                                   (std::int64_t{ox} * dirs.c[bk] + std::int64_t{oy} * dirs.s[bk]) >> 12);
    band.band_hw_q8 = (b1 - b0 + 1) * 128 + 192;
    used[num_used++] = band;
    LinePiece* p = newPiece(out, ri, g.color);
    if (!p) return;
    *p = band;
    p->color = g.color;
    p->alive = 1;
    // Refine: refit the axis inside the band, re-centre the band on it (3 rounds).
    bool fitted = true;
    for (int round = 0; round < 3 && fitted; ++round) {
      accumulate(seg, *p);
      std::int32_t l1, l2;
      fitted = fitAxis(*p, l1, l2);
      if (!fitted) break;
      const std::int32_t w_m = static_cast<std::int32_t>(fx::isqrt64(std::uint64_t(12) * l2 * 256));
      p->band_nx_q12 = -(p->s_q14 + 2) / 4;
      p->band_ny_q12 = (p->c_q14 + 2) / 4;
      p->band_rho_q8 = static_cast<std::int32_t>(
          (std::int64_t{p->cx_q8} * p->band_nx_q12 + std::int64_t{p->cy_q8} * p->band_ny_q12) >> 12);
      p->band_hw_q8 = w_m / 2 + 256;
    }
    if (!fitted) {
      --out.num_pieces;
      continue;
    }
    // The refined band follows the line better: remove that one, a little wider.
    used[num_used - 1].band_nx_q12 = p->band_nx_q12;
    used[num_used - 1].band_ny_q12 = p->band_ny_q12;
    used[num_used - 1].band_rho_q8 = p->band_rho_q8;
    used[num_used - 1].band_hw_q8 = p->band_hw_q8 + 384;
    if (!finishPiece(seg, prm, *p)) {
      --out.num_pieces;
      continue;
    }
    // A band cut out of a blob (a filled surface of the colour) has the
    // region on both sides along its length: no tape, and no more to find.
    if (flankPixels(seg, *p) * 100 > p->n * 35) {
      --out.num_pieces;
      break;
    }
  }
}

// Angle difference of two undirected axes, 0..pi/2 (1/4096 rad).
std::int32_t axisAngleDiff(const LinePiece& a, const LinePiece& b) {
  // |cross| and |dot| of the unit directions.
  const std::int64_t cr = absl(std::int64_t{a.c_q14} * b.s_q14 - std::int64_t{a.s_q14} * b.c_q14);
  const std::int64_t dt = absl(std::int64_t{a.c_q14} * b.c_q14 + std::int64_t{a.s_q14} * b.s_q14);
  return fx::atan2Q12(cr, dt);
}

void endPoint(const LinePiece& p, std::int32_t t_q8, std::int32_t& x, std::int32_t& y) {
  x = p.cx_q8 + static_cast<std::int32_t>(floorQ14(std::int64_t{t_q8} * p.c_q14 + 8192));
  y = p.cy_q8 + static_cast<std::int32_t>(floorQ14(std::int64_t{t_q8} * p.s_q14 + 8192));
}

// Signed projection of a point on p's axis, and its distance from the axis (1/256 px).
void relate(const LinePiece& p, std::int32_t x, std::int32_t y, std::int32_t& t, std::int32_t& d) {
  const std::int64_t dx = x - p.cx_q8, dy = y - p.cy_q8;
  t = static_cast<std::int32_t>(floorQ14(dx * p.c_q14 + dy * p.s_q14));
  d = static_cast<std::int32_t>(floorQ14(-dx * p.s_q14 + dy * p.c_q14));
}

// Joins collinear pieces of one colour across gaps and occluders.
void bridge(const SegmentBuffers& seg, const LineParams& prm, LineBuffers& out) {
  (void)seg;
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::uint32_t i = 0; i < out.num_pieces && !merged; ++i) {
      LinePiece& a = out.pieces[i];
      if (!a.alive) continue;
      for (std::uint32_t j = i + 1; j < out.num_pieces && !merged; ++j) {
        LinePiece& b = out.pieces[j];
        if (!b.alive || b.color != a.color) continue;
        if (axisAngleDiff(a, b) > prm.bridge_angle_q12) continue;
        const std::int32_t w = a.width_q8 > b.width_q8 ? a.width_q8 : b.width_q8;
        const std::int32_t off = prm.bridge_offset_q8 > w / 2 ? prm.bridge_offset_q8 : w / 2;
        std::int32_t ex[4], ey[4];
        endPoint(a, a.lo_q8, ex[0], ey[0]);
        endPoint(a, a.hi_q8, ex[1], ey[1]);
        endPoint(b, b.lo_q8, ex[2], ey[2]);
        endPoint(b, b.hi_q8, ex[3], ey[3]);
        std::int32_t tb[2], db[2], ta[2], da[2];
        relate(a, ex[2], ey[2], tb[0], db[0]);
        relate(a, ex[3], ey[3], tb[1], db[1]);
        relate(b, ex[0], ey[0], ta[0], da[0]);
        relate(b, ex[1], ey[1], ta[1], da[1]);
        if (absi(db[0]) > off || absi(db[1]) > off || absi(da[0]) > off || absi(da[1]) > off) continue;
        const std::int32_t b_lo = tb[0] < tb[1] ? tb[0] : tb[1], b_hi = tb[0] < tb[1] ? tb[1] : tb[0];
        const std::int32_t gap = b_lo > a.hi_q8 ? b_lo - a.hi_q8 : a.lo_q8 > b_hi ? a.lo_q8 - b_hi : 0;
        const std::int32_t max_gap_w = w * prm.bridge_gap_widths;
        if (gap > prm.bridge_gap_q8 || gap > (max_gap_w > 6 * 256 ? max_gap_w : 6 * 256)) continue;
        // Merge b into a: moments add; ends are the outermost of the four.
        LinePiece m = a;
        m.n += b.n;
        m.sx += b.sx;
        m.sy += b.sy;
        m.sxx += b.sxx;
        m.syy += b.syy;
        m.sxy += b.sxy;
        std::int32_t l1, l2;
        if (!fitAxis(m, l1, l2)) continue;
        std::int32_t lo = 1 << 30, hi = -(1 << 30);
        EndState lo_s = EndState::kUnknown, hi_s = EndState::kUnknown;
        const EndState st[4] = {a.lo_state, a.hi_state, b.lo_state, b.hi_state};
        std::int32_t len_sum = (a.hi_q8 - a.lo_q8) + (b.hi_q8 - b.lo_q8);
        for (int e = 0; e < 4; ++e) {
          std::int32_t t, d;
          relate(m, ex[e], ey[e], t, d);
          if (t < lo) {
            lo = t;
            lo_s = st[e];
          }
          if (t > hi) {
            hi = t;
            hi_s = st[e];
          }
        }
        m.lo_q8 = lo;
        m.hi_q8 = hi;
        m.lo_state = lo_s;
        m.hi_state = hi_s;
        m.width_q8 = static_cast<std::int32_t>(m.n * 65536 / (len_sum > 256 ? len_sum : 256));
        m.residual_q8 = static_cast<std::int32_t>(fx::isqrt64(std::uint64_t(l2) * 256));
        m.bridged = 1;
        a = m;
        b.alive = 0;
        merged = true;
      }
    }
  }
}

// Judges one end on the class image.
EndState judgeEnd(const SegmentBuffers& seg, const LinePiece& p, std::int32_t t_end, int sign) {
  const std::int32_t W = seg.width * 256, H = seg.height * 256;
  std::int32_t ex, ey;
  endPoint(p, t_end, ex, ey);
  const std::int32_t dx = sign * p.c_q14, dy = sign * p.s_q14;   // outward, 1/16384
  const std::int32_t nx = -p.s_q14, ny = p.c_q14;
  const std::int32_t hw = p.width_q8 / 2;
  auto at = [&](std::int32_t along_q8, std::int32_t across_q8, std::int32_t& x, std::int32_t& y) {
    x = ex + static_cast<std::int32_t>((std::int64_t{dx} * along_q8 + std::int64_t{nx} * across_q8) >> 14);
    y = ey + static_cast<std::int32_t>((std::int64_t{dy} * along_q8 + std::int64_t{ny} * across_q8) >> 14);
  };
  auto inside = [&](std::int32_t x, std::int32_t y) { return x >= 0 && y >= 0 && x < W && y < H; };
  // The surface beside the line, a little inside the end.
  auto flankAt = [&](std::int32_t depth_q8) {
    std::uint32_t f = 0;   // bit set of classes
    for (int side = -1; side <= 1; side += 2)
      for (int k = 0; k < 2; ++k) {
        std::int32_t x, y;
        at(-depth_q8, side * (hw + (2 + 2 * k) * 256), x, y);
        if (!inside(x, y)) continue;
        const int c = seg.classAt(x >> 8, y >> 8);
        if (c != p.color) f |= std::uint32_t{1} << c;
      }
    return f;
  };
  const std::int32_t back = hw > 2 * 256 ? hw : 2 * 256;
  const std::uint32_t flank = flankAt(back);
  // And deeper in (within the piece: half its length at most): the surface
  // the tape lies on flanks it there too.  A class beside the line only
  // near the end may be the floor past a nearby box corner (a real end)
  // or what cut the line, e.g. a crossing tape whose edge the perspective
  // slants past the end on one side (the box's side line cutting the front
  // line, the rest out of the image): so beyond a real end the steady
  // surface must show too (at a corner the floor may take most of it).
  std::uint32_t steady = flank;
  const std::int32_t deep = back + 4 * hw + 2 * 256;
  if (2 * deep <= p.hi_q8 - p.lo_q8) {
    const std::uint32_t deeper = flankAt(deep);
    if (deeper & flank) steady = deeper & flank;
  }
  // Beyond the end: three depths by three offsets across the tape.
  int surface = 0, total = 0, on_steady = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = -1; j <= 1; ++j) {
      std::int32_t x, y;
      at((3 + 3 * i) * 128, j * hw / 2, x, y);
      if (!inside(x, y)) {
        if (i == 0) return EndState::kBorder;   // no room to see past the end
        continue;                               // deeper probes may leave the image
      }
      const int c = seg.classAt(x >> 8, y >> 8);
      ++total;
      if (c != p.color && (flank >> c & 1u)) ++surface;
      if (c != p.color && (steady >> c & 1u)) ++on_steady;
    }
  // The end cap itself must lie inside the image with a pixel to spare.
  for (int j = -1; j <= 1; j += 2) {
    std::int32_t x, y;
    at(256, j * hw, x, y);
    if (!inside(x, y)) return EndState::kBorder;
  }
  if (flank == 0) return EndState::kUnknown;
  // 8 of 9 when all seen, the steady surface among them.
  return surface * 9 >= total * 8 && on_steady > 0 ? EndState::kFree : EndState::kOccluded;
}

}  // namespace

void extractLines(const SegmentBuffers& seg, const ColorTable& table, const LineParams& prm,
                  LineBuffers& out) {
  out.num_lines = 0;
  out.dropped = 0;
  out.num_pieces = 0;
  out.pieces_dropped = 0;
  for (int c = 1; c < ColorTable::kMaxClasses; ++c) {
    if (!(prm.color_mask >> c & 1u)) continue;
    const std::uint32_t min_area =
        c < table.numClasses() && table.colorClass(c).min_area > prm.min_pixels ? table.colorClass(c).min_area
                                                                                 : prm.min_pixels;
    for (std::uint16_t ri = seg.first_of_color[c]; ri != Run::kNone; ri = seg.regions[ri].next_of_color) {
      const Region& g = seg.regions[ri];
      if (g.area < min_area || g.area > prm.max_region_pixels) continue;
      // Too small in both directions to hold a segment of min_length.
      const std::int32_t span = (g.x_max - g.x_min > g.y_max - g.y_min ? g.x_max - g.x_min : g.y_max - g.y_min) + 1;
      if (span * 256 < prm.min_length_q8) continue;
      // One bar?  Long, thin and filled by its moments.
      LinePiece* p = newPiece(out, ri, g.color);
      if (!p) break;
      accumulate(seg, *p);
      std::int32_t l1, l2;
      bool bar = false;
      if (fitAxis(*p, l1, l2)) {
        const std::int64_t L = fx::isqrt64(std::uint64_t(12) * l1 * 256);   // 1/256 px
        const std::int64_t w = fx::isqrt64(std::uint64_t(12) * l2 * 256);
        const std::int64_t wl = w > 256 ? w : 256;
        const std::int64_t fill = std::int64_t{g.area} * 65536 * 100 / (L * wl > 0 ? L * wl : 1);
        bar = L * 256 >= std::int64_t{prm.min_aspect_q8} * wl && fill >= 75 && fill <= 135;
      }
      if (bar) {
        if (!finishPiece(seg, prm, *p)) --out.num_pieces;
      } else {
        --out.num_pieces;
        // Lines that cross or meet fill little of their bounding box; a
        // region filling more is a surface or blob: not split (cost).
        const std::uint32_t box = std::uint32_t(g.x_max - g.x_min + 1) * std::uint32_t(g.y_max - g.y_min + 1);
        if (g.area * 100 <= box * prm.max_peel_fill_percent && g.area <= prm.max_peel_pixels &&
            g.area >= prm.min_peel_pixels)
          peelRegion(seg, prm, ri, out);
      }
    }
  }
  for (std::uint32_t i = 0; i < out.num_pieces; ++i) {
    LinePiece& p = out.pieces[i];
    p.lo_state = judgeEnd(seg, p, p.lo_q8, -1);
    p.hi_state = judgeEnd(seg, p, p.hi_q8, 1);
  }
  bridge(seg, prm, out);
  for (std::uint32_t i = 0; i < out.num_pieces; ++i) {
    const LinePiece& p = out.pieces[i];
    if (!p.alive) continue;
    if (out.num_lines >= LineBuffers::kMaxLines) {
      ++out.dropped;
      continue;
    }
    Line& l = out.lines[out.num_lines++];
    std::int32_t xa, ya, xb, yb;
    endPoint(p, p.lo_q8, xa, ya);
    endPoint(p, p.hi_q8, xb, yb);
    EndState sa = p.lo_state, sb = p.hi_state;
    if (xb < xa || (xb == xa && yb < ya)) {
      std::int32_t t = xa;
      xa = xb, xb = t;
      t = ya;
      ya = yb, yb = t;
      const EndState s = sa;
      sa = sb, sb = s;
    }
    l.x1_q8 = xa;
    l.y1_q8 = ya;
    l.x2_q8 = xb;
    l.y2_q8 = yb;
    l.width_q8 = p.width_q8;
    l.angle_q12 = fx::atan2Q12(yb - ya, xb - xa);
    l.pixels = static_cast<std::uint32_t>(p.n);
    l.residual_q8 = static_cast<std::uint16_t>(p.residual_q8 > 0xFFFF ? 0xFFFF : p.residual_q8);
    l.color = p.color;
    l.end1 = sa;
    l.end2 = sb;
    l.flags = static_cast<std::uint8_t>((sa == EndState::kFree ? Line::kValid1 : 0) |
                                        (sb == EndState::kFree ? Line::kValid2 : 0) |
                                        (p.bridged ? Line::kBridged : 0));
    l.reserved = 0;
  }
}

}  // namespace hakobu::vision
