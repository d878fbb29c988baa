#include "vision/target_json.h"

#include <cstdarg>
#include <cstdio>

namespace hakobu::vision {
namespace {

struct Out {
  char* buf;
  std::size_t cap;
  std::size_t n = 0;
  void put(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    va_list ap;
    va_start(ap, fmt);
    const int k = std::vsnprintf(n < cap ? buf + n : nullptr, n < cap ? cap - n : 0, fmt, ap);
    va_end(ap);
    if (k > 0) n += static_cast<std::size_t>(k);
  }
};

const char* b(bool v) { return v ? "true" : "false"; }

}  // namespace

std::size_t targetToJson(const TargetEstimate& e, float height_mm, std::uint32_t views, char* buf,
                         std::size_t cap) {
  Out o{buf, cap};
  if (cap) buf[0] = '\0';
  if (!e.present) {
    o.put("null");
    return o.n;
  }
  o.put("{\"x_mm\":%.2f,\"y_mm\":%.2f,\"orientation_rad\":%.5f,\"length_mm\":%.2f,\"width_mm\":%.2f,"
        "\"height_mm\":%.2f,\"resolved\":%s,\"length_measured\":%s,\"width_measured\":%s,\"views\":%u,"
        "\"points\":{",
        static_cast<double>(e.centre.x), static_cast<double>(e.centre.y),
        static_cast<double>(e.heading_rad), static_cast<double>(e.length_mm),
        static_cast<double>(e.width_mm), static_cast<double>(height_mm),
        b(e.orientation == OrientationState::kResolved), b(e.length_known), b(e.width_known),
        static_cast<unsigned>(views));
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = e.points[i];
    o.put("%s\"%s\":{\"x_mm\":%.2f,\"y_mm\":%.2f,\"valid\":%s,\"seen\":%s,\"observations\":%u}",
          i ? "," : "", featureName(static_cast<FeatureId>(i)), static_cast<double>(f.p.x),
          static_cast<double>(f.p.y), b(f.valid), b(f.seen), static_cast<unsigned>(f.observations));
  }
  o.put("}}");
  return o.n;
}

}  // namespace hakobu::vision
