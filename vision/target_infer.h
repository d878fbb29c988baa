// Single-view inference of the box from its lines on the box-top plane
// (thesis section II.C.2, steps 1-7), with the cues cross-checked so that a
// wrong left/right shows as unresolved instead of as a confident model.
//
//   1. each role's segments are fused into one line (a line broken by an
//      occluder is one line); the front and back lines give four ends;
//   2. a much shorter line than the other, or one at odds with its
//      direction, is dropped as noise;
//   3. where the side line crosses a line (its intersection is in view), the
//      right end is decided: (a) exactly one end valid -> that end; (b) both
//      or neither valid -> the end nearer the intersection;
//   4. a line without an intersection takes left/right from the other line;
//   5. without any intersection, the front/back lines' relative position
//      decides (+x points from the back line to the front line);
//   6. one line alone without an intersection: orientation UNRESOLVED;
//   7. length, width, orientation from the lines and the tape layout.
// Cues are graded: decisive ones (3a with the valid end nearer the
// intersection, 3b with both ends valid, 5, the side line running into the
// box) resolve the orientation; the others (3a with the valid end farther,
// 3b with neither end valid) only hint.  Decisive cues that disagree leave
// the orientation unresolved.
#pragma once

#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

struct InferParams {
  float drop_ratio = 0.25f;           // a line shorter than this fraction of the other is noise
  float drop_ratio_complete = 0.6f;   // ... this fraction, if both its ends claim to be real
  float max_line_angle_rad = 0.35f;   // front and back must be this parallel, else the shorter goes
  float collinear_angle_rad = 0.2f;   // segments of one colour fused into one line when this parallel
  float collinear_offset_mm = 25;     // ... and this close to the longest one's axis
  float end_margin_mm = 15;           // "nearer the intersection" needs this margin
  float min_separation_mm = 15;       // lines closer than this do not decide step 5
  float min_crossing_rad = 0.8f;      // the side line must cross a line at least this steeply
  float min_line_mm = 10;             // shorter segments are ignored
  // A front or back line no longer than this many tape widths on the plane,
  // and at least 0.8 times as wide there (PlaneLine::width_mm) as it is
  // long, is not a line: seen end-on at a grazing angle the tape is a stub
  // whose long axis is its width (MuJoCo push trial 31, seed 1: 21 mm stubs
  // of a 118 mm high box 520 mm away made a model a quarter turn off).
  float min_line_widths = 1.6f;
  float max_sigma_mm = 60;            // a segment whose ends are both vaguer than this (1 sigma) is ignored
  float cut_margin_mm = 8;            // an end within half a tape width and this of the intersection was cut by the side line
};

// Infers the box seen in `view` (egocentric plane points).  Returns false
// (and out->present = false, out->why set) when no front or back line is in view.
bool inferTarget(const PlaneView& view, const TargetSpec& spec, const InferParams& params,
                 TargetEstimate* out);
inline bool inferTarget(const PlaneView& view, const TargetSpec& spec, TargetEstimate* out) {
  return inferTarget(view, spec, InferParams{}, out);
}

// Relabels an estimate for the other 180-degree hypothesis: heading + pi,
// left and right ends of each line swapped.
void flipEstimate(const TargetSpec& spec, TargetEstimate* e);

}  // namespace hakobu::vision
