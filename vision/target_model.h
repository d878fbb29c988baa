// The Target (box) model's data: the lines projected onto the plane of the
// box top, the six feature points, and the box they describe.
//
// Frames: a "plane" is the horizontal plane z = box height; points on it are
// 2-D (mm), in the egocentric frame for one view and in the world (odometry)
// frame once merged.  Object-centric frame: origin at the box centre, +x out
// of the front face (from the back line toward the front line), +y the box's
// own left; the box's orientation is the heading of +x.  The width-wise
// (side) line sits nearer the box's own right end (-y).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "control/pose2d.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

struct Vec2 {
  float x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(float s, Vec2 a) { return {s * a.x, s * a.y}; }
inline float dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline float cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline float norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline Vec2 unitFromAngle(float a) { return {std::cos(a), std::sin(a)}; }
inline Vec2 rot90(Vec2 a) { return {-a.y, a.x}; }   // +90 deg (counter-clockwise)

// One projected line segment on the box-top plane (mm).
struct PlaneLine {
  Vec2 a, b;              // ends (mm)
  bool valid_a = false;   // the real end of the tape was seen at a
  bool valid_b = false;
  float sigma_a_mm = 5;   // 1-sigma position uncertainty of each end (mm)
  float sigma_b_mm = 5;
  float width_mm = 0;     // the segment's width in the image, projected across it at its middle (mm; 0: unknown)
};

// What one camera frame showed of the box top, sorted by role.
struct PlaneView {
  static constexpr std::size_t kMaxPerRole = 8;
  PlaneLine seg[kNumRoles][kMaxPerRole];
  std::uint8_t count[kNumRoles] = {};
  bool add(LineRole role, const PlaneLine& s) {
    auto r = static_cast<std::size_t>(role);
    if (r >= kNumRoles || count[r] >= kMaxPerRole) return false;
    seg[r][count[r]++] = s;
    return true;
  }
};

enum FeatureId : std::uint8_t {
  kFrontLeft, kFrontRight, kBackLeft, kBackRight, kFrontIntersection, kBackIntersection,
  kNumFeatures
};
const char* featureName(FeatureId id);   // "front_left", ...

struct Feature {
  Vec2 p;                    // position on the box-top plane (mm)
  float sigma_mm = 0;        // 1-sigma position uncertainty (mm)
  std::uint16_t observations = 0;  // views that contributed (count)
  bool seen = false;         // some view showed (part of) it
  bool valid = false;        // the real end/intersection was seen; else p is only as far as the line was seen
  std::uint8_t seen_as = 0;  // bit per FeatureId this point has been observed as
};

// How the orientation (heading of +x) was decided.
enum class OrientationState : std::uint8_t {
  kNone,        // no line: no model
  kUnresolved,  // the heading is known only up to 180 degrees (heading holds one guess)
  kResolved,    // the cues agree and at least one is decisive
};

// The cues the inference used (bit per cue), thesis section II.C.2.
enum Cue : std::uint8_t {
  kCueIntersectionEnd = 1,   // step 3: an end seen with the intersection (4a, 4b)
  kCueOtherLine = 2,         // step 4: left/right from the other line (4c)
  kCueLinePositions = 4,     // step 5: front/back lines' relative position (4d)
  kCueSideDirection = 8,     // the side line runs from the intersection into the box
};

// A box as inferred from one view or merged from many, in one frame.
struct TargetEstimate {
  bool present = false;
  OrientationState orientation = OrientationState::kNone;
  std::uint8_t cues = 0;         // Cue bits that agreed
  std::uint8_t conflicts = 0;    // Cue bits that contradicted the decision
  std::uint8_t dropped = 0;      // bit per LineRole dropped as noise (step 2)
  const char* why = "";          // one line on how the orientation was (not) decided
  float heading_rad = 0;         // heading of the box's +x (rad)
  Feature points[kNumFeatures];
  bool line_seen[kNumRoles] = {};
  float line_mm[kNumRoles] = {}; // visible length of each line (mm)
  // The box outline, derived from the points and the spec's tape layout.
  Vec2 centre;                   // centre of the outline in plan (mm)
  float length_mm = 0, width_mm = 0;
  bool length_known = false;     // both ends of a front/back line were seen
  bool width_known = false;      // both front and back lines were seen
  bool centre_known = false;     // centre located (possibly from prior length/width)
  float separation_mm = 0;       // distance between front and back line centrelines (mm)
};

// Fills centre/length/width of `e` from its points and heading.  Where this
// estimate cannot measure a dimension, prior_length/width (0 if none) place
// the centre; the *_known flags say what was measured.
void deriveOutline(const TargetSpec& spec, float prior_length_mm, float prior_width_mm,
                   TargetEstimate* e);

// To (-pi, pi]: hakobu's one normalisation (control/pose2d.h), in float.
inline float normalizeAngle(float a) { return static_cast<float>(control::normalizeAngle(a)); }

}  // namespace hakobu::vision
