#pragma once
// The buffers of one segment + extract-lines run on a synthetic frame, with
// the synthetic colour table and the tape colours selected.  Large: make it
// with std::make_unique.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/render.h"
#include "vision/lines.h"

namespace hakobu::vtest {

struct LineRig {
  vision::ColorTable table;
  std::vector<std::uint8_t> frame = std::vector<std::uint8_t>(ers7::kFrameBytes);
  vision::SegmentBuffers seg;
  vision::LineBuffers lines;
  vision::LineParams params;
  LineRig() {
    makeSyntheticTable(table);
    params.color_mask = kTapeMask;
  }
  // Renders the scene, segments it and extracts its lines into `lines`.
  void run(const Scene& s, int noise, std::uint32_t seed = 1) {
    render(s, noise, seed, frame.data());
    ASSERT_TRUE(vision::segment(table, vision::bandView(frame.data()), seg));
    vision::extractLines(seg, table, params, lines);
  }
};

}  // namespace hakobu::vtest
