// Joint angles as measured: one sensor message carries 4 motion frames (32 ms).
#pragma once
#include "firmware/msg/message.h"
#include "hal/ers7/robot.h"

namespace hakobu::msg {

struct SensorFrame {
  std::uint32_t frame_number;    // motion frame number of frames[0] (count)
  std::uint32_t num_frames;      // valid entries in joint_urad (count, <= 4)
  std::uint64_t timestamp_us;    // time of frames[0]; frame i is i * 8 ms later (us)
  std::int32_t joint_urad[ers7::kFramesPerSensorMessage][ers7::kNumJoints];  // ers7::Joint order (urad)
  std::int32_t accel_mm_s2[3];   // accelerometer, body x y z (mm/s^2)
  std::uint16_t ir_near_mm;      // head IR range, near (mm, 0 unknown)
  std::uint16_t ir_far_mm;       // head IR range, far (mm, 0 unknown)
  std::uint16_t ir_chest_mm;     // chest IR range (mm, 0 unknown)
  std::uint16_t reserved;
  std::uint32_t reserved2;
};
HAKOBU_MESSAGE_TRAITS_NAMED(SensorFrame, "OSensorFrameVectorData", 1, 16 + 4 * 15 * 4 + 12 + 12);

}  // namespace hakobu::msg
