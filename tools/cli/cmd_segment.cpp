// hakobu segment: the class image of one frame, in the .col colours.
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "tools/cli/command.h"
#include "tools/imageio/imageio.h"
#include "vision/segment.h"

using namespace hakobu;

static int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: hakobu segment --tm FILE --col FILE (--yuv-png FRAME.png | --band-raw FRAME.raw)\n"
               "                      --out SEG.png [--stats]\n"
               "\n"
               "Classifies every pixel through the colour table and writes the class image in\n"
               "the .col colours.  --yuv-png reads the EasyTrain convention (R=Y, G=U=Cb,\n"
               "B=V=Cr); --band-raw a raw ERS-7 layer-H frame (199,680 bytes).  --stats prints\n"
               "pixels, runs and regions per class.\n");
  return out == stdout ? 0 : 2;
}

static int runSegment(int argc, char** argv) {
  if (cli::wantsHelp(argc, argv)) return usage(stdout);
  const char *tm = nullptr, *col = nullptr, *png = nullptr, *raw = nullptr, *out = nullptr;
  bool stats = false;
  const cli::Option opts[] = {
      {"--tm", &tm, nullptr},
      {"--col", &col, nullptr},
      {"--yuv-png", &png, nullptr},
      {"--band-raw", &raw, nullptr},
      {"--out", &out, nullptr},
      {"--stats", nullptr, &stats}};
  if (!cli::parseOptions("segment", argc, argv, opts)) return usage(stderr);
  if (!tm || !col || (!png == !raw) || (!out && !stats)) {
    std::fprintf(stderr, "hakobu segment: need --tm, --col, one of --yuv-png/--band-raw, and --out\n");
    return usage(stderr);
  }
  auto table = std::make_unique<vision::ColorTable>();
  vision::LoadError lerr;
  if (!table->load(tm, col, lerr)) {
    std::fprintf(stderr, "hakobu segment: %s\n", lerr.text);
    return 1;
  }
  imageio::YuvImage im;
  std::string err;
  if (!imageio::readFrame(png ? png : raw, raw != nullptr, im, err)) {
    std::fprintf(stderr, "hakobu segment: %s\n", err.c_str());
    return 1;
  }
  auto seg = std::make_unique<vision::SegmentBuffers>();
  if (!vision::segment(*table, vision::planarView(im.y.data(), im.u.data(), im.v.data(), im.width, im.height),
                       *seg)) {
    std::fprintf(stderr, "hakobu segment: %s: %dx%d is larger than %dx%d\n", png ? png : raw, im.width,
                 im.height, vision::SegmentBuffers::kMaxWidth, vision::SegmentBuffers::kMaxHeight);
    return 1;
  }
  if (out) {
    imageio::RgbImage rgb;
    rgb.resize(im.width, im.height);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const vision::ColorClass& c = table->colorClass(seg->classAt(x, y));
        std::uint8_t* p = rgb.at(x, y);
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }
    if (!imageio::writeRgbPng(out, rgb, err)) {
      std::fprintf(stderr, "hakobu segment: %s\n", err.c_str());
      return 1;
    }
  }
  if (stats) {
    std::printf("%-14s %8s %6s %8s\n", "class", "pixels", "runs", "regions");
    for (int c = 0; c < table->numClasses(); ++c) {
      std::uint32_t px = 0, runs = 0, regions = 0;
      for (int i = 0; i < im.width * im.height; ++i) px += seg->classes[i] == c;
      for (std::uint32_t r = 0; r < seg->num_runs; ++r) runs += seg->runs[r].color == c;
      for (std::uint32_t r = 0; r < seg->num_regions; ++r) regions += seg->regions[r].color == c;
      std::printf("%-14s %8u %6u %8u\n", table->colorClass(c).name, px, runs, regions);
    }
    if (seg->runs_dropped || seg->regions_dropped)
      std::printf("dropped: %u runs, %u regions (capacity)\n", seg->runs_dropped, seg->regions_dropped);
  }
  return 0;
}
HAKOBU_COMMAND(segment, "classify a camera frame through a colour table", runSegment);
