// One ERS-7 camera frame, layer H (208x160), in the robot's own band layout.
#pragma once
#include "firmware/msg/message.h"
#include "hal/ers7/robot.h"

namespace hakobu::msg {

struct CameraFrame {
  std::uint32_t frame_number;   // camera frame counter (count)
  std::uint32_t reserved;       // zero
  std::uint64_t timestamp_us;   // exposure time on the robot clock (us)
  // Rows of six bands of 208 bytes: Y_LL, Cr, Cb, Y_LH, Y_HL, Y_HH (chroma
  // offset 128).  Pixel (x, y) of band b is data[y * kRowStride + b * 208 + x].
  std::uint8_t data[ers7::kFrameBytes];

  const std::uint8_t* band(int b, int y) const { return data + y * ers7::kRowStride + b * ers7::kImageWidth; }
  std::uint8_t* band(int b, int y) { return data + y * ers7::kRowStride + b * ers7::kImageWidth; }
};
HAKOBU_MESSAGE_TRAITS_NAMED(CameraFrame, "OFbkImageVectorData", 1, 16 + ers7::kFrameBytes);

}  // namespace hakobu::msg
