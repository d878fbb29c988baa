// The view-planning section of `make bench`: over N seeded partial-view
// starts in the MuJoCo closed loop (a third each: one end out of the image,
// box close and wide, box off to one side near the pan limit), the fraction
// the head completes, head moves needed, time to complete, final errors.
//
//   bench_viewplan [N] [first_seed] [only_seed]   (only_seed: run that one start of the N)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "host-tests/viewplan/viewplan_run.h"

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hakobu;
  const int n = argc > 1 ? std::atoi(argv[1]) : 12;
  const std::uint64_t seed0 = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::uint64_t only = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 0;
  static const char* kKinds[3] = {"one end out", "close and wide", "side, near pan limit"};
  struct Acc {
    int runs = 0, complete = 0, partial = 0, wrong_orientation = 0;
    std::vector<double> moves, t, len, wid, head, centre;
    double limit = 0;
  } acc[4];
  for (int i = 0; i < n; ++i) {
    const int kind = i % 3;
    if (only && seed0 + static_cast<std::uint64_t>(i) != only) continue;
    const viewplan::Start s = viewplan::randomStart(seed0 + static_cast<std::uint64_t>(i), kind);
    viewplan::RunOptions o;
    o.seed = seed0 + static_cast<std::uint64_t>(i);
    o.max_s = 12;
    viewplan::Outcome r;
    try {
      r = viewplan::run(s, o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_viewplan: %s: %s\n", s.name.c_str(), e.what());
      return 1;
    }
    std::printf("  %s\n", r.text.c_str());
    for (Acc* a : {&acc[kind], &acc[3]}) {
      ++a->runs;
      if (r.first_partial) ++a->partial;
      a->limit = std::max(a->limit, r.worst_limit_excess_rad);
      if (r.complete_s > 0) {
        ++a->complete;
        a->moves.push_back(r.head_commands);
        a->t.push_back(r.complete_s);
        a->len.push_back(std::fabs(r.length_err_mm));
        a->wid.push_back(std::fabs(r.width_err_mm));
        a->head.push_back(std::fabs(r.heading_err_deg));
        a->centre.push_back(r.centre_err_mm);
        if (r.resolved && std::fabs(r.heading_err_deg) > 90) ++a->wrong_orientation;
      }
    }
  }
  std::printf("\nview planning, MuJoCo closed loop with the real head (%d seeded starts from seed %llu):\n", n,
              static_cast<unsigned long long>(seed0));
  std::printf("%-22s %5s %8s %9s %7s %7s %9s %9s %9s %9s %6s %10s\n", "start", "runs", "partial", "complete",
              "moves", "t_s", "len_mm", "wid_mm", "head_deg", "ctr_mm", "flip", "limit_rad");
  for (int k = 0; k < 4; ++k) {
    const Acc& a = acc[k];
    if (!a.runs) continue;
    std::printf("%-22s %5d %8d %8.0f%% %7.1f %7.2f %9.2f %9.2f %9.2f %9.1f %6d %10.2g\n", k < 3 ? kKinds[k] : "all",
                a.runs, a.partial, 100.0 * a.complete / a.runs, median(a.moves), median(a.t), median(a.len),
                median(a.wid), median(a.head), median(a.centre), a.wrong_orientation, a.limit);
  }
  const Acc& a = acc[3];
  std::printf("(medians over completed runs; p90 time %.2f s, p90 length %.2f mm, p90 width %.2f mm, p90 heading "
              "%.2f deg; limit_rad: worst head joint sample beyond hal/ers7/robot.h's limits)\n",
              quantile(a.t, 0.9), quantile(a.len, 0.9), quantile(a.wid, 0.9), quantile(a.head, 0.9));
  return 0;
}
