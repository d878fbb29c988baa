#include "tools/replay/cogeval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "tools/replay/image_sequence.h"
#include "vision/target_model.h"

namespace hakobu::replay {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBadSizeMm = 20;   // a measured size this far off is a confident wrong size

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// A model in the egocentric frame, whichever way it was made.
struct EgoModel {
  double x, y, heading;
  double length, width, measured_height;
  bool length_known, width_known, centre_known, resolved;
};

ModelScore score(const EgoModel& m, const msg::GroundTruth& g, int log, std::uint32_t frame) {
  ModelScore s;
  s.log = log;
  s.frame = frame;
  const double c = std::cos(g.robot_theta_rad), sn = std::sin(g.robot_theta_rad);
  const double dx = g.box_x_mm - g.robot_x_mm, dy = g.box_y_mm - g.robot_y_mm;
  const double tx = c * dx + sn * dy, ty = -sn * dx + c * dy;
  const double th = g.box_theta_rad - g.robot_theta_rad;
  // GroundTruth: box_length_mm along the heading (our width), box_width_mm along the lines (our length).
  s.length_true_mm = g.box_width_mm;
  s.width_true_mm = g.box_length_mm;
  s.height_true_mm = g.box_height_mm;
  s.range_mm = std::hypot(tx, ty);
  const double psi = std::remainder(std::atan2(-ty, -tx) - th, 2 * kPi);
  s.view_deg = psi * 180 / kPi;
  s.near_face_mm = s.range_mm - std::fmax(std::fabs(std::cos(psi)) * 0.5 * s.width_true_mm,
                                          std::fabs(std::sin(psi)) * 0.5 * s.length_true_mm);
  s.close = std::fabs(std::remainder(psi - kPi, 2 * kPi)) < kPi / 4 && s.near_face_mm < 300;
  s.length_known = m.length_known;
  s.width_known = m.width_known;
  s.centre_known = m.centre_known;
  s.resolved = m.resolved;
  s.length_err_mm = m.length - s.length_true_mm;
  s.width_err_mm = m.width - s.width_true_mm;
  const double da = std::fabs(std::remainder(m.heading - th, 2 * kPi));
  s.axis_err_deg = std::fabs(std::remainder(da, kPi)) * 180 / kPi;
  s.heading_err_deg = m.resolved ? da * 180 / kPi : s.axis_err_deg;
  s.wrong = m.resolved && da > kPi / 2;
  s.centre_err_mm = std::hypot(m.x - tx, m.y - ty);
  s.measured_height_mm = m.measured_height;
  return s;
}

struct Bin {
  const char* name;
  std::function<bool(const ModelScore&)> in;
};

std::vector<Bin> bins() {
  auto folded = [](const ModelScore& s) {   // 0: seen square to the lines (front/back), 90: end-on
    double a = std::fabs(s.view_deg);
    return a > 90 ? 180 - a : a;
  };
  return {
      {"range 300-500 mm", [](const ModelScore& s) { return !s.close && s.range_mm < 500; }},
      {"range 500-750 mm", [](const ModelScore& s) { return !s.close && s.range_mm >= 500 && s.range_mm < 750; }},
      {"range 750-1000 mm", [](const ModelScore& s) { return !s.close && s.range_mm >= 750; }},
      {"close (push position)", [](const ModelScore& s) { return s.close; }},
      {"seen front/back 0-30", [=](const ModelScore& s) { return !s.close && folded(s) < 30; }},
      {"oblique 30-60 deg", [=](const ModelScore& s) { return !s.close && folded(s) >= 30 && folded(s) < 60; }},
      {"end-on 60-90 deg", [=](const ModelScore& s) { return !s.close && folded(s) >= 60; }},
      {"in front (|view|<90)", [](const ModelScore& s) { return !s.close && std::fabs(s.view_deg) < 90; }},
      {"behind (|view|>=90)", [](const ModelScore& s) { return !s.close && std::fabs(s.view_deg) >= 90; }},
      {"length 150-215 mm", [](const ModelScore& s) { return !s.close && s.length_true_mm < 215; }},
      {"length 215-285 mm", [](const ModelScore& s) { return !s.close && s.length_true_mm >= 215 && s.length_true_mm < 285; }},
      {"length 285-350 mm", [](const ModelScore& s) { return !s.close && s.length_true_mm >= 285; }},
      {"width 80-120 mm", [](const ModelScore& s) { return !s.close && s.width_true_mm < 120; }},
      {"width 120-160 mm", [](const ModelScore& s) { return !s.close && s.width_true_mm >= 120 && s.width_true_mm < 160; }},
      {"width 160-200 mm", [](const ModelScore& s) { return !s.close && s.width_true_mm >= 160; }},
      {"height 50-85 mm", [](const ModelScore& s) { return !s.close && s.height_true_mm < 85; }},
      {"height 85-120 mm", [](const ModelScore& s) { return !s.close && s.height_true_mm >= 85; }},
  };
}

std::vector<ModelScore> select(const std::vector<ModelScore>& v, const std::function<bool(const ModelScore&)>& in) {
  std::vector<ModelScore> out;
  for (const ModelScore& s : v)
    if (in(s)) out.push_back(s);
  return out;
}

std::string fmt(double v, int prec = 1) {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

}  // namespace

Summary summarize(const std::vector<ModelScore>& v) {
  Summary s;
  std::vector<double> len, wid, head, axis, centre, height;
  for (const ModelScore& m : v) {
    ++s.n;
    axis.push_back(m.axis_err_deg);
    if (m.resolved) {
      ++s.resolved;
      head.push_back(m.heading_err_deg);
    }
    if (m.wrong) ++s.wrong;
    if (m.length_known) {
      len.push_back(std::fabs(m.length_err_mm));
      if (std::fabs(m.length_err_mm) > kBadSizeMm) ++s.length_bad;
    }
    if (m.width_known) {
      wid.push_back(std::fabs(m.width_err_mm));
      if (std::fabs(m.width_err_mm) > kBadSizeMm) ++s.width_bad;
    }
    if (m.centre_known) centre.push_back(m.centre_err_mm);
    if (m.measured_height_mm > 0) height.push_back(std::fabs(m.measured_height_mm - m.height_true_mm));
  }
  s.length_n = len.size();
  s.width_n = wid.size();
  s.centre_n = centre.size();
  s.height_n = height.size();
  s.length_med = quantile(len, 0.5);
  s.length_p95 = quantile(len, 0.95);
  s.width_med = quantile(wid, 0.5);
  s.width_p95 = quantile(wid, 0.95);
  s.heading_med = quantile(head, 0.5);
  s.heading_p95 = quantile(head, 0.95);
  s.axis_med = quantile(axis, 0.5);
  s.centre_med = quantile(centre, 0.5);
  s.centre_p95 = quantile(centre, 0.95);
  s.height_med = quantile(height, 0.5);
  return s;
}

PairedSummary comparePerLog(const std::vector<ModelScore>& views, const std::vector<ModelScore>& merged) {
  PairedSummary out;
  auto pair = [&](Paired* p, const std::function<bool(const ModelScore&)>& known,
                  const std::function<double(const ModelScore&)>& err) {
    std::vector<double> me, se;
    for (const ModelScore& m : merged) {
      if (!known(m)) continue;
      std::vector<double> v;
      for (const ModelScore& s : views)
        if (s.log == m.log && known(s)) v.push_back(err(s));
      if (v.empty()) continue;
      const double single = quantile(v, 0.5);
      me.push_back(err(m));
      se.push_back(single);
      if (err(m) <= single) ++p->wins;
    }
    p->n = me.size();
    p->merged_med = quantile(me, 0.5);
    p->single_med = quantile(se, 0.5);
  };
  pair(&out.length, [](const ModelScore& s) { return s.length_known; },
       [](const ModelScore& s) { return std::fabs(s.length_err_mm); });
  pair(&out.width, [](const ModelScore& s) { return s.width_known; },
       [](const ModelScore& s) { return std::fabs(s.width_err_mm); });
  pair(&out.heading, [](const ModelScore& s) { return s.resolved; },
       [](const ModelScore& s) { return s.heading_err_deg; });
  return out;
}

void CogEval::addLog(const std::vector<std::uint8_t>& bytes, const std::string& name, const ReplayOptions& options) {
  const int log = static_cast<int>(logs_);
  ReplayOptions o = options;
  o.plan_views = false;   // the log's head moves are the look-around
  Replayer rp(bytes, o);
  bool have_last = false;
  EgoModel last{};
  msg::GroundTruth last_truth{};
  std::uint32_t last_frame = 0;
  std::size_t truths = 0;
  frames_ += rp.run([&](const FrameResult& r) {
    if (!r.has_truth) return;
    ++truths;
    if (r.lines.num_segments > 0) {
      const vision::TargetEstimate& v = rp.stack().cognition.lastView();
      if (v.present) {
        EgoModel m{v.centre.x, v.centre.y, v.heading_rad, v.length_mm, v.width_mm, 0,
                   v.length_known, v.width_known, v.centre_known,
                   v.orientation == vision::OrientationState::kResolved};
        views_.push_back(score(m, r.truth, log, r.index));
      }
    }
    if (r.has_target && r.target.present) {
      const BodyTarget b = toBody(r.target, r.odometry.x_mm, r.odometry.y_mm, r.odometry.theta_rad);
      const msg::TargetModel& t = r.target;
      last = EgoModel{b.x_mm, b.y_mm, b.orientation_rad, t.length_mm, t.width_mm, t.measured_height_mm,
                      (t.measured & msg::TargetModel::kLengthMeasured) != 0,
                      (t.measured & msg::TargetModel::kWidthMeasured) != 0,
                      (t.measured & msg::TargetModel::kCentreLocated) != 0, t.resolved != 0};
      last_truth = r.truth;
      last_frame = r.index;
      have_last = true;
    }
  });
  if (truths == 0) throw std::runtime_error(name + ": no ground truth records (not a simulator log?)");
  if (have_last) merged_.push_back(score(last, last_truth, log, last_frame));
  ++logs_;
}

void CogEval::addLogFile(const std::string& path, const ReplayOptions& options) {
  std::vector<std::uint8_t> bytes;
  std::string err;
  if (!readFile(path, &bytes, &err)) throw std::runtime_error(err);
  addLog(bytes, path, options);
}

std::string CogEval::report() const {
  std::ostringstream o;
  const Summary sv = summarize(views_), sm = summarize(merged_);
  char buf[400];
  std::snprintf(buf, sizeof buf, "%zu logs, %u camera frames, %zu single views of the box, %zu merged models\n",
                logs_, frames_, views_.size(), merged_.size());
  o << buf;
  auto row = [&](const char* what, const Summary& s) {
    std::snprintf(buf, sizeof buf,
                  "%-23s %5zu %5.1f%% %4zu | %6s %6s %4zu %3zu | %6s %6s %4zu %3zu | %6s %6s %5s | %6s\n", what, s.n,
                  s.n ? 100.0 * s.resolved / s.n : 0.0, s.wrong, fmt(s.length_med).c_str(),
                  fmt(s.length_p95).c_str(), s.length_n, s.length_bad, fmt(s.width_med).c_str(),
                  fmt(s.width_p95).c_str(), s.width_n, s.width_bad, fmt(s.heading_med, 2).c_str(),
                  fmt(s.heading_p95, 2).c_str(), fmt(s.axis_med, 2).c_str(), fmt(s.centre_med).c_str());
    o << buf;
  };
  const char* head =
      "                          n    res  wrong|  length mm (|err|)      |  width mm (|err|)       | orientation deg    | centre\n"
      "                                          |  med    p95    n  >20  |  med    p95    n  >20  |  med    p95  axis  |  med mm\n";
  o << "single views:\n" << head;
  row("all", sv);
  for (const Bin& b : bins()) {
    const std::vector<ModelScore> v = select(views_, b.in);
    if (!v.empty()) row(b.name, summarize(v));
  }
  o << "merged over each log's look-around (one model per log):\n" << head;
  row("all", sm);
  for (const Bin& b : bins()) {
    const std::vector<ModelScore> v = select(merged_, b.in);
    if (!v.empty()) row(b.name, summarize(v));
  }
  std::snprintf(buf, sizeof buf,
                "merged vs median single view: length %s vs %s mm, width %s vs %s mm, orientation %s vs %s deg, "
                "centre %s vs %s mm\n",
                fmt(sm.length_med, 2).c_str(), fmt(sv.length_med, 2).c_str(), fmt(sm.width_med, 2).c_str(),
                fmt(sv.width_med, 2).c_str(), fmt(sm.heading_med, 3).c_str(), fmt(sv.heading_med, 3).c_str(),
                fmt(sm.centre_med, 1).c_str(), fmt(sv.centre_med, 1).c_str());
  o << buf;
  const PairedSummary ps = comparePerLog(views_, merged_);
  std::snprintf(buf, sizeof buf,
                "merged vs the look-around's own median single view (medians over logs; merged at least as good in): "
                "length %s vs %s mm (%zu of %zu), width %s vs %s mm (%zu of %zu), orientation %s vs %s deg (%zu of %zu)\n",
                fmt(ps.length.merged_med, 2).c_str(), fmt(ps.length.single_med, 2).c_str(), ps.length.wins, ps.length.n,
                fmt(ps.width.merged_med, 2).c_str(), fmt(ps.width.single_med, 2).c_str(), ps.width.wins, ps.width.n,
                fmt(ps.heading.merged_med, 3).c_str(), fmt(ps.heading.single_med, 3).c_str(), ps.heading.wins,
                ps.heading.n);
  o << buf;
  if (sm.height_n) {
    std::snprintf(buf, sizeof buf, "measured height: %zu of %zu merged models, median |error| %s mm\n", sm.height_n,
                  sm.n, fmt(sm.height_med, 1).c_str());
    o << buf;
  }
  return o.str();
}

std::string CogEval::json() const {
  const Summary sv = summarize(views_), sm = summarize(merged_);
  const Summary close = summarize(select(views_, [](const ModelScore& s) { return s.close; }));
  const Summary close_m = summarize(select(merged_, [](const ModelScore& s) { return s.close; }));
  auto num = [](double v) { return std::isnan(v) ? std::string("null") : fmt(v, 3); };
  std::ostringstream o;
  auto obj = [&](const char* name, const Summary& s) {
    o << "\"" << name << "\":{\"n\":" << s.n << ",\"resolved\":" << s.resolved << ",\"confidently_wrong\":" << s.wrong
      << ",\"length_n\":" << s.length_n << ",\"length_mm_median\":" << num(s.length_med)
      << ",\"length_mm_p95\":" << num(s.length_p95) << ",\"length_wrong_sizes\":" << s.length_bad
      << ",\"width_n\":" << s.width_n << ",\"width_mm_median\":" << num(s.width_med)
      << ",\"width_mm_p95\":" << num(s.width_p95) << ",\"width_wrong_sizes\":" << s.width_bad
      << ",\"orientation_deg_median\":" << num(s.heading_med) << ",\"orientation_deg_p95\":" << num(s.heading_p95)
      << ",\"axis_deg_median\":" << num(s.axis_med) << ",\"centre_mm_median\":" << num(s.centre_med)
      << ",\"height_n\":" << s.height_n << ",\"height_mm_median\":" << num(s.height_med) << "}";
  };
  o << "{\"logs\":" << logs_ << ",\"frames\":" << frames_ << ",";
  obj("single", sv);
  o << ",";
  obj("merged", sm);
  o << ",";
  obj("close_single", close);
  o << ",";
  obj("close_merged", close_m);
  o << "}";
  return o.str();
}

std::string CogEval::outliers() const {
  std::ostringstream o;
  char buf[300];
  auto dump = [&](const char* what, const std::vector<ModelScore>& v) {
    for (const ModelScore& s : v) {
      const bool bad_len = s.length_known && std::fabs(s.length_err_mm) > kBadSizeMm;
      const bool bad_wid = s.width_known && std::fabs(s.width_err_mm) > kBadSizeMm;
      const bool bad_ori = s.resolved && s.heading_err_deg > 5;
      if (!(bad_len || bad_wid || bad_ori)) continue;
      std::snprintf(buf, sizeof buf,
                    "%s log %d frame %u: box %.0fx%.0fx%.0f at %.0f mm seen from %+.0f deg%s: length %+.1f%s width "
                    "%+.1f%s heading %.1f deg%s centre %.1f mm\n",
                    what, s.log, s.frame, s.length_true_mm, s.width_true_mm, s.height_true_mm, s.range_mm, s.view_deg,
                    s.close ? " (close)" : "", s.length_err_mm, s.length_known ? "" : "?", s.width_err_mm,
                    s.width_known ? "" : "?", s.heading_err_deg, s.resolved ? "" : " (unresolved)", s.centre_err_mm);
      o << buf;
    }
  };
  dump("view", views_);
  dump("merged", merged_);
  return o.str();
}

std::string CogEval::csv() const {
  std::ostringstream o;
  o << "kind,log,frame,range_mm,view_deg,length_true,width_true,height_true,close,length_known,length_err,"
       "width_known,width_err,resolved,heading_err,axis_err,centre_known,centre_err,wrong,measured_height\n";
  auto dump = [&](const char* what, const std::vector<ModelScore>& v) {
    for (const ModelScore& s : v) {
      o << what << ',' << s.log << ',' << s.frame << ',' << s.range_mm << ',' << s.view_deg << ',' << s.length_true_mm
        << ',' << s.width_true_mm << ',' << s.height_true_mm << ',' << s.close << ',' << s.length_known << ','
        << s.length_err_mm << ',' << s.width_known << ',' << s.width_err_mm << ',' << s.resolved << ','
        << s.heading_err_deg << ',' << s.axis_err_deg << ',' << s.centre_known << ',' << s.centre_err_mm << ','
        << s.wrong << ',' << s.measured_height_mm << '\n';
    }
  };
  dump("view", views_);
  dump("merged", merged_);
  return o.str();
}

std::vector<std::string> logsIn(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".hlog") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hakobu::replay
