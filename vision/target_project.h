// The projection stage: a LineSet's segments (pixels) onto the plane of the
// box top (z = box height, egocentric frame), sorted by role.
#pragma once

#include "firmware/msg/LineSet.h"
#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

class LineProjector {
 public:
  virtual ~LineProjector() = default;
  // Projects the segments whose colour has a role in `roles` onto z = top_mm
  // using the head and leg angles recorded in `lines`; ends whose rays miss
  // the plane make the segment's end invalid (clipped at the horizon) or
  // drop the segment.  Returns the number of segments added to *out.
  virtual int project(const msg::LineSet& lines, const RoleTable& roles, float top_mm,
                      PlaneView* out) const = 0;
};

}  // namespace hakobu::vision
