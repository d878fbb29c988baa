// Bit-for-bit the same results on the host and under qemu-mipsel: a digest
// of everything the pipeline produces (class image, runs, regions, lines)
// over the synthetic benchmark frames, compared with the digest the host
// build computes.  When the algorithms change on purpose, the failure
// message prints the new value for kExpected; it must then be the same on
// both machines (the vision_test binary runs on both).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/render.h"
#include "vision/lines.h"

using namespace hakobu;

namespace {

struct Digest {
  std::uint32_t h = 2166136261u;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 16777619u;
  }
};

constexpr std::uint32_t kExpected = 0xcd8243c8u;

}  // namespace

TEST(Digest, PipelineIsBitIdenticalAcrossMachines) {
  auto table = std::make_unique<vision::ColorTable>();
  vtest::makeSyntheticTable(*table);
  auto seg = std::make_unique<vision::SegmentBuffers>();
  auto lines = std::make_unique<vision::LineBuffers>();
  vision::LineParams params;
  params.color_mask = vtest::kTapeMask;
  std::vector<std::uint8_t> bands(ers7::kFrameBytes);
  Digest d;
  const auto frames = vtest::benchFrames();
  ASSERT_GE(frames.size(), 12u);
  for (std::size_t i = 0; i < frames.size(); i += 2) {
    vtest::render(frames[i].scene, frames[i].noise, frames[i].seed, bands.data());
    d.add(bands.data(), bands.size());   // the renderer too: test input must match
    ASSERT_TRUE(vision::segment(*table, vision::bandView(bands.data()), *seg));
    vision::extractLines(*seg, *table, params, *lines);
    d.add(seg->classes, static_cast<std::size_t>(seg->width) * seg->height);
    for (std::uint32_t k = 0; k < seg->num_runs; ++k) {   // parent: union-find working state
      vision::Run r = seg->runs[k];
      r.parent = 0;
      d.add(&r, sizeof r);
    }
    d.add(seg->regions, sizeof(vision::Region) * seg->num_regions);
    d.add(&lines->num_lines, sizeof lines->num_lines);
    d.add(lines->lines, sizeof(vision::Line) * lines->num_lines);
  }
  char want[16];
  std::snprintf(want, sizeof want, "0x%08xu", d.h);
  EXPECT_EQ(d.h, kExpected) << "digest of this build: " << want;
}
