// Joint commands for consecutive 8 ms motion frames, as OPEN-R expects them.
#pragma once
#include "firmware/msg/message.h"
#include "hal/ers7/robot.h"

namespace hakobu::msg {

struct EffectorCommand {
  std::uint32_t first_frame;     // motion frame number of frames[0] (count)
  std::uint32_t num_frames;      // valid frames (count, 1..16)
  std::uint64_t timestamp_us;    // time frames[0] takes effect (us)
  std::uint32_t joint_mask;      // bit j set: joint j (ers7::Joint) is commanded
  std::uint32_t clipped;         // joint values clipped to limits in this message (count)
  std::int32_t joint_urad[ers7::kMaxFramesPerEffectorMessage][ers7::kNumJoints];  // (urad)
};
HAKOBU_MESSAGE_TRAITS_NAMED(EffectorCommand, "OCommandVectorData", 1, 24 + 16 * 15 * 4);

}  // namespace hakobu::msg
