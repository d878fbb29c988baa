// Line segments found in one camera frame, per colour class, in the frame's
// own (distorted) pixel coordinates: origin at the top-left pixel's corner,
// x right, y down.
#pragma once
#include "firmware/msg/message.h"
#include "hal/ers7/robot.h"

namespace hakobu::msg {

struct LineSegment {
  std::int32_t x1_q8, y1_q8;     // end 1, the end with the smaller x (1/256 px)
  std::int32_t x2_q8, y2_q8;     // end 2 (1/256 px)
  std::int32_t width_q8;         // tape width across the segment (1/256 px)
  std::int32_t angle_q12;        // orientation of end1->end2, atan2(dy, dx) (1/4096 rad)
  std::uint32_t pixels;          // pixels supporting the segment (count)
  std::uint16_t residual_q8;     // RMS distance of pixels from the fitted axis (1/256 px)
  std::uint8_t color;            // colour class index (.col file)
  std::uint8_t flags;            // kValid1 | kValid2 | kBridged
  static constexpr std::uint8_t kValid1 = 1;   // end 1 is the real end of the tape
  static constexpr std::uint8_t kValid2 = 2;   // end 2 is the real end of the tape
  static constexpr std::uint8_t kBridged = 4;  // the segment spans a gap or occluder
};

struct LineSet {
  static constexpr std::size_t kMaxSegments = 32;
  std::uint32_t frame_number;        // camera frame these lines came from (count)
  std::uint32_t num_segments;        // valid entries in segments (count)
  std::uint64_t timestamp_us;        // exposure time (us)
  std::int32_t head_urad[ers7::kNumHeadJoints];  // tilt, pan, nod at exposure (urad)
  std::int32_t leg_urad[ers7::kNumLegs * ers7::kJointsPerLeg];  // legs at exposure (urad)
  std::uint32_t cost_lookup;         // per-stage cost: table lookup (host ns or MIPS insns)
  std::uint32_t cost_runs;           // run-length encoding
  std::uint32_t cost_regions;        // connected regions
  std::uint32_t cost_lines;          // line extraction
  std::uint32_t dropped_segments;    // segments beyond kMaxSegments (count)
  LineSegment segments[kMaxSegments];
};
HAKOBU_MESSAGE_TRAITS(LineSet, 1, 16 + 15 * 4 + 5 * 4 + 32 * 32);

}  // namespace hakobu::msg
