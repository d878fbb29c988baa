// make bench, vision section, host side (tools/bench/vision.sh drives it).
//
//   bench_vision_opencv prepare DIR
//       writes the real frames (when ../shared/data is there) as raw band
//       files DIR/real<k>.raw and lists them
//   bench_vision_opencv count-opencv [--tm F --col F RAW...]
//       the OpenCV reference pipeline over the same frames as
//       bench_vision_insns, marked as stage 5 for the counting plugin
//   bench_vision_opencv report --mips FILE --x86-hakobu FILE --x86-opencv FILE
//                              --json OUT [--tm F --col F RAW...]
//       host time of both pipelines in this process (cv::setNumThreads(1)),
//       endpoint accuracy of both on the synthetic frames with truth, the
//       plugin's counts; prints a table, writes the JSON.
//
// The OpenCV pipeline per frame: the band rows merged into a 3-channel
// Mat, then per line colour cv::inRange (the class's box in YUV, from the
// table's cells), cv::connectedComponentsWithStats, and
// cv::createLineSegmentDetector on the mask.  LSD finds the two edges of a
// tape; its centre line for the accuracy figure is the mean of the two
// edges nearest the truth (helped by the truth: generous to OpenCV).
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/render.h"
#include "tools/imageio/imageio.h"
#include "vision/lines.h"
#include "vision/segment.h"

using namespace hakobu;

namespace {

void mark(long stage) { syscall(SYS_getpid, 0x48414b42L, stage); }

struct Frame {
  std::vector<std::uint8_t> bands;
  const vision::ColorTable* table;
  vision::LineParams params;
  const vtest::Scene* truth;   // synthetic frames only
};

struct ClassBox {
  int cls;
  cv::Scalar lo, hi;
};

std::vector<ClassBox> boxesOf(const vision::ColorTable& t, std::uint32_t mask) {
  std::vector<ClassBox> out;
  for (int c = 1; c < t.numClasses(); ++c) {
    if (!(mask >> c & 1u)) continue;
    int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
    bool any = false;
    for (std::uint32_t i = 0; i < vision::ColorTable::kCells; ++i)
      if (t.cells()[i] == c) {
        any = true;
        const int y = (i >> 12) << 4, u = ((i >> 6) & 63) << 2, v = (i & 63) << 2;
        lo[0] = std::min(lo[0], y), hi[0] = std::max(hi[0], y + 15);
        lo[1] = std::min(lo[1], u), hi[1] = std::max(hi[1], u + 3);
        lo[2] = std::min(lo[2], v), hi[2] = std::max(hi[2], v + 3);
      }
    if (any) out.push_back({c, cv::Scalar(lo[0], lo[1], lo[2]), cv::Scalar(hi[0], hi[1], hi[2])});
  }
  return out;
}

struct OcvSeg {
  int cls;
  cv::Vec4f s;
};

struct OpenCvPipeline {
  cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector(cv::LSD_REFINE_STD);
  cv::Mat yuv, mask, labels, stats, centroids;
  std::vector<cv::Vec4f> segs;
  std::vector<OcvSeg> out;
  std::size_t components = 0;
  void run(const std::uint8_t* bands, const std::vector<ClassBox>& boxes) {
    const int W = ers7::kImageWidth, H = ers7::kImageHeight;
    cv::Mat y(H, W, CV_8UC1, const_cast<std::uint8_t*>(bands + ers7::kBandY * W), ers7::kRowStride);
    cv::Mat u(H, W, CV_8UC1, const_cast<std::uint8_t*>(bands + ers7::kBandCb * W), ers7::kRowStride);
    cv::Mat v(H, W, CV_8UC1, const_cast<std::uint8_t*>(bands + ers7::kBandCr * W), ers7::kRowStride);
    cv::Mat planes[3] = {y, u, v};
    cv::merge(planes, 3, yuv);
    out.clear();
    components = 0;
    for (const ClassBox& b : boxes) {
      cv::inRange(yuv, b.lo, b.hi, mask);
      components += static_cast<std::size_t>(cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4, CV_32S));
      segs.clear();
      lsd->detect(mask, segs);
      for (const cv::Vec4f& s : segs) out.push_back({b.cls, s});
    }
  }
};

struct Hakobu {
  vision::SegmentBuffers seg;
  vision::LineBuffers lines;
  void run(const Frame& f) {
    seg.run_classes = f.params.color_mask;   // as the Vision object (and OpenCV: the line colours)
    vision::segment(*f.table, vision::bandView(f.bands.data()), seg);
    vision::extractLines(seg, *f.table, f.params, lines);
  }
};

bool loadFrames(int argc, char** argv, int first, std::vector<Frame>& frames, vision::ColorTable& synth_table,
                vision::ColorTable& real_table, std::vector<vtest::BenchFrame>& synth, std::string& err) {
  vtest::makeSyntheticTable(synth_table);
  synth = vtest::benchFrames();
  for (const vtest::BenchFrame& b : synth) {
    Frame f;
    f.bands.resize(ers7::kFrameBytes);
    vtest::render(b.scene, b.noise, b.seed, f.bands.data());
    f.table = &synth_table;
    f.params.color_mask = vtest::kTapeMask;
    f.truth = &b.scene;
    frames.push_back(std::move(f));
  }
  const char *tm = nullptr, *col = nullptr;
  std::vector<const char*> raws;
  for (int i = first; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tm") && i + 1 < argc) tm = argv[++i];
    else if (!std::strcmp(argv[i], "--col") && i + 1 < argc) col = argv[++i];
    else if (argv[i][0] == '-' && argv[i][1] == '-' && i + 1 < argc) ++i;   // the report's own options
    else raws.push_back(argv[i]);
  }
  if (raws.empty()) return true;
  vision::LoadError e;
  if (!tm || !col || !real_table.load(tm, col, e)) {
    err = tm && col ? e.text : "raw frames need --tm and --col";
    return false;
  }
  std::uint32_t mask = 0;
  for (const char* name : {"yellow", "orange", "pink", "blue"})
    if (real_table.findClass(name) > 0) mask |= 1u << real_table.findClass(name);
  for (const char* path : raws) {
    Frame f;
    if (!imageio::readBandRaw(path, f.bands, err)) return false;
    f.table = &real_table;
    f.params.color_mask = mask;
    f.truth = nullptr;
    frames.push_back(std::move(f));
  }
  return true;
}

double dist(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

// Endpoint error of the OpenCV output for one truth line; < 0 when missed.
double opencvError(const std::vector<OcvSeg>& segs, const vtest::TruthLine& t) {
  const double dx = t.x2 - t.x1, dy = t.y2 - t.y1, len = std::hypot(dx, dy);
  const double ux = dx / len, uy = dy / len;
  struct Cand {
    double x1, y1, x2, y2, length;
  };
  std::vector<Cand> c;
  for (const OcvSeg& s : segs) {
    if (s.cls != t.color) continue;
    double x1 = s.s[0], y1 = s.s[1], x2 = s.s[2], y2 = s.s[3];
    if ((x2 - x1) * ux + (y2 - y1) * uy < 0) std::swap(x1, x2), std::swap(y1, y2);
    const double l = std::hypot(x2 - x1, y2 - y1);
    if (l < 4) continue;
    const double cosang = ((x2 - x1) * ux + (y2 - y1) * uy) / l;
    if (cosang < std::cos(10 * ers7::kPi / 180)) continue;
    const double mx = (x1 + x2) / 2 - t.x1, my = (y1 + y2) / 2 - t.y1;
    const double off = std::fabs(-mx * uy + my * ux);
    if (off > t.width / 2 + 2.5) continue;
    c.push_back({x1, y1, x2, y2, l});
  }
  if (c.empty()) return -1;
  std::sort(c.begin(), c.end(), [](const Cand& a, const Cand& b) { return a.length > b.length; });
  double x1 = c[0].x1, y1 = c[0].y1, x2 = c[0].x2, y2 = c[0].y2;
  if (c.size() > 1) {
    x1 = (x1 + c[1].x1) / 2, y1 = (y1 + c[1].y1) / 2, x2 = (x2 + c[1].x2) / 2, y2 = (y2 + c[1].y2) / 2;
  }
  return std::max(dist(x1, y1, t.x1, t.y1), dist(x2, y2, t.x2, t.y2));
}

double hakobuError(const vision::LineBuffers& b, const vtest::TruthLine& t) {
  double best = -1;
  for (std::uint32_t i = 0; i < b.num_lines; ++i) {
    const vision::Line& l = b.lines[i];
    if (l.color != t.color) continue;
    // Either way round: a near-vertical line's "smaller x" end may flip.
    const double ax = l.x1_q8 / 256.0, ay = l.y1_q8 / 256.0, bx = l.x2_q8 / 256.0, by = l.y2_q8 / 256.0;
    const double e = std::min(std::max(dist(ax, ay, t.x1, t.y1), dist(bx, by, t.x2, t.y2)),
                              std::max(dist(bx, by, t.x1, t.y1), dist(ax, ay, t.x2, t.y2)));
    if (best < 0 || e < best) best = e;
  }
  return best;
}

std::map<int, double> readCounts(const char* path, std::string& err) {
  std::map<int, double> m;
  std::FILE* f = std::fopen(path, "r");
  if (!f) {
    err = std::string(path) + ": cannot open (did qemu run with the plugin?)";
    return m;
  }
  char line[200];
  while (std::fgets(line, sizeof line, f)) {
    unsigned s;
    unsigned long long n, k;
    if (std::sscanf(line, "stage %u insns %llu marks %llu", &s, &n, &k) == 3) m[static_cast<int>(s)] = double(n);
  }
  std::fclose(f);
  return m;
}

int prepare(const char* dir) {
  const std::string data = std::string(HAKOBU_SHARED_DATA) + "/ers7/frames/";
  std::vector<std::uint8_t> bands(ers7::kFrameBytes);
  for (int k = 1; k <= 4; ++k) {
    imageio::YuvImage im;
    std::string err;
    if (!imageio::readYuvPng(data + "frame" + std::to_string(k) + ".yuv.png", im, err)) continue;
    if (!imageio::toBands(im, bands.data(), err)) continue;
    const std::string out = std::string(dir) + "/real" + std::to_string(k) + ".raw";
    if (!imageio::writeBandRaw(out, bands.data(), err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 1;
    }
    std::printf("%s\n", out.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_vision_opencv prepare DIR | count-opencv [...] | report [...]\n");
    return 2;
  }
  cv::setNumThreads(1);
  const std::string mode = argv[1];
  if (mode == "prepare") return argc > 2 ? prepare(argv[2]) : 2;

  auto synth_table = std::make_unique<vision::ColorTable>();
  auto real_table = std::make_unique<vision::ColorTable>();
  std::vector<Frame> frames;
  std::vector<vtest::BenchFrame> synth;
  std::string err;
  if (!loadFrames(argc, argv, 2, frames, *synth_table, *real_table, synth, err)) {
    std::fprintf(stderr, "bench_vision_opencv: %s\n", err.c_str());
    return 1;
  }
  for (std::size_t i = 0; i < synth.size(); ++i) frames[i].truth = &synth[i].scene;
  std::vector<std::vector<ClassBox>> boxes;
  for (const Frame& f : frames) boxes.push_back(boxesOf(*f.table, f.params.color_mask));
  OpenCvPipeline ocv;

  if (mode == "count-opencv") {
    ocv.run(frames[0].bands.data(), boxes[0]);   // warm-up: allocations, LSD tables
    const int repeat = 2;   // as bench_vision_insns
    for (std::size_t i = 0; i < frames.size(); ++i)
      for (int r = 0; r < repeat; ++r) {
        mark(5);
        ocv.run(frames[i].bands.data(), boxes[i]);
        mark(0);
      }
    std::printf("frames %zu repeat %d\n", frames.size(), repeat);
    return 0;
  }
  if (mode != "report") {
    std::fprintf(stderr, "bench_vision_opencv: unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  const char *mips = nullptr, *x86h = nullptr, *x86o = nullptr, *json = nullptr, *mips_real = nullptr,
             *mips_real_all = nullptr;
  for (int i = 2; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--mips")) mips = argv[++i];
    else if (!std::strcmp(argv[i], "--x86-hakobu")) x86h = argv[++i];
    else if (!std::strcmp(argv[i], "--x86-opencv")) x86o = argv[++i];
    else if (!std::strcmp(argv[i], "--json")) json = argv[++i];
    else if (!std::strcmp(argv[i], "--mips-real")) mips_real = argv[++i];
    else if (!std::strcmp(argv[i], "--mips-real-all")) mips_real_all = argv[++i];
  }
  if (!mips || !x86h || !x86o || !json) {
    std::fprintf(stderr, "bench_vision_opencv report: need --mips, --x86-hakobu, --x86-opencv, --json\n");
    return 2;
  }
  const auto cm = readCounts(mips, err);
  const auto ch = readCounts(x86h, err);
  const auto co = readCounts(x86o, err);
  if (!err.empty()) {
    std::fprintf(stderr, "bench_vision_opencv: %s\n", err.c_str());
    return 1;
  }
  const double runs = 2.0 * frames.size();   // both counting programs process each frame twice
  auto get = [](const std::map<int, double>& m, int s) { auto it = m.find(s); return it == m.end() ? 0.0 : it->second; };
  const double lookup = get(cm, 1) / runs, rle = get(cm, 2) / runs, regions = get(cm, 3) / runs,
               lines = get(cm, 4) / runs;
  const double mips_total = lookup + rle + regions + lines;
  const double x86_hakobu = (get(ch, 1) + get(ch, 2) + get(ch, 3) + get(ch, 4)) / runs;
  const double x86_opencv = get(co, 5) / runs;

  // Host time, this process, one thread: best of 5 passes over all frames.
  auto hk = std::make_unique<Hakobu>();
  auto timeIt = [&](auto&& fn) {
    double best = 1e30;
    for (int pass = 0; pass < 5; ++pass) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < 4; ++r)
        for (std::size_t i = 0; i < frames.size(); ++i) fn(i);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::min(best, s / (4.0 * frames.size()));
    }
    return best;
  };
  ocv.run(frames[0].bands.data(), boxes[0]);
  const double t_hakobu = timeIt([&](std::size_t i) { hk->run(frames[i]); });
  const double t_opencv = timeIt([&](std::size_t i) { ocv.run(frames[i].bands.data(), boxes[i]); });

  // Endpoint accuracy on the synthetic frames.
  double sum_h = 0, sum_o = 0, max_h = 0, max_o = 0;
  int n_h = 0, n_o = 0, truths = 0;
  for (std::size_t i = 0; i < synth.size(); ++i) {
    hk->run(frames[i]);
    ocv.run(frames[i].bands.data(), boxes[i]);
    for (const vtest::TruthLine& t : synth[i].scene.truth) {
      ++truths;
      const double eh = hakobuError(hk->lines, t), eo = opencvError(ocv.out, t);
      if (eh >= 0) sum_h += eh, max_h = std::max(max_h, eh), ++n_h;
      if (eo >= 0) sum_o += eo, max_o = std::max(max_o, eo), ++n_o;
    }
  }
  const double mean_h = n_h ? sum_h / n_h : -1, mean_o = n_o ? sum_o / n_o : -1;
  const double insns_ratio = x86_opencv / x86_hakobu, time_ratio = t_opencv / t_hakobu;

  std::printf("vision: %zu frames of 208x160 (%zu synthetic with truth, %zu real)\n", frames.size(), synth.size(),
              frames.size() - synth.size());
  std::printf("  MIPS (R7000 build, qemu-mipsel, exact count) instructions per frame:\n");
  std::printf("    %-22s %10.0f\n    %-22s %10.0f\n    %-22s %10.0f\n    %-22s %10.0f\n", "lookup", lookup, "runs",
              rle, "regions", regions, "lines", lines);
  std::printf("    %-22s %10.0f   (target <= 1,000,000)\n", "segmentation", lookup + rle + regions);
  std::printf("    %-22s %10.0f   (target <= 1,800,000)\n", "total", mips_total);
  if (mips_real) {
    const auto cr = readCounts(mips_real, err);
    const double nr = 2.0 * static_cast<double>(frames.size() - synth.size());
    if (err.empty() && nr > 0) {
      const double ns = 2.0 * static_cast<double>(synth.size());
      std::map<int, double> ca;
      std::string err_all;
      if (mips_real_all) ca = readCounts(mips_real_all, err_all);
      const bool all = mips_real_all && err_all.empty();
      std::printf("    %-22s %10s %10s%s\n", "per frame, split:", "synthetic", "real",
                  all ? "  real, regions of every class" : "");
      const char* names[4] = {"lookup", "runs", "regions", "lines"};
      double seg_r = 0, seg_a = 0, tot_r = 0, tot_a = 0;
      for (int st = 1; st <= 4; ++st) {
        std::printf("    %-22s %10.0f %10.0f", names[st - 1], (get(cm, st) - get(cr, st)) / ns, get(cr, st) / nr);
        if (all) std::printf(" %10.0f", get(ca, st) / nr);
        std::printf("\n");
        if (st <= 3) seg_r += get(cr, st) / nr, seg_a += get(ca, st) / nr;
        tot_r += get(cr, st) / nr, tot_a += get(ca, st) / nr;
      }
      std::printf("    %-22s %10s %10.0f", "segmentation", "", seg_r);
      if (all) std::printf(" %10.0f", seg_a);
      std::printf("\n    %-22s %10s %10.0f", "total", "", tot_r);
      if (all) std::printf(" %10.0f", tot_a);
      std::printf("\n");
    }
  }
  std::printf("  against OpenCV (inRange + connectedComponentsWithStats + LSD per colour):\n");
  std::printf("    x86-64 instructions per frame  hakobu %10.0f  OpenCV %12.0f  ratio %6.1fx (target >= 8x)\n",
              x86_hakobu, x86_opencv, insns_ratio);
  std::printf("    host time per frame (1 thread) hakobu %8.1f us  OpenCV %10.1f us  ratio %6.1fx (target >= 5x)\n",
              t_hakobu * 1e6, t_opencv * 1e6, time_ratio);
  std::printf("  endpoint error on %d truth lines (mean / max px, found):\n", truths);
  std::printf("    hakobu %6.3f / %6.3f  (%d)\n    OpenCV %6.3f / %6.3f  (%d; centre of the two LSD edges)\n", mean_h,
              max_h, n_h, mean_o, max_o, n_o);

  std::FILE* f = std::fopen(json, "w");
  if (!f) {
    std::fprintf(stderr, "bench_vision_opencv: %s: cannot write\n", json);
    return 1;
  }
  std::fprintf(f,
               "{\"frame\":\"208x160\",\"frames\":%zu,\"mips_insns_per_frame\":{\"lookup\":%.0f,\"runs\":%.0f,"
               "\"regions\":%.0f,\"lines\":%.0f,\"total\":%.0f},\"opencv\":{\"insns_ratio\":%.2f,\"time_ratio\":%.2f},"
               "\"endpoint_error_px\":{\"hakobu\":%.3f,\"opencv\":%.3f}}\n",
               frames.size(), lookup, rle, regions, lines, mips_total, insns_ratio, time_ratio, mean_h, mean_o);
  std::fclose(f);
  return 0;
}
