// The box (Target) model as the cognition object believes it, in the world
// (odometry) frame: x y on the floor, z up, angles counter-clockwise.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct FeaturePoint {
  float x_mm, y_mm;          // position on the box top, world frame (mm)
  float sigma_mm;            // 1-sigma position uncertainty (mm)
  std::uint16_t observations;// views that contributed (count)
  std::uint8_t valid;        // 1: the real corner/intersection was seen
  std::uint8_t seen_as;      // bit per role this point was observed as (debug)
};

struct TargetModel {
  enum Point : std::uint8_t { kFrontLeft, kFrontRight, kBackLeft, kBackRight,
                              kFrontIntersection, kBackIntersection, kNumPoints };
  std::uint32_t frame_number;  // camera frame of the latest contributing view (count)
  std::uint32_t views;         // views merged into this model (count)
  std::uint64_t timestamp_us;  // time of the latest contributing view (us)
  std::uint8_t present;        // 1: a model exists
  std::uint8_t resolved;       // 1: orientation resolved; 0: ambiguous by 180 deg
  std::uint8_t rebuilt;        // 1: a flipped orientation was detected and the model rebuilt
  std::uint8_t measured;       // kLengthMeasured | kWidthMeasured | kCentreLocated (v2)
  float x_mm, y_mm;            // centre of the box outline in plan, world frame (mm)
  float orientation_rad;       // heading of the box's front (object-centric +x) (rad)
  float length_mm, width_mm;   // box outline (mm)
  float height_mm;             // box height, given (mm)
  float measured_height_mm;    // box height measured from its sides, 0 if not (mm)
  float confidence;            // 0..1
  float front_line_mm;         // length of the front line as seen (mm)
  float back_line_mm;          // length of the back line as seen (mm)
  FeaturePoint points[kNumPoints];
  std::uint8_t cues;           // inference cues used, vision::Cue bits (v2)
  std::uint8_t missing;        // bit per Point not yet valid (v2)
  std::uint8_t unseeable;      // bit per Point view planning cannot see from here (v2)
  std::uint8_t view_status;    // vision::ViewPlan::Status: 0 none, 1 looking, 2 complete, 3 stuck (v2)
  // View planning (v3): the point looked at, where the head is sent for it
  // and why each point cannot be seen from here.
  std::uint8_t view_point;     // Point the head looks at (view_status 1), kNoPoint otherwise
  std::uint8_t why[kNumPoints];// per Point: vision::Unseeable (0 visible, 1 out of the head's range,
                               // 2 too close, 3 too far, 4 not found after looking, 5 too foreshortened,
                               // 6 seen only cut after looking)
  std::uint8_t side_aspect_x10;// the side line's predicted length / width in the image x10 (0: none; max 255)
  float look_x_mm, look_y_mm;  // view_point's predicted position, world frame (mm)
  float head_tilt_rad, head_pan_rad, head_nod_rad;   // head angles commanded for the look (rad)
  std::uint32_t looks;         // planned looks ended so far (count)
  static constexpr std::uint8_t kNoPoint = 255;
  static constexpr std::uint8_t kLengthMeasured = 1;  // both ends of a line seen
  static constexpr std::uint8_t kWidthMeasured = 2;   // both front and back lines seen
  static constexpr std::uint8_t kCentreLocated = 4;   // centre placed (measured or from the model's size)
};
// Names of TargetModel::view_status and TargetModel::why codes (the values
// of vision::ViewPlan::Status and vision::Unseeable), for consoles and tools.
inline const char* viewStatusText(std::uint8_t s) {
  switch (s) {
    case 0: return "no plan";
    case 1: return "looking";
    case 2: return "complete";
    case 3: return "stuck";
    default: return "?";
  }
}
inline const char* viewWhyText(std::uint8_t why) {
  switch (why) {
    case 0: return "visible";
    case 1: return "out of the head's range";
    case 2: return "too close";
    case 3: return "too far";
    case 4: return "not found after looking (hidden or occluded)";
    case 5: return "too foreshortened from here";
    case 6: return "seen only cut after looking (its end never judged real)";
    default: return "?";
  }
}

HAKOBU_MESSAGE_TRAITS(TargetModel, 3, 20 + 10 * 4 + 6 * 16 + 4 + 8 + 5 * 4 + 4);

}  // namespace hakobu::msg
