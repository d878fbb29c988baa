#include "vision/segment.h"

#include <cstring>

#include "hal/ers7/robot.h"
#include "vision/fixed_math.h"

namespace hakobu::vision {
namespace {

using fx::kPrefix;
static_assert(fx::PrefixSums::kMax >= SegmentBuffers::kMaxWidth, "prefix sums cover a row");
static_assert(ColorTable::kMaxClasses == 32, "run_classes has a bit per class");

inline std::uint16_t findRoot(Run* runs, std::uint16_t i) {
  while (runs[i].parent != i) {
    runs[i].parent = runs[runs[i].parent].parent;   // path halving
    i = runs[i].parent;
  }
  return i;
}

}  // namespace

YuvView bandView(const std::uint8_t* d) {
  YuvView v;
  v.y = d + ers7::kBandY * ers7::kImageWidth;
  v.v = d + ers7::kBandCr * ers7::kImageWidth;
  v.u = d + ers7::kBandCb * ers7::kImageWidth;
  v.stride_y = v.stride_u = v.stride_v = ers7::kRowStride;
  v.width = ers7::kImageWidth;
  v.height = ers7::kImageHeight;
  return v;
}

YuvView planarView(const std::uint8_t* y, const std::uint8_t* u, const std::uint8_t* v, int width,
                   int height) {
  YuvView r;
  r.y = y;
  r.u = u;
  r.v = v;
  r.stride_y = r.stride_u = r.stride_v = width;
  r.width = width;
  r.height = height;
  return r;
}

namespace {

bool littleEndian() {
  const std::uint32_t one = 1;
  std::uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

inline std::uint32_t load32(const std::uint8_t* p) {
  std::uint32_t w;
  std::memcpy(&w, p, 4);
  return w;
}

// Eight pixels from two words of each plane (little-endian byte order).
// The table index ((Y >> 4) << 12) | ((U >> 2) << 6) | (V >> 2) is built for
// two pixels at once in the two halves of a word: the even bytes (0, 2) by
// masking and shifting each plane's word once, the odd bytes (1, 3) the same
// way; then each half is one table load.  Per pixel about four ALU
// operations, a load and a store.
inline void classify4(const std::uint8_t* cells, std::uint32_t wy, std::uint32_t wu, std::uint32_t wv,
                      std::uint8_t* dst) {
  const std::uint32_t even = ((wy & 0x00F000F0u) << 8) | ((wu & 0x00FC00FCu) << 4) | ((wv & 0x00FC00FCu) >> 2);
  const std::uint32_t odd = (wy & 0xF000F000u) | ((wu & 0xFC00FC00u) >> 4) | ((wv & 0xFC00FC00u) >> 10);
  dst[0] = cells[even & 0xFFFFu];
  dst[1] = cells[odd & 0xFFFFu];
  dst[2] = cells[even >> 16];
  dst[3] = cells[odd >> 16];
}

inline std::uint8_t classify1(const std::uint8_t* cells, std::uint8_t y, std::uint8_t u, std::uint8_t v) {
  return cells[((std::uint32_t(y) & 0xF0u) << 8) | ((std::uint32_t(u) & 0xFCu) << 4) | (std::uint32_t(v) >> 2)];
}

}  // namespace

bool classify(const ColorTable& table, const YuvView& im, SegmentBuffers& out) {
  if (im.width <= 0 || im.height <= 0 || im.width > SegmentBuffers::kMaxWidth ||
      im.height > SegmentBuffers::kMaxHeight)
    return false;
  out.width = im.width;
  out.height = im.height;
  const std::uint8_t* cells = table.cells();
  std::uint8_t* dst = out.classes;
  const int w = im.width;
  const bool words = littleEndian();
  for (int y = 0; y < im.height; ++y) {
    const std::uint8_t* py = im.y + y * im.stride_y;
    const std::uint8_t* pu = im.u + y * im.stride_u;
    const std::uint8_t* pv = im.v + y * im.stride_v;
    int x = 0;
    if (words)
      for (; x + 8 <= w; x += 8) {
        classify4(cells, load32(py + x), load32(pu + x), load32(pv + x), dst + x);
        classify4(cells, load32(py + x + 4), load32(pu + x + 4), load32(pv + x + 4), dst + x + 4);
      }
    if (words)
      for (; x + 4 <= w; x += 4) classify4(cells, load32(py + x), load32(pu + x), load32(pv + x), dst + x);
    for (; x < w; ++x) dst[x] = classify1(cells, py[x], pu[x], pv[x]);
    dst += w;
  }
  return true;
}

void encodeRuns(SegmentBuffers& buf) {
  const int w = buf.width;
  std::uint32_t n = 0;
  buf.runs_dropped = 0;
  std::uint8_t keep[256];   // class -> gets runs (a table: one load per run)
  for (int c = 0; c < 256; ++c) keep[c] = c > 0 && c < 32 && (buf.run_classes >> c & 1u);
  std::uint8_t* row = buf.classes;
  for (int y = 0; y < buf.height; ++y, row += w) {
    buf.row_first[y] = static_cast<std::uint16_t>(n);
    // A stop byte after the row (the next row's first pixel, or the
    // padding after the last row), unlike the row's last pixel: every run
    // ends at a change of class, and the scan needs no bound check.
    const std::uint8_t saved = row[w];
    row[w] = static_cast<std::uint8_t>(row[w - 1] ^ 1u);
    int x = 0;
    while (x < w) {
      const std::uint8_t c = row[x];
      const int start = x;
      // Four bytes per step, then a word at a time over long runs.
      for (;;) {
        if (row[x + 1] != c) { x += 1; break; }
        if (row[x + 2] != c) { x += 2; break; }
        if (row[x + 3] != c) { x += 3; break; }
        if (row[x + 4] != c) { x += 4; break; }
        x += 4;
        const std::uint32_t all = 0x01010101u * c;
        while (load32(row + x + 1) == all) x += 4;
      }
      if (!keep[c]) continue;
      if (n >= SegmentBuffers::kMaxRuns) {
        ++buf.runs_dropped;
        continue;
      }
      Run& r = buf.runs[n];
      r.x0 = static_cast<std::uint8_t>(start);
      r.x1 = static_cast<std::uint8_t>(x);
      r.y = static_cast<std::uint8_t>(y);
      r.color = c;
      r.parent = static_cast<std::uint16_t>(n);
      ++n;
    }
    row[w] = saved;
  }
  buf.row_first[buf.height] = static_cast<std::uint16_t>(n);
  buf.num_runs = n;
}

void buildRegions(SegmentBuffers& buf) {
  Run* runs = buf.runs;
  // Union runs of the same class that overlap runs of the row above
  // (4-connectivity).  A parent always comes before its child in raster
  // order and the root of a set is its first run, so regions come out
  // ordered by their top-left run.  The merge walks both rows once, keeping
  // the current run of each in registers and loading only the one that
  // advances.
  for (int y = 1; y < buf.height; ++y) {
    std::uint32_t a = buf.row_first[y - 1];
    const std::uint32_t a_end = buf.row_first[y];
    std::uint32_t b = a_end;
    const std::uint32_t b_end = buf.row_first[y + 1];
    if (a >= a_end || b >= b_end) continue;
    const Run* ra = runs + a;
    Run* rb = runs + b;
    std::uint32_t a_x0 = ra->x0, a_x1 = ra->x1, a_c = ra->color;
    std::uint32_t b_x0 = rb->x0, b_x1 = rb->x1, b_c = rb->color;
    for (;;) {
      if (a_c == b_c && a_x0 < b_x1 && b_x0 < a_x1) {
        // The root of a: usually its parent already (one step).
        std::uint16_t pa = ra->parent;
        if (runs[pa].parent != pa) pa = findRoot(runs, pa);
        if (rb->parent == b) {
          rb->parent = pa;   // b not joined yet: the usual case, and pa < a < b
        } else {
          const std::uint16_t pb = findRoot(runs, static_cast<std::uint16_t>(b));
          if (pa < pb)
            runs[pb].parent = pa;
          else if (pb < pa)
            runs[pa].parent = pb;
        }
      }
      if (a_x1 <= b_x1) {
        if (++a == a_end) break;
        ++ra;
        a_x0 = ra->x0;
        a_x1 = ra->x1;
        a_c = ra->color;
      } else {
        if (++b == b_end) break;
        ++rb;
        b_x0 = rb->x0;
        b_x1 = rb->x1;
        b_c = rb->color;
      }
    }
  }

  for (int c = 0; c < ColorTable::kMaxClasses; ++c) buf.first_of_color[c] = Run::kNone;
  std::uint16_t last_of_color[ColorTable::kMaxClasses] = {};
  std::uint32_t nreg = 0;
  buf.regions_dropped = 0;
  // Runs in raster order: a run's parent comes before it and already knows
  // its region (the root's), so no root search is needed here.
  const std::uint32_t num_runs = buf.num_runs;
  for (std::uint32_t i = 0; i < num_runs; ++i) {
    Run& r = runs[i];
    const std::uint32_t x0 = r.x0, x1 = r.x1, y = r.y;
    Region* g;
    if (r.parent == i) {
      if (nreg >= SegmentBuffers::kMaxRegions) {
        ++buf.regions_dropped;
        r.region = Run::kNone;
        r.next = Run::kNone;
        continue;
      }
      const std::uint8_t color = r.color;
      r.region = static_cast<std::uint16_t>(nreg);
      g = &buf.regions[nreg];
      g->area = g->sum_x = g->sum_y = g->sum_xx = g->sum_yy = g->sum_xy = 0;
      g->x_min = static_cast<std::uint8_t>(x0);
      g->x_max = static_cast<std::uint8_t>(x1 - 1);
      g->y_min = g->y_max = static_cast<std::uint8_t>(y);
      g->color = color;
      g->reserved = 0;
      g->first_run = static_cast<std::uint16_t>(i);
      g->num_runs = 0;
      g->next_of_color = Run::kNone;
      g->reserved2 = static_cast<std::uint16_t>(i);   // last run while building
      if (buf.first_of_color[color] == Run::kNone)
        buf.first_of_color[color] = static_cast<std::uint16_t>(nreg);
      else
        buf.regions[last_of_color[color]].next_of_color = static_cast<std::uint16_t>(nreg);
      last_of_color[color] = static_cast<std::uint16_t>(nreg);
      ++nreg;
    } else {
      const std::uint16_t region = runs[r.parent].region;
      r.region = region;
      if (region == Run::kNone) {
        r.next = Run::kNone;
        continue;
      }
      g = &buf.regions[region];
      runs[g->reserved2].next = static_cast<std::uint16_t>(i);
      g->reserved2 = static_cast<std::uint16_t>(i);
      if (x0 < g->x_min) g->x_min = static_cast<std::uint8_t>(x0);
      if (x1 - 1 > g->x_max) g->x_max = static_cast<std::uint8_t>(x1 - 1);
      g->y_max = static_cast<std::uint8_t>(y);
    }
    r.next = Run::kNone;
    const std::uint32_t n = x1 - x0;
    const std::uint32_t sx = kPrefix.sum[x1] - kPrefix.sum[x0];
    g->area += n;
    g->sum_x += sx;
    g->sum_y += n * y;
    g->sum_xx += kPrefix.sum_sq[x1] - kPrefix.sum_sq[x0];
    g->sum_yy += n * y * y;
    g->sum_xy += sx * y;
    ++g->num_runs;
  }
  for (std::uint32_t k = 0; k < nreg; ++k) buf.regions[k].reserved2 = 0;
  buf.num_regions = nreg;
}

std::int32_t Region::centroidXQ8() const {
  return static_cast<std::int32_t>((std::uint64_t(sum_x) * 256 + area / 2) / area) + 128;
}
std::int32_t Region::centroidYQ8() const {
  return static_cast<std::int32_t>((std::uint64_t(sum_y) * 256 + area / 2) / area) + 128;
}

void Region::centralMoments(std::int64_t& mxx, std::int64_t& myy, std::int64_t& mxy) const {
  // sum((x - mean)^2) = sum_xx - sum_x^2 / n, in 1/256 px^2.
  const std::int64_t n = area;
  const std::int64_t sx = sum_x, sy = sum_y;
  mxx = (std::int64_t(sum_xx) * n - sx * sx) * 256 / n;
  myy = (std::int64_t(sum_yy) * n - sy * sy) * 256 / n;
  mxy = (std::int64_t(sum_xy) * n - sx * sy) * 256 / n;
}

}  // namespace hakobu::vision
