// Synthetic ERS-7 frames with exact ground truth, for the vision tests and
// the benchmark: box tops (a surface quadrilateral) carrying tape lines,
// occluders, shadows, on a green floor, rendered 4x4-supersampled into the
// robot's band layout, with deterministic noise.  Plain double arithmetic
// (no libm), so host and qemu-mipsel render the same bytes.
#pragma once

#include <cstdint>
#include <vector>

#include "vision/color_table.h"

namespace hakobu::vtest {

struct Yuv {
  std::uint8_t y, u, v;
};

// Class prototypes of the synthetic colour table (indices as default.col).
enum SynthClass : std::uint8_t { kUnclassified, kSurface, kGreen, kYellow, kOrange, kPink, kBlue, kNumSynth };
Yuv prototype(int cls);
// The tape colours: the classes the tests look for lines in.
constexpr std::uint32_t kTapeMask = (1u << kYellow) | (1u << kOrange) | (1u << kPink) | (1u << kBlue);
constexpr Yuv kShadow = {38, 128, 128};   // dark: no class
void makeSyntheticTable(vision::ColorTable& table);

struct Polygon {
  int n = 0;
  double x[8], y[8];   // convex, either winding (px, corner origin)
  Yuv color;
};

struct TruthLine {
  double x1, y1, x2, y2;   // centre-line ends (px), end 1 = smaller x (then y)
  bool valid1, valid2;
  int color;
  double width;            // mean width (px)
};

struct Scene {
  Yuv background = {100, 110, 100};
  std::vector<Polygon> polys;     // painted in order, later on top
  std::vector<TruthLine> truth;
};

// A tape strip from (x1,y1) to (x2,y2), width w1 at end 1 and w2 at end 2.
Polygon tape(double x1, double y1, double x2, double y2, double w1, double w2, Yuv color);
Polygon quad(double x0, double y0, double x1, double y1, double x2, double y2, double x3, double y3, Yuv c);
// Adds a tape strip and its truth (ends valid unless told otherwise).
void addTape(Scene& s, double x1, double y1, double x2, double y2, double w1, double w2, int cls,
             bool valid1, bool valid2);

double sinApprox(double a);
double cosApprox(double a);

// A box top seen from (scale ~ 1/distance), rotated by angle (rad), with the
// three lines of the design: front (pink), back (blue), width-wise (orange).
Scene boxScene(double cx, double cy, double scale, double angle);

// The synthetic frames of the benchmark: box tops at several distances
// (scales) and angles, every line end inside the image, with noise.
struct BenchFrame {
  Scene scene;
  int noise;
  std::uint32_t seed;
};
std::vector<BenchFrame> benchFrames();
// Every truth end at least `margin` px inside the image.
bool allInside(const Scene& s, double margin);

// Renders into the 208x160 band layout (bands: ers7::kFrameBytes bytes).
// noise: amplitude of the per-sample noise (levels, 0 for none).
void render(const Scene& s, int noise, std::uint32_t seed, std::uint8_t* bands);

}  // namespace hakobu::vtest
