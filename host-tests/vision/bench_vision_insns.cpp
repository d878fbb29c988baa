// The vision pipeline, stage by stage, for counting instructions under
// qemu with tools/qemu-plugin (make bench runs it; not a test).  Built for
// the host and for the ERS-7 (mipsel, R7000 flags).  Stage marks are a no-op
// system call the plugin watches: getpid(0x48414b42, stage); 1 lookup,
// 2 runs, 3 regions, 4 lines, 0 everything else.
//
//   bench_vision_insns [--no-synthetic] [--all-classes] [--tm FILE --col FILE RAW...]
// renders the synthetic benchmark frames (render.h: benchFrames) and
// processes them with the synthetic table, then each raw band frame with
// the given table, each frame `kRepeat` times.  Runs and regions are built
// for the line colours only, as the Vision object does; --all-classes
// builds them for every class.  Prints a digest of the
// results (the same on every platform) and the frame count.
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/render.h"
#include "vision/lines.h"
#include "vision/segment.h"

using namespace hakobu;

namespace {

constexpr int kRepeat = 2;

void mark(long stage) { syscall(SYS_getpid, 0x48414b42L, stage); }

struct Work {
  vision::SegmentBuffers seg;
  vision::LineBuffers lines;
};

std::uint32_t g_digest = 2166136261u;
void digest(const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  for (std::size_t i = 0; i < n; ++i) g_digest = (g_digest ^ b[i]) * 16777619u;
}

bool g_all_classes = false;

void run(const vision::ColorTable& table, const vision::LineParams& params, const std::uint8_t* bands, Work& w) {
  const vision::YuvView im = vision::bandView(bands);
  w.seg.run_classes = g_all_classes ? ~std::uint32_t{0} : params.color_mask;
  for (int r = 0; r < kRepeat; ++r) {
    mark(1);
    vision::classify(table, im, w.seg);
    mark(2);
    vision::encodeRuns(w.seg);
    mark(3);
    vision::buildRegions(w.seg);
    mark(4);
    vision::extractLines(w.seg, table, params, w.lines);
    mark(0);
  }
  digest(w.lines.lines, sizeof(vision::Line) * w.lines.num_lines);
  digest(&w.seg.num_regions, sizeof w.seg.num_regions);
}

}  // namespace

int main(int argc, char** argv) {
  auto work = std::make_unique<Work>();
  auto table = std::make_unique<vision::ColorTable>();
  std::vector<std::uint8_t> bands(ers7::kFrameBytes);
  int frames = 0;

  bool synthetic = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-synthetic")) synthetic = false;
    if (!std::strcmp(argv[i], "--all-classes")) g_all_classes = true;
  }
  vtest::makeSyntheticTable(*table);
  vision::LineParams synth;
  synth.color_mask = vtest::kTapeMask;
  for (const vtest::BenchFrame& f : vtest::benchFrames()) {
    if (!synthetic) break;
    vtest::render(f.scene, f.noise, f.seed, bands.data());
    run(*table, synth, bands.data(), *work);
    ++frames;
  }

  const char *tm = nullptr, *col = nullptr;
  std::vector<const char*> raws;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tm") && i + 1 < argc) tm = argv[++i];
    else if (!std::strcmp(argv[i], "--col") && i + 1 < argc) col = argv[++i];
    else if (std::strcmp(argv[i], "--no-synthetic") != 0 && std::strcmp(argv[i], "--all-classes") != 0)
      raws.push_back(argv[i]);
  }
  if (!raws.empty()) {
    vision::LoadError e;
    if (!tm || !col || !table->load(tm, col, e)) {
      std::fprintf(stderr, "bench_vision_insns: %s\n", tm && col ? e.text : "raw frames need --tm and --col");
      return 1;
    }
    vision::LineParams real;
    real.color_mask = 0;
    for (const char* name : {"yellow", "orange", "pink", "blue"})
      if (table->findClass(name) > 0) real.color_mask |= 1u << table->findClass(name);
    for (const char* path : raws) {
      std::FILE* f = std::fopen(path, "rb");
      if (!f || std::fread(bands.data(), 1, bands.size(), f) != bands.size()) {
        std::fprintf(stderr, "bench_vision_insns: %s: not a %d-byte raw frame\n", path, ers7::kFrameBytes);
        if (f) std::fclose(f);
        return 1;
      }
      std::fclose(f);
      run(*table, real, bands.data(), *work);
      ++frames;
    }
  }
  std::printf("frames %d repeat %d digest %08x\n", frames, kRepeat, g_digest);
  return 0;
}
