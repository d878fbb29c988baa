// Colour segmentation: class per pixel through a ColorTable, run-length
// encoding, connected regions (union-find over runs) with integer statistics.
//
// Three stages, each a function over caller-owned SegmentBuffers (no heap):
//   classify()     YUV image -> class image (one byte per pixel)
//   encodeRuns()   class image -> runs of equal class (class 0 makes none,
//                  nor classes outside SegmentBuffers::run_classes)
//   buildRegions() runs -> 4-connected regions of one class, with area,
//                  bounding box, centroid and second moments
// segment() runs all three.  Capacities are fixed; what does not fit is
// counted (runs_dropped, regions_dropped), never written out of bounds.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vision/color_table.h"

namespace hakobu::vision {

// Where the Y, U (=Cb) and V (=Cr) samples of an image are.
struct YuvView {
  const std::uint8_t* y = nullptr;
  const std::uint8_t* u = nullptr;   // Cb
  const std::uint8_t* v = nullptr;   // Cr
  int stride_y = 0, stride_u = 0, stride_v = 0;   // bytes from one row to the next
  int width = 0, height = 0;                      // px
};

// The robot's band layout (msg::CameraFrame::data, layer H): rows of six
// bands Y_LL, Cr, Cb, Y_LH, Y_HL, Y_HH of 208 bytes each.
YuvView bandView(const std::uint8_t* frame_data);
// Three planes, each `width` bytes per row.
YuvView planarView(const std::uint8_t* y, const std::uint8_t* u, const std::uint8_t* v,
                   int width, int height);

// One horizontal run of equal class: pixels [x0, x1) of row y.
struct Run {
  std::uint8_t x0, x1, y, color;
  std::uint16_t parent;   // union-find parent (index into runs)
  std::uint16_t region;   // region index once regions are built
  std::uint16_t next;     // next run of the same region (kNone at the end)
  std::uint16_t reserved;
  static constexpr std::uint16_t kNone = 0xFFFF;
};

// A connected region.  Sums are over pixel indices (x, y of the pixel's
// top-left corner); the helpers below turn them into centred quantities.
struct Region {
  std::uint32_t area;                       // px
  std::uint32_t sum_x, sum_y;               // sum of x, of y (px)
  std::uint32_t sum_xx, sum_yy, sum_xy;     // sums of products (px^2)
  std::uint8_t x_min, x_max, y_min, y_max;  // bounding box, inclusive (px)
  std::uint8_t color;                       // class index
  std::uint8_t reserved;
  std::uint16_t first_run;                  // runs of this region, linked by Run::next
  std::uint16_t num_runs;
  std::uint16_t next_of_color;              // next region of the same class (kNone)
  std::uint16_t reserved2;

  // Centroid measured from the top-left pixel's corner (1/256 px).
  std::int32_t centroidXQ8() const;
  std::int32_t centroidYQ8() const;
  // Central second moments times area: sum((x-cx)^2) etc. (1/256 px^2, summed).
  void centralMoments(std::int64_t& mxx_q8, std::int64_t& myy_q8, std::int64_t& mxy_q8) const;
};

struct SegmentBuffers {
  static constexpr int kMaxWidth = 240, kMaxHeight = 240;   // sums fit 32 bits; x1 fits a byte
  static constexpr std::size_t kMaxRuns = 16384;
  static constexpr std::size_t kMaxRegions = 8192;

  // Classes that get runs and regions (bit c; class 0 never does).  All by
  // default; a pipeline that only looks for lines of some classes sets
  // their bits and skips the union-find and statistics of the others.  The
  // class image is always complete.
  std::uint32_t run_classes = ~std::uint32_t{0};
  int width = 0, height = 0;                                // of the last image (px)
  // Row stride = width.  Four bytes more than the largest image: the run
  // encoder puts a stop byte after the last row and may read a word past it.
  alignas(4) std::uint8_t classes[kMaxWidth * kMaxHeight + 4];
  Run runs[kMaxRuns];
  std::uint32_t num_runs = 0;
  std::uint32_t runs_dropped = 0;        // runs that did not fit (count)
  std::uint16_t row_first[kMaxHeight + 1];   // runs of row y are [row_first[y], row_first[y+1])
  Region regions[kMaxRegions];
  std::uint32_t num_regions = 0;
  std::uint32_t regions_dropped = 0;     // regions that did not fit (count)
  std::uint16_t first_of_color[ColorTable::kMaxClasses];   // Region list heads (Run::kNone)

  std::uint8_t classAt(int x, int y) const { return classes[y * width + x]; }
};

// False (and nothing written) when the image is larger than the buffers.
bool classify(const ColorTable& table, const YuvView& image, SegmentBuffers& out);
void encodeRuns(SegmentBuffers& buf);
void buildRegions(SegmentBuffers& buf);
inline bool segment(const ColorTable& table, const YuvView& image, SegmentBuffers& buf) {
  if (!classify(table, image, buf)) return false;
  encodeRuns(buf);
  buildRegions(buf);
  return true;
}

}  // namespace hakobu::vision
