// Segmentation: lookup per pixel, runs, regions against brute force, and no
// heap allocation per frame.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/alloc_count.h"
#include "host-tests/vision/render.h"
#include "vision/segment.h"

using namespace hakobu;
using namespace hakobu::vision;

namespace {

struct Fixture {
  ColorTable table;
  std::vector<std::uint8_t> frame = std::vector<std::uint8_t>(ers7::kFrameBytes);
  SegmentBuffers buf;
};

std::unique_ptr<Fixture> makeFixture(const vtest::Scene& s, int noise, std::uint32_t seed) {
  auto f = std::make_unique<Fixture>();
  vtest::makeSyntheticTable(f->table);
  vtest::render(s, noise, seed, f->frame.data());
  return f;
}

// Brute-force 4-connected labelling by flood fill over the class image.
struct Blob {
  std::uint32_t area = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int x_min = 1 << 20, x_max = -1, y_min = 1 << 20, y_max = -1, color = 0;
};
std::vector<Blob> floodFill(const SegmentBuffers& b) {
  const int w = b.width, h = b.height;
  std::vector<int> label(static_cast<std::size_t>(w) * h, -1);
  std::vector<Blob> blobs;
  std::vector<int> stack;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int c = b.classAt(x, y);
      if (c == 0 || label[y * w + x] >= 0) continue;
      const int id = static_cast<int>(blobs.size());
      blobs.emplace_back();
      Blob& g = blobs.back();
      g.color = c;
      stack.assign(1, y * w + x);
      label[y * w + x] = id;
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        const int px = p % w, py = p / w;
        g.area++;
        g.sx += px;
        g.sy += py;
        g.sxx += px * px;
        g.syy += py * py;
        g.sxy += px * py;
        g.x_min = std::min(g.x_min, px);
        g.x_max = std::max(g.x_max, px);
        g.y_min = std::min(g.y_min, py);
        g.y_max = std::max(g.y_max, py);
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (auto& d : nb) {
          const int qx = px + d[0], qy = py + d[1];
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const int q = qy * w + qx;
          if (label[q] < 0 && b.classAt(qx, qy) == c) {
            label[q] = id;
            stack.push_back(q);
          }
        }
      }
    }
  return blobs;
}

void checkSegmentation(const Fixture& f) {
  const SegmentBuffers& b = f.buf;
  const YuvView im = bandView(f.frame.data());
  // Every pixel is the table lookup of its Y, U=Cb, V=Cr.
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      const std::uint8_t* row = f.frame.data() + y * ers7::kRowStride;
      const std::uint8_t Y = row[x], V = row[ers7::kImageWidth + x], U = row[2 * ers7::kImageWidth + x];
      ASSERT_EQ(b.classAt(x, y), f.table.cells()[((Y >> 4) << 12) | ((U >> 2) << 6) | (V >> 2)])
          << x << "," << y;
    }
  (void)im;
  // Runs: in raster order, maximal, covering exactly the classified pixels.
  std::vector<std::uint8_t> painted(static_cast<std::size_t>(b.width) * b.height, 0);
  for (std::uint32_t i = 0; i < b.num_runs; ++i) {
    const Run& r = b.runs[i];
    ASSERT_LT(r.x0, r.x1);
    ASSERT_NE(r.color, 0);
    for (int x = r.x0; x < r.x1; ++x) {
      ASSERT_EQ(b.classAt(x, r.y), r.color);
      painted[r.y * b.width + x] = r.color;
    }
    if (r.x0 > 0) {
      ASSERT_NE(b.classAt(r.x0 - 1, r.y), r.color);
    }
    if (r.x1 < b.width) {
      ASSERT_NE(b.classAt(r.x1, r.y), r.color);
    }
    ASSERT_GE(i, b.row_first[r.y]);
    ASSERT_LT(i, b.row_first[r.y + 1]);
  }
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) ASSERT_EQ(painted[y * b.width + x], b.classAt(x, y));
  // Regions equal flood-fill blobs, in the same (raster) order.
  const auto blobs = floodFill(b);
  ASSERT_EQ(b.regions_dropped, 0u);
  ASSERT_EQ(b.num_regions, blobs.size());
  for (std::size_t k = 0; k < blobs.size(); ++k) {
    const Region& g = b.regions[k];
    const Blob& e = blobs[k];
    ASSERT_EQ(g.color, e.color) << k;
    ASSERT_EQ(g.area, e.area) << k;
    ASSERT_EQ(g.sum_x, e.sx);
    ASSERT_EQ(g.sum_y, e.sy);
    ASSERT_EQ(g.sum_xx, e.sxx);
    ASSERT_EQ(g.sum_yy, e.syy);
    ASSERT_EQ(g.sum_xy, e.sxy);
    ASSERT_EQ(g.x_min, e.x_min);
    ASSERT_EQ(g.x_max, e.x_max);
    ASSERT_EQ(g.y_min, e.y_min);
    ASSERT_EQ(g.y_max, e.y_max);
    std::uint32_t area = 0, n = 0;
    for (std::uint16_t r = g.first_run; r != Run::kNone; r = b.runs[r].next, ++n) {
      ASSERT_EQ(b.runs[r].region, k);
      area += b.runs[r].x1 - b.runs[r].x0;
    }
    ASSERT_EQ(n, g.num_runs);
    ASSERT_EQ(area, g.area);
  }
  // Per-class lists hold every region of the class once.
  std::uint32_t listed = 0;
  for (int c = 0; c < ColorTable::kMaxClasses; ++c)
    for (std::uint16_t k = b.first_of_color[c]; k != Run::kNone; k = b.regions[k].next_of_color) {
      ASSERT_EQ(b.regions[k].color, c);
      ++listed;
    }
  ASSERT_EQ(listed, b.num_regions);
}

}  // namespace

TEST(Segment, SyntheticBoxCleanAndNoisy) {
  for (int noise : {0, 12, 40}) {
    auto f = makeFixture(vtest::boxScene(104, 80, 1.4, 0.3), noise, 7);
    ASSERT_TRUE(segment(f->table, bandView(f->frame.data()), f->buf));
    checkSegmentation(*f);
    EXPECT_GE(f->buf.num_regions, 4u);
  }
}

TEST(Segment, PlanarEqualsBands) {
  auto f = makeFixture(vtest::boxScene(90, 70, 1.0, -0.5), 20, 3);
  ASSERT_TRUE(segment(f->table, bandView(f->frame.data()), f->buf));
  const int w = ers7::kImageWidth, h = ers7::kImageHeight;
  std::vector<std::uint8_t> Y(w * h), U(w * h), V(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* row = f->frame.data() + y * ers7::kRowStride;
      Y[y * w + x] = row[x];
      V[y * w + x] = row[w + x];
      U[y * w + x] = row[2 * w + x];
    }
  auto g = std::make_unique<SegmentBuffers>();
  ASSERT_TRUE(segment(f->table, planarView(Y.data(), U.data(), V.data(), w, h), *g));
  EXPECT_EQ(std::memcmp(f->buf.classes, g->classes, w * h), 0);
  EXPECT_EQ(f->buf.num_runs, g->num_runs);
  EXPECT_EQ(f->buf.num_regions, g->num_regions);
}

TEST(Segment, RejectsOversizedImage) {
  auto f = std::make_unique<Fixture>();
  std::uint8_t px[4] = {};
  YuvView v = planarView(px, px, px, SegmentBuffers::kMaxWidth + 1, 1);
  EXPECT_FALSE(classify(f->table, v, f->buf));
}

TEST(Segment, RunCapacityOverflowIsCountedNotWritten) {
  // A checkerboard of two classes: one run per pixel, more than fit.
  auto f = std::make_unique<Fixture>();
  vtest::makeSyntheticTable(f->table);
  const int w = 208, h = 160;
  std::vector<std::uint8_t> Y(w * h), U(w * h), V(w * h);
  for (int i = 0; i < w * h; ++i) {
    const vtest::Yuv c = vtest::prototype(((i % w) + (i / w)) % 2 ? vtest::kPink : vtest::kBlue);
    Y[i] = c.y, U[i] = c.u, V[i] = c.v;
  }
  ASSERT_TRUE(segment(f->table, planarView(Y.data(), U.data(), V.data(), w, h), f->buf));
  EXPECT_EQ(f->buf.num_runs, SegmentBuffers::kMaxRuns);
  EXPECT_EQ(f->buf.runs_dropped, static_cast<std::uint32_t>(w * h) - SegmentBuffers::kMaxRuns);
  EXPECT_EQ(f->buf.num_regions, SegmentBuffers::kMaxRegions);
  EXPECT_GT(f->buf.regions_dropped, 0u);
}

TEST(Segment, NoHeapAllocationPerFrame) {
  auto f = makeFixture(vtest::boxScene(104, 80, 1.2, 0.1), 20, 5);
  const YuvView im = bandView(f->frame.data());
  ASSERT_TRUE(segment(f->table, im, f->buf));   // warm-up
  const long before = vtest::allocationCount();
  bool ok = true;
  for (int i = 0; i < 5; ++i) ok = segment(f->table, im, f->buf) && ok;
  const long after = vtest::allocationCount();
  EXPECT_TRUE(ok);
  EXPECT_EQ(after - before, 0) << "operator new called during segmentation";
  // The counter itself works.
  auto* p = new int(3);
  EXPECT_EQ(vtest::allocationCount() - after, 1);
  delete p;
}

// The run encoder (stop byte after each row, word steps over long runs)
// against a naive scan, for widths that are and are not multiples of four,
// short and long runs, and the last pixel of the buffer in a run.
TEST(Segment, RunsMatchNaiveScanForEveryWidth) {
  auto b = std::make_unique<SegmentBuffers>();
  std::uint32_t rng = 12345;
  auto next = [&rng] { return rng = rng * 1664525u + 1013904223u; };
  for (int w : {1, 2, 3, 4, 5, 7, 8, 13, 207, 208, 240}) {
    for (int h : {1, 2, 5, 240}) {
      b->width = w;
      b->height = h;
      b->run_classes = ~std::uint32_t{0};
      // Runs of random class (0..5) and random length (1..40).
      for (int i = 0; i < w * h;) {
        const std::uint8_t c = static_cast<std::uint8_t>(next() >> 29) % 6;
        for (int n = 1 + static_cast<int>(next() >> 27) % 40; n > 0 && i < w * h; --n) b->classes[i++] = c;
      }
      encodeRuns(*b);
      std::uint32_t k = 0;
      bool same = true;
      for (int y = 0; y < h && same; ++y) {
        same = b->row_first[y] == k;
        for (int x = 0; x < w && same;) {
          const std::uint8_t c = b->classes[y * w + x];
          int e = x + 1;
          while (e < w && b->classes[y * w + e] == c) ++e;
          if (c != 0) {
            const vision::Run& r = b->runs[k++];
            same = r.x0 == x && r.x1 == e && r.y == y && r.color == c;
          }
          x = e;
        }
      }
      EXPECT_TRUE(same) << w << "x" << h;
      EXPECT_EQ(b->num_runs, k) << w << "x" << h;
    }
  }
}

// run_classes: runs and regions only of the chosen classes; those regions
// are the same as with every class, and the class image is complete.
TEST(Segment, RunClassesRestrictRunsAndRegionsOnly) {
  auto f = makeFixture(vtest::boxScene(104, 80, 1.4, 0.3), 12, 7);
  ASSERT_TRUE(segment(f->table, bandView(f->frame.data()), f->buf));
  auto g = std::make_unique<SegmentBuffers>();
  g->run_classes = vtest::kTapeMask;
  ASSERT_TRUE(segment(f->table, bandView(f->frame.data()), *g));
  const int n = f->buf.width * f->buf.height;
  EXPECT_EQ(std::memcmp(f->buf.classes, g->classes, static_cast<std::size_t>(n)), 0);
  for (std::uint32_t i = 0; i < g->num_runs; ++i) EXPECT_TRUE(vtest::kTapeMask >> g->runs[i].color & 1u);
  EXPECT_LT(g->num_runs, f->buf.num_runs);
  std::uint32_t tape_regions = 0;
  for (int c = 1; c < ColorTable::kMaxClasses; ++c) {
    std::uint16_t a = f->buf.first_of_color[c], b = g->first_of_color[c];
    if (!(vtest::kTapeMask >> c & 1u)) {
      EXPECT_EQ(b, vision::Run::kNone) << "class " << c;
      continue;
    }
    for (; a != vision::Run::kNone && b != vision::Run::kNone;
         a = f->buf.regions[a].next_of_color, b = g->regions[b].next_of_color, ++tape_regions) {
      const Region &ra = f->buf.regions[a], &rb = g->regions[b];
      EXPECT_EQ(ra.area, rb.area);
      EXPECT_EQ(ra.sum_x, rb.sum_x);
      EXPECT_EQ(ra.sum_yy, rb.sum_yy);
      EXPECT_EQ(ra.sum_xy, rb.sum_xy);
      EXPECT_EQ(ra.x_min, rb.x_min);
      EXPECT_EQ(ra.y_max, rb.y_max);
      EXPECT_EQ(ra.num_runs, rb.num_runs);
    }
    EXPECT_EQ(a, vision::Run::kNone) << "class " << c;
    EXPECT_EQ(b, vision::Run::kNone) << "class " << c;
  }
  EXPECT_EQ(g->num_regions, tape_regions);
  EXPECT_GE(tape_regions, 4u);
}
