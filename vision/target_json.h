// The box model as one JSON object, in the layout `hakobu replay --json`
// prints per frame:
//   {"x_mm":..,"y_mm":..,"orientation_rad":..,"length_mm":..,"width_mm":..,
//    "height_mm":..,"resolved":true,"points":{"front_left":{"x_mm":..,
//    "y_mm":..,"valid":true}, ...}}
// plus "length_measured", "width_measured", "views" and, per point,
// "seen" and "observations".  The caller moves the model into the frame it
// wants (transformEstimate) first.  Robot-side: writes into a caller buffer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vision/target_model.h"

namespace hakobu::vision {

// Writes the JSON (or "null" when !e.present) into buf; returns the length
// it needed (as snprintf: a result >= cap means it was cut).
std::size_t targetToJson(const TargetEstimate& e, float height_mm, std::uint32_t views, char* buf,
                         std::size_t cap);

}  // namespace hakobu::vision
