#include "vision/segment.h"

#include <cstring>

#include "hal/ers7/robot.h"

namespace hakobu::vision {
namespace {

// kSum[k] = 0 + 1 + ... + (k-1); kSumSq[k] = 0 + 1 + ... + (k-1)^2.
struct PrefixSums {
  std::uint32_t sum[SegmentBuffers::kMaxWidth + 1];
  std::uint32_t sum_sq[SegmentBuffers::kMaxWidth + 1];
  constexpr PrefixSums() : sum(), sum_sq() {
    for (std::uint32_t k = 1; k <= SegmentBuffers::kMaxWidth; ++k) {
      sum[k] = sum[k - 1] + (k - 1);
      sum_sq[k] = sum_sq[k - 1] + (k - 1) * (k - 1);
    }
  }
};
constexpr PrefixSums kPrefix;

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

// Four pixels from one word of each plane (little-endian byte order): the
// table index ((Y >> 4) << 12) | ((U >> 2) << 6) | (V >> 2) by shifts and
// masks, three loads instead of twelve.
inline void classify4(const std::uint8_t* cells, std::uint32_t wy, std::uint32_t wu, std::uint32_t wv,
                      std::uint8_t* dst) {
  dst[0] = cells[((wy & 0xF0u) << 8) | ((wu & 0xFCu) << 4) | ((wv & 0xFCu) >> 2)];
  dst[1] = cells[(wy & 0xF000u) | ((wu >> 4) & 0xFC0u) | ((wv >> 10) & 0x3Fu)];
  dst[2] = cells[((wy >> 8) & 0xF000u) | ((wu >> 12) & 0xFC0u) | ((wv >> 18) & 0x3Fu)];
  dst[3] = cells[((wy >> 16) & 0xF000u) | ((wu >> 20) & 0xFC0u) | (wv >> 26)];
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
  const std::uint8_t* row = buf.classes;
  for (int y = 0; y < buf.height; ++y, row += w) {
    buf.row_first[y] = static_cast<std::uint16_t>(n);
    int x = 0;
    while (x < w) {
      const std::uint8_t c = row[x];
      const int start = x;
      ++x;
      // Up to a word boundary byte by byte, then four equal bytes at a time.
      while (x < w && (x & 3) != 0 && row[x] == c) ++x;
      if ((x & 3) == 0) {
        const std::uint32_t all = 0x01010101u * c;
        while (x + 4 <= w && load32(row + x) == all) x += 4;
      }
      while (x < w && row[x] == c) ++x;
      if (c == 0) continue;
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
  }
  buf.row_first[buf.height] = static_cast<std::uint16_t>(n);
  buf.num_runs = n;
}

void buildRegions(SegmentBuffers& buf) {
  Run* runs = buf.runs;
  // Union runs of the same class that overlap runs of the row above
  // (4-connectivity).  The root of a set is always its first run in raster
  // order, so regions come out ordered by their top-left run.
  for (int y = 1; y < buf.height; ++y) {
    std::uint32_t a = buf.row_first[y - 1];
    const std::uint32_t a_end = buf.row_first[y];
    std::uint32_t b = buf.row_first[y];
    const std::uint32_t b_end = buf.row_first[y + 1];
    while (a < a_end && b < b_end) {
      Run& ra = runs[a];
      Run& rb = runs[b];
      if (ra.color == rb.color && ra.x0 < rb.x1 && rb.x0 < ra.x1) {
        const std::uint16_t pa = findRoot(runs, static_cast<std::uint16_t>(a));
        if (rb.parent == b) {
          rb.parent = pa;   // b not joined yet: the usual case, and pa < a < b
        } else {
          const std::uint16_t pb = findRoot(runs, static_cast<std::uint16_t>(b));
          if (pa < pb)
            runs[pb].parent = pa;
          else if (pb < pa)
            runs[pa].parent = pb;
        }
      }
      if (ra.x1 <= rb.x1)
        ++a;
      else
        ++b;
    }
  }

  for (int c = 0; c < ColorTable::kMaxClasses; ++c) buf.first_of_color[c] = Run::kNone;
  std::uint16_t last_of_color[ColorTable::kMaxClasses] = {};
  std::uint32_t nreg = 0;
  buf.regions_dropped = 0;
  // Runs are visited in raster order: a run's root comes before it.
  for (std::uint32_t i = 0; i < buf.num_runs; ++i) {
    Run& r = runs[i];
    const std::uint16_t root = findRoot(runs, static_cast<std::uint16_t>(i));
    Region* g;
    if (root == i) {
      if (nreg >= SegmentBuffers::kMaxRegions) {
        ++buf.regions_dropped;
        r.region = Run::kNone;
        r.next = Run::kNone;
        continue;
      }
      r.region = static_cast<std::uint16_t>(nreg);
      g = &buf.regions[nreg];
      g->area = g->sum_x = g->sum_y = g->sum_xx = g->sum_yy = g->sum_xy = 0;
      g->x_min = r.x0;
      g->x_max = static_cast<std::uint8_t>(r.x1 - 1);
      g->y_min = g->y_max = r.y;
      g->color = r.color;
      g->reserved = 0;
      g->first_run = static_cast<std::uint16_t>(i);
      g->num_runs = 0;
      g->next_of_color = Run::kNone;
      g->reserved2 = static_cast<std::uint16_t>(i);   // last run while building
      if (buf.first_of_color[r.color] == Run::kNone)
        buf.first_of_color[r.color] = static_cast<std::uint16_t>(nreg);
      else
        buf.regions[last_of_color[r.color]].next_of_color = static_cast<std::uint16_t>(nreg);
      last_of_color[r.color] = static_cast<std::uint16_t>(nreg);
      ++nreg;
    } else {
      r.region = runs[root].region;
      if (r.region == Run::kNone) {
        r.next = Run::kNone;
        continue;
      }
      g = &buf.regions[r.region];
      runs[g->reserved2].next = static_cast<std::uint16_t>(i);
      g->reserved2 = static_cast<std::uint16_t>(i);
      if (r.x0 < g->x_min) g->x_min = r.x0;
      if (r.x1 - 1 > g->x_max) g->x_max = static_cast<std::uint8_t>(r.x1 - 1);
      g->y_max = r.y;
    }
    r.next = Run::kNone;
    const std::uint32_t n = static_cast<std::uint32_t>(r.x1 - r.x0);
    const std::uint32_t sx = kPrefix.sum[r.x1] - kPrefix.sum[r.x0];
    const std::uint32_t y = r.y;
    g->area += n;
    g->sum_x += sx;
    g->sum_y += n * y;
    g->sum_xx += kPrefix.sum_sq[r.x1] - kPrefix.sum_sq[r.x0];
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
