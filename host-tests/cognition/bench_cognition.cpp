// make bench, cognition section: the box model's accuracy on synthetic
// look-arounds (box sizes 150-350 x 80-200 mm, ranges 300-1000 mm, bearings
// all around the box), single views against the merged model, confidently
// wrong orientations, and the host time per view.
//
//   bench_cognition [--trials N] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "host-tests/cognition/fake_head.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"

using namespace hakobu;
using namespace hakobu::vision;

namespace {

constexpr float kDeg = 57.29578f;

float median(std::vector<float> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
float p95(std::vector<float> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * v.size()))];
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 200;
  const char* json = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) trials = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
    else {
      std::fprintf(stderr, "bench_cognition: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const TargetSpec spec = test::defaultSpec();
  test::PanTiltHead head;
  std::mt19937 rng(2007);
  std::uniform_real_distribution<float> U(0, 1);
  std::normal_distribution<float> N(0, 1);
  std::vector<float> sv_len, sv_wid, sv_head, m_len, m_wid, m_head;
  int views = 0, sv_resolved = 0, sv_wrong = 0, m_resolved = 0, m_wrong = 0, present = 0;
  double ns = 0;
  for (int t = 0; t < trials; ++t) {
    test::Box world;
    world.length = 150 + 200 * U(rng);
    world.width = 80 + 120 * U(rng);
    world.side_from_right = 0.15f * world.length + 20;
    world.cx = 0;
    world.cy = 0;
    world.heading = 6.2831853f * U(rng) - 3.14159265f;
    const float range = 300 + 700 * U(rng);
    const float b0 = 6.2831853f * U(rng);
    TargetTracker tracker(spec);
    for (int k = 0; k < 8; ++k) {
      // A look-around: the robot steps around the box, facing it, and looks
      // near its centre (partial views when close).
      const float b = b0 + 0.15f * k;
      const control::Pose2D robot(range * std::cos(b), range * std::sin(b), b + 3.14159265);
      test::Box ego = world;
      const Eigen::Vector2d c = robot.inverseTransform({world.cx, world.cy});
      ego.cx = static_cast<float>(c.x());
      ego.cy = static_cast<float>(c.y());
      ego.heading = normalizeAngle(world.heading - static_cast<float>(robot.theta));
      AimAngles a;
      if (head.aim(ego.cx + 60 * N(rng), ego.cy + 60 * N(rng), spec.height_mm, &a) != AimStatus::kOk) continue;
      PlaneView v = test::look(spec, ego, head, a);
      // About one pixel of error at this range (1 px ~ range / 200 mm), more
      // along the viewing direction for the foreshortened plane.
      for (int r = 0; r < 3; ++r) {
        for (int s = 0; s < v.count[r]; ++s) {
          PlaneLine& g = v.seg[r][s];
          for (Vec2* p : {&g.a, &g.b}) {
            const float d = norm(*p);
            const float sig = d / 200.0f;
            p->x += sig * N(rng);
            p->y += sig * N(rng);
          }
          g.sigma_a_mm = norm(g.a) / 200.0f;
          g.sigma_b_mm = norm(g.b) / 200.0f;
        }
      }
      const auto t0 = std::chrono::steady_clock::now();
      TargetEstimate e;
      inferTarget(v, spec, &e);
      tracker.merge(e, robot);
      ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
      ++views;
      if (!e.present) continue;
      if (e.length_known) sv_len.push_back(std::fabs(e.length_mm - world.length));
      if (e.width_known) sv_wid.push_back(std::fabs(e.width_mm - world.width));
      if (e.orientation == OrientationState::kResolved) {
        ++sv_resolved;
        const float err = std::fabs(normalizeAngle(e.heading_rad + static_cast<float>(robot.theta) - world.heading));
        sv_head.push_back(err * kDeg);
        if (err > 1.57f) ++sv_wrong;
      }
    }
    const TargetEstimate& m = tracker.model();
    if (!m.present) continue;
    ++present;
    if (m.length_known) m_len.push_back(std::fabs(m.length_mm - world.length));
    if (m.width_known) m_wid.push_back(std::fabs(m.width_mm - world.width));
    if (m.orientation == OrientationState::kResolved) {
      ++m_resolved;
      const float err = std::fabs(normalizeAngle(m.heading_rad - world.heading));
      m_head.push_back(err * kDeg);
      if (err > 1.57f) ++m_wrong;
    }
  }
  std::printf("cognition: synthetic look-arounds, %d trials x 8 views (%d views), plane-level, ~1 px noise\n",
              trials, views);
  std::printf("  %-22s %10s %10s %12s %10s %10s\n", "", "len med", "wid med", "orient med", "resolved", "wrong");
  std::printf("  %-22s %8.2fmm %8.2fmm %10.3fdeg %9.1f%% %10d\n", "single view", median(sv_len),
              median(sv_wid), median(sv_head), 100.0 * sv_resolved / std::max(views, 1), sv_wrong);
  std::printf("  %-22s %8.2fmm %8.2fmm %10.3fdeg %9.1f%% %10d\n", "merged (8 views)", median(m_len),
              median(m_wid), median(m_head), 100.0 * m_resolved / std::max(present, 1), m_wrong);
  std::printf("  merged p95: length %.2f mm, width %.2f mm, orientation %.3f deg\n", p95(m_len), p95(m_wid),
              p95(m_head));
  std::printf("  host time per view (infer + merge): %.0f ns\n", ns / std::max(views, 1));
  std::printf("  targets: median length/width <= 5 mm, orientation <= 2 deg, wrong = 0 "
              "(plane-level synthetic here; the simulator replay follows)\n");
  if (json) {
    FILE* f = std::fopen(json, "w");
    if (!f) {
      std::fprintf(stderr, "bench_cognition: cannot write %s\n", json);
      return 1;
    }
    std::fprintf(f,
                 "{\"source\":\"synthetic_plane\",\"trials\":%d,\"views\":%d,"
                 "\"single_view\":{\"length_mm_median\":%.3f,\"width_mm_median\":%.3f,\"orientation_deg_median\":%.4f,"
                 "\"resolved_fraction\":%.4f,\"confidently_wrong\":%d},"
                 "\"merged\":{\"length_mm_median\":%.3f,\"width_mm_median\":%.3f,\"orientation_deg_median\":%.4f,"
                 "\"length_mm_p95\":%.3f,\"width_mm_p95\":%.3f,\"orientation_deg_p95\":%.4f,"
                 "\"resolved_fraction\":%.4f,\"confidently_wrong\":%d},\"host_ns_per_view\":%.0f}\n",
                 trials, views, median(sv_len), median(sv_wid), median(sv_head),
                 double(sv_resolved) / std::max(views, 1), sv_wrong, median(m_len), median(m_wid),
                 median(m_head), p95(m_len), p95(m_wid), p95(m_head), double(m_resolved) / std::max(present, 1),
                 m_wrong, ns / std::max(views, 1));
    std::fclose(f);
  }
  const bool ok = sv_wrong == 0 && m_wrong == 0 && median(m_len) <= 5 && median(m_wid) <= 5 && median(m_head) <= 2;
  return ok ? 0 : 1;
}
