#include "host-tests/vision/render.h"

#include <cstring>

#include "hal/ers7/robot.h"

namespace hakobu::vtest {

namespace {
const Yuv kProto[kNumSynth] = {
    {128, 128, 128},   // unclassified (never painted on purpose)
    {165, 116, 142},   // surface: cardboard
    {100, 104, 100},   // green floor
    {175, 58, 150},    // yellow
    {140, 78, 204},    // orange
    {150, 148, 196},   // pink
    {92, 186, 96},     // blue
};
const char* const kNames[kNumSynth] = {"unclassified", "unsaturated", "green", "yellow",
                                       "orange",       "pink",        "blue"};
const std::uint8_t kRgb[kNumSynth][3] = {{128, 128, 128}, {167, 152, 116}, {108, 191, 73},
                                         {188, 166, 13},  {235, 127, 52},  {235, 99, 163},
                                         {120, 158, 208}};
int absi(int v) { return v < 0 ? -v : v; }
}  // namespace

Yuv prototype(int cls) { return kProto[cls]; }

void makeSyntheticTable(vision::ColorTable& table) {
  vision::ColorClass cls[kNumSynth];
  for (int i = 0; i < kNumSynth; ++i) {
    std::memset(&cls[i], 0, sizeof cls[i]);
    cls[i].r = kRgb[i][0];
    cls[i].g = kRgb[i][1];
    cls[i].b = kRgb[i][2];
    std::strncpy(cls[i].name, kNames[i], sizeof cls[i].name - 1);
    cls[i].min_area = 8;
    cls[i].merge_density_q8 = 192;
  }
  table.setClasses(cls, kNumSynth);
  std::uint8_t* cells = table.cells();
  for (int y = 0; y < 16; ++y)
    for (int u = 0; u < 64; ++u)
      for (int v = 0; v < 64; ++v) {
        const int cy = y * 16 + 8, cu = u * 4 + 2, cv = v * 4 + 2;
        int best = 0, best_d = 1 << 30;
        for (int c = 1; c < kNumSynth; ++c) {
          const int dy = absi(cy - kProto[c].y), du = absi(cu - kProto[c].u),
                    dv = absi(cv - kProto[c].v);
          if (dy > 60 || du > 40 || dv > 40) continue;
          const int d = dy + 2 * (du + dv);
          if (d < best_d) {
            best_d = d;
            best = c;
          }
        }
        cells[(y << 12) | (u << 6) | v] = static_cast<std::uint8_t>(best);
      }
}

double sinApprox(double a) {
  // Reduce to [-pi, pi], then a Taylor series to 15th order.
  const double pi = ers7::kPi;
  while (a > pi) a -= 2 * pi;
  while (a < -pi) a += 2 * pi;
  double term = a, sum = a;
  const double a2 = a * a;
  for (int k = 1; k < 12; ++k) {
    term = -term * a2 / ((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
double cosApprox(double a) { return sinApprox(a + ers7::kPi / 2); }

Polygon quad(double x0, double y0, double x1, double y1, double x2, double y2, double x3, double y3,
             Yuv c) {
  Polygon p;
  p.n = 4;
  p.x[0] = x0, p.y[0] = y0, p.x[1] = x1, p.y[1] = y1;
  p.x[2] = x2, p.y[2] = y2, p.x[3] = x3, p.y[3] = y3;
  p.color = c;
  return p;
}

static double sqrtApprox(double v) {
  if (v <= 0) return 0;
  double r = v > 1 ? v : 1;
  for (int i = 0; i < 40; ++i) r = 0.5 * (r + v / r);
  return r;
}

Polygon tape(double x1, double y1, double x2, double y2, double w1, double w2, Yuv color) {
  const double dx = x2 - x1, dy = y2 - y1;
  const double len = sqrtApprox(dx * dx + dy * dy);
  const double nx = -dy / len, ny = dx / len;
  return quad(x1 + nx * w1 / 2, y1 + ny * w1 / 2, x2 + nx * w2 / 2, y2 + ny * w2 / 2,
              x2 - nx * w2 / 2, y2 - ny * w2 / 2, x1 - nx * w1 / 2, y1 - ny * w1 / 2, color);
}

void addTape(Scene& s, double x1, double y1, double x2, double y2, double w1, double w2, int cls,
             bool valid1, bool valid2) {
  s.polys.push_back(tape(x1, y1, x2, y2, w1, w2, prototype(cls)));
  TruthLine t;
  const bool swap = x2 < x1 || (x2 == x1 && y2 < y1);
  t.x1 = swap ? x2 : x1;
  t.y1 = swap ? y2 : y1;
  t.x2 = swap ? x1 : x2;
  t.y2 = swap ? y1 : y2;
  t.valid1 = swap ? valid2 : valid1;
  t.valid2 = swap ? valid1 : valid2;
  t.color = cls;
  t.width = (w1 + w2) / 2;
  s.truth.push_back(t);
}

Scene boxScene(double cx, double cy, double scale, double angle) {
  Scene s;
  s.background = prototype(kGreen);
  const double c = cosApprox(angle), sn = sinApprox(angle);
  // Box top 110 x 60 (scaled), lines inset so their ends lie on the surface.
  auto P = [&](double u, double v, double& x, double& y) {
    x = cx + scale * (u * c - v * sn);
    y = cy + scale * (u * sn + v * c);
  };
  double x[4], y[4];
  P(-55, -30, x[0], y[0]);
  P(55, -30, x[1], y[1]);
  P(55, 30, x[2], y[2]);
  P(-55, 30, x[3], y[3]);
  s.polys.push_back(quad(x[0], y[0], x[1], y[1], x[2], y[2], x[3], y[3], prototype(kSurface)));
  const double w = 5.0 * scale;
  double ax, ay, bx, by;
  P(-47, 20, ax, ay);
  P(47, 20, bx, by);
  addTape(s, ax, ay, bx, by, w, w, kPink, true, true);    // front line
  P(-47, -20, ax, ay);
  P(47, -20, bx, by);
  addTape(s, ax, ay, bx, by, w, w, kBlue, true, true);    // back line
  // Width-wise line nearer the right end, ending where it meets the others:
  // its ends touch the other lines, so they are not free ends.
  P(30, -20 + 2.5, ax, ay);
  P(30, 20 - 2.5, bx, by);
  addTape(s, ax, ay, bx, by, w, w, kOrange, false, false);
  return s;
}

bool allInside(const Scene& s, double margin) {
  for (const TruthLine& t : s.truth) {
    if (t.x1 < margin || t.x2 < margin || t.x1 > ers7::kImageWidth - margin || t.x2 > ers7::kImageWidth - margin)
      return false;
    if (t.y1 < margin || t.y2 < margin || t.y1 > ers7::kImageHeight - margin || t.y2 > ers7::kImageHeight - margin)
      return false;
  }
  return true;
}

std::vector<BenchFrame> benchFrames() {
  std::vector<BenchFrame> out;
  const double scales[] = {0.6, 0.8, 1.0, 1.25, 1.5};
  const double angles[] = {0.0, 0.45, -0.9, 1.3, 2.2};
  std::uint32_t seed = 100;
  for (double sc : scales)
    for (double an : angles) {
      Scene s = boxScene(104 + 6 * an, 80 - 4 * an, sc, an);
      if (!allInside(s, 3)) continue;
      out.push_back({s, 16, seed++});
    }
  return out;
}

namespace {
bool inside(const Polygon& p, double x, double y) {
  int pos = 0, neg = 0;
  for (int i = 0; i < p.n; ++i) {
    const int j = (i + 1) % p.n;
    const double cr = (p.x[j] - p.x[i]) * (y - p.y[i]) - (p.y[j] - p.y[i]) * (x - p.x[i]);
    if (cr > 0) ++pos;
    if (cr < 0) ++neg;
  }
  return pos == 0 || neg == 0;
}
}  // namespace

void render(const Scene& s, int noise, std::uint32_t seed, std::uint8_t* bands) {
  const int W = ers7::kImageWidth, H = ers7::kImageHeight;
  std::uint32_t rng = seed * 2654435761u + 12345u;
  auto next = [&rng]() {
    rng = rng * 1664525u + 1013904223u;
    return static_cast<int>(rng >> 24);   // 0..255
  };
  // Bounding boxes, so most pixels test few polygons and need no supersampling.
  std::vector<double> bx0(s.polys.size()), by0(s.polys.size()), bx1(s.polys.size()), by1(s.polys.size());
  for (std::size_t k = 0; k < s.polys.size(); ++k) {
    const Polygon& p = s.polys[k];
    bx0[k] = bx1[k] = p.x[0];
    by0[k] = by1[k] = p.y[0];
    for (int i = 1; i < p.n; ++i) {
      bx0[k] = p.x[i] < bx0[k] ? p.x[i] : bx0[k];
      bx1[k] = p.x[i] > bx1[k] ? p.x[i] : bx1[k];
      by0[k] = p.y[i] < by0[k] ? p.y[i] : by0[k];
      by1[k] = p.y[i] > by1[k] ? p.y[i] : by1[k];
    }
  }
  for (int py = 0; py < H; ++py) {
    std::uint8_t* row = bands + py * ers7::kRowStride;
    for (int px = 0; px < W; ++px) {
      int sy = 0, su = 0, sv = 0;
      // The topmost polygon covering the whole pixel, and whether any
      // polygon above it covers part of it.
      int full = -1;
      bool mixed = false;
      for (int k = static_cast<int>(s.polys.size()) - 1; k >= 0; --k) {
        if (bx1[k] < px || bx0[k] > px + 1 || by1[k] < py || by0[k] > py + 1) continue;
        const Polygon& p = s.polys[k];
        const bool all = inside(p, px, py) && inside(p, px + 1, py) && inside(p, px, py + 1) &&
                         inside(p, px + 1, py + 1);
        if (all) {
          full = k;
          break;
        }
        mixed = true;
        break;
      }
      if (!mixed) {
        const Yuv c = full >= 0 ? s.polys[full].color : s.background;
        sy = c.y * 16;
        su = c.u * 16;
        sv = c.v * 16;
      } else {
        for (int k = 0; k < 16; ++k) {
          const double x = px + ((k & 3) + 0.5) / 4.0, y = py + ((k >> 2) + 0.5) / 4.0;
          Yuv c = s.background;
          for (int q = static_cast<int>(s.polys.size()) - 1; q >= 0; --q) {
            if (bx1[q] < x || bx0[q] > x || by1[q] < y || by0[q] > y) continue;
            if (inside(s.polys[q], x, y)) {
              c = s.polys[q].color;
              break;
            }
          }
          sy += c.y;
          su += c.u;
          sv += c.v;
        }
      }
      int yy = (sy + 8) / 16, uu = (su + 8) / 16, vv = (sv + 8) / 16;
      if (noise > 0) {
        // Sum of two uniforms: a triangular distribution of +-noise levels.
        yy += ((next() + next() - 255) * noise) / 255;
        uu += ((next() + next() - 255) * noise) / 255;
        vv += ((next() + next() - 255) * noise) / 255;
      }
      auto clamp = [](int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); };
      row[ers7::kBandY * W + px] = clamp(yy);
      row[ers7::kBandCr * W + px] = clamp(vv);
      row[ers7::kBandCb * W + px] = clamp(uu);
      row[ers7::kBandYLH * W + px] = 128;
      row[ers7::kBandYHL * W + px] = 128;
      row[ers7::kBandYHH * W + px] = 128;
    }
  }
}

}  // namespace hakobu::vtest
