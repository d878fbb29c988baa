// Line segments from segmented frames, in integer arithmetic.
//
// For each region of a line colour (LineParams::color_mask):
//   - a region shaped like one bar (second moments: long, thin, filled) is
//     one piece, fitted from the region's run moments;
//   - any other region (lines of one colour crossing, meeting, touching) is
//     split by a coarse Hough vote over sampled run pixels: the strongest
//     band is fitted and removed, repeatedly ("peeling").
// A piece's ends come from its runs: the area beyond a point well inside
// the end divided by the local width gives the end to a fraction of a pixel.
// Collinear pieces of one colour separated by an occluder or a gap become
// one segment (flag kBridged).  Each end is then judged on the class image:
// valid only when the surface the tape lies on (the classes flanking the
// line) continues past the end; the image border, another class or
// unclassified pixels beyond the end make it invalid.
//
// Coordinates: the frame's own pixels, origin at the top-left pixel's
// corner, x right, y down, in 1/256 px.  Caller-owned LineBuffers, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vision/color_table.h"
#include "vision/segment.h"

namespace hakobu::vision {

struct LineParams {
  std::uint32_t color_mask = ~std::uint32_t{1};   // bit c: look for lines of class c (not 0)
  std::uint32_t min_pixels = 10;                  // smallest region considered (px)
  std::uint32_t max_region_pixels = 12000;        // larger regions are surfaces, not tape (px)
  std::int32_t min_length_q8 = 8 * 256;           // shortest segment (1/256 px)
  // Length / width at least (1/256; 1.6).  Not 3: the side line runs away
  // from a robot in front of the box, and from the ERS-7's low camera at
  // 400-800 mm it is foreshortened to 1-2.5 times its width (MuJoCo view
  // planning: the intersections were never seen from such starts).  The
  // fill test below still tells a bar from a blob.
  std::int32_t min_aspect_q8 = 410;
  std::int32_t max_width_q8 = 40 * 256;           // widest tape (1/256 px)
  std::int32_t bridge_angle_q12 = 330;            // collinear within (1/4096 rad, ~4.6 deg)
  std::int32_t bridge_offset_q8 = 3 * 256;        // lateral offset within max(this, width/2)
  std::int32_t bridge_gap_q8 = 48 * 256;          // gap at most (1/256 px) ...
  std::int32_t bridge_gap_widths = 6;             // ... and at most this many widths
  int max_peel = 4;                               // bands split from one region
  std::uint32_t max_peel_pixels = 2000;           // larger non-bar regions are not split (px)
  std::uint32_t min_peel_pixels = 40;             // nor smaller ones: too small for two lines (px)
  std::uint32_t max_peel_fill_percent = 45;       // nor those filling more of their bounding box (%)
};

enum class EndState : std::uint8_t {
  kFree,       // the tape's real end: the surface continues past it (valid)
  kBorder,     // runs into the image border
  kOccluded,   // another class or unclassified pixels beyond the end
  kUnknown,    // no surface seen beside the line to compare with
};

struct Line {
  std::int32_t x1_q8, y1_q8;   // end 1: smaller x (smaller y on a tie) (1/256 px)
  std::int32_t x2_q8, y2_q8;   // end 2 (1/256 px)
  std::int32_t width_q8;       // mean width across the line (1/256 px)
  std::int32_t angle_q12;      // atan2(y2 - y1, x2 - x1) (1/4096 rad)
  std::uint32_t pixels;        // pixels supporting the segment (count)
  std::uint16_t residual_q8;   // RMS distance of those pixels from the axis (1/256 px)
  std::uint8_t color;          // class index
  std::uint8_t flags;          // kValid1 | kValid2 | kBridged
  EndState end1, end2;
  std::uint16_t reserved;
  static constexpr std::uint8_t kValid1 = 1, kValid2 = 2, kBridged = 4;
};

// A fitted piece of a region (working storage; public so callers own it).
struct LinePiece {
  std::int64_t n, sx, sy, sxx, syy, sxy;   // moments of pixel indices (px, px^2)
  std::int32_t cx_q8, cy_q8;               // centroid (1/256 px, corner origin)
  std::int32_t c_q14, s_q14;               // axis direction (1/16384)
  std::int32_t lo_q8, hi_q8;               // ends along the axis from the centroid (1/256 px)
  std::int32_t width_q8, residual_q8;
  std::int32_t band_nx_q12, band_ny_q12, band_rho_q8, band_hw_q8;   // band; hw 0: whole region
  std::uint16_t region;
  std::uint8_t color;
  std::uint8_t bridged;
  EndState lo_state, hi_state;
  std::uint8_t alive;
  std::uint8_t reserved;
};

struct LineBuffers {
  static constexpr std::size_t kMaxLines = 64;
  static constexpr std::size_t kMaxPieces = 128;
  static constexpr int kAngles = 32;     // Hough normal directions over pi
  static constexpr int kRhoBins = 352;   // 1 px bins: the diagonal of 240x240 and margin
  Line lines[kMaxLines];
  std::uint32_t num_lines = 0;
  std::uint32_t dropped = 0;             // lines beyond kMaxLines (count)
  LinePiece pieces[kMaxPieces];
  std::uint32_t num_pieces = 0;
  std::uint32_t pieces_dropped = 0;
  std::uint16_t hough[kAngles][kRhoBins];
};

// Finds the segments of one segmented frame.  `table` gives class min areas.
void extractLines(const SegmentBuffers& seg, const ColorTable& table, const LineParams& params,
                  LineBuffers& out);

}  // namespace hakobu::vision
