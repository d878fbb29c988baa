// The evaluation report: Markdown plus PNG plots drawn with OpenCV
// (top-down trajectories of robot and box, error histograms).
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/eval/compare.h"
#include "tools/eval/eval.h"

namespace hakobu::eval {

using control::pilot::Footprint;
using control::pilot::Vec2;

namespace {

constexpr double kDeg = 57.29577951308232;

struct View {
  double cx, cy, scale;   // world mm at the image centre, px per mm
  int size;
  cv::Point px(double x, double y) const {
    return {static_cast<int>(std::lround(size / 2 + (x - cx) * scale)),
            static_cast<int>(std::lround(size / 2 - (y - cy) * scale))};
  }
};

void drawRect(cv::Mat& img, const View& v, const Pose& p, double front, double rear, double hw,
              const cv::Scalar& colour, int thickness) {
  const Vec2 c[4] = {{front, hw}, {-rear, hw}, {-rear, -hw}, {front, -hw}};
  std::vector<cv::Point> pts;
  for (const Vec2& l : c) {
    const Vec2 w = p.transform(l);
    pts.push_back(v.px(w.x(), w.y()));
  }
  cv::polylines(img, pts, true, colour, thickness, cv::LINE_AA);
}

void drawBox(cv::Mat& img, const View& v, const Box& b, const cv::Scalar& colour, int thickness) {
  drawRect(img, v, b.pose, 0.5 * b.size_x_mm, 0.5 * b.size_x_mm, 0.5 * b.size_y_mm, colour, thickness);
  // A tick on the front face (object-centric +x).
  const Vec2 f0 = b.pose.transform(Vec2(0.5 * b.size_x_mm, 0.0));
  const Vec2 f1 = b.pose.transform(Vec2(0.5 * b.size_x_mm + 40.0, 0.0));
  cv::line(img, v.px(f0.x(), f0.y()), v.px(f1.x(), f1.y()), colour, thickness, cv::LINE_AA);
}

void drawArrow(cv::Mat& img, const View& v, const Pose& p, double len, const cv::Scalar& colour) {
  const Vec2 a = p.transform(Vec2(len, 0.0));
  cv::arrowedLine(img, v.px(p.x, p.y), v.px(a.x(), a.y()), colour, 2, cv::LINE_AA, 0, 0.3);
}

void drawTrialInto(cv::Mat& img, const TrialResult& t, const std::string& title) {
  const int size = img.cols;
  // Fit the path, the boxes and the goal.
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  auto grow = [&](double x, double y, double r) {
    xmin = std::min(xmin, x - r); xmax = std::max(xmax, x + r);
    ymin = std::min(ymin, y - r); ymax = std::max(ymax, y + r);
  };
  grow(t.box_start.pose.x, t.box_start.pose.y, 0.6 * (t.box_start.size_x_mm + t.box_start.size_y_mm));
  grow(t.box_end.pose.x, t.box_end.pose.y, 0.6 * (t.box_end.size_x_mm + t.box_end.size_y_mm));
  grow(t.goal.x, t.goal.y, 150.0);
  for (const Sample& s : t.path) grow(s.robot.x, s.robot.y, 200.0);
  View v;
  v.cx = 0.5 * (xmin + xmax);
  v.cy = 0.5 * (ymin + ymax);
  v.size = size;
  v.scale = 0.9 * size / std::max(300.0, std::max(xmax - xmin, ymax - ymin));
  img.setTo(cv::Scalar(255, 255, 255));
  // 100 mm grid.
  for (double g = std::floor((v.cx - size / v.scale) / 100.0) * 100.0; g < v.cx + size / v.scale; g += 100.0)
    cv::line(img, v.px(g, v.cy - size / v.scale), v.px(g, v.cy + size / v.scale), cv::Scalar(235, 235, 235), 1);
  for (double g = std::floor((v.cy - size / v.scale) / 100.0) * 100.0; g < v.cy + size / v.scale; g += 100.0)
    cv::line(img, v.px(v.cx - size / v.scale, g), v.px(v.cx + size / v.scale, g), cv::Scalar(235, 235, 235), 1);
  const Footprint fp = control::pilot::defaultFootprint();
  drawBox(img, v, t.box_start, cv::Scalar(170, 170, 170), 1);
  // Box path (centre), robot path coloured by phase.
  for (std::size_t i = 1; i < t.path.size(); ++i) {
    const Sample& a = t.path[i - 1];
    const Sample& b = t.path[i];
    cv::line(img, v.px(a.box.x, a.box.y), v.px(b.box.x, b.box.y), cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
    const cv::Scalar c = b.phase == static_cast<std::uint8_t>(control::Pilot::Phase::kPush)
                             ? cv::Scalar(0, 140, 255)
                             : cv::Scalar(40, 40, 220);
    cv::line(img, v.px(a.robot.x, a.robot.y), v.px(b.robot.x, b.robot.y), c, 2, cv::LINE_AA);
  }
  for (std::size_t i = 1; i < t.believed_path.size(); ++i)
    cv::line(img, v.px(t.believed_path[i - 1].x, t.believed_path[i - 1].y),
             v.px(t.believed_path[i].x, t.believed_path[i].y), cv::Scalar(180, 40, 180), 1, cv::LINE_AA);
  drawBox(img, v, t.box_end, cv::Scalar(200, 120, 40), 2);
  cv::circle(img, v.px(t.goal.x, t.goal.y), 6, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
  drawArrow(img, v, t.goal, 60.0, cv::Scalar(0, 160, 0));
  if (!t.path.empty()) {
    const Pose& r0 = t.path.front().robot;
    const Pose& r1 = t.path.back().robot;
    drawRect(img, v, r0, fp.front_mm, fp.rear_mm, fp.half_width_mm, cv::Scalar(150, 150, 230), 1);
    drawRect(img, v, r1, fp.front_mm, fp.rear_mm, fp.half_width_mm, cv::Scalar(40, 40, 220), 2);
    drawArrow(img, v, r1, 80.0, cv::Scalar(40, 40, 220));
  }
  const cv::Scalar ink = t.success ? cv::Scalar(0, 120, 0) : cv::Scalar(0, 0, 200);
  cv::putText(img, title, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  char line[160];
  std::snprintf(line, sizeof line, "%s  %.0f mm  %.1f deg  %.0f s", t.success ? "ok" : t.failure.c_str(),
                t.error_mm, t.error_deg, t.time_s);
  cv::putText(img, line, {6, 34}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  std::snprintf(line, sizeof line, "100 mm grid  %.0f mm across", size / v.scale);
  cv::putText(img, line, {6, size - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
}

void histogram(cv::Mat& img, const std::vector<double>& values, double limit, const std::string& title,
               const std::string& unit) {
  img.setTo(cv::Scalar(255, 255, 255));
  const int bins = 20, w = img.cols, h = img.rows;
  double top = 0.0;
  for (double x : values) top = std::max(top, x);
  top = std::max(top, limit * 1.2);
  std::vector<int> count(bins, 0);
  for (double x : values) count[std::min(bins - 1, static_cast<int>(x / top * bins))]++;
  const int cmax = std::max(1, *std::max_element(count.begin(), count.end()));
  const int left = 40, bottom = h - 30, plot_w = w - 60, plot_h = h - 70;
  for (int i = 0; i < bins; ++i) {
    const int x0 = left + plot_w * i / bins, x1 = left + plot_w * (i + 1) / bins - 2;
    const int y0 = bottom - plot_h * count[i] / cmax;
    cv::rectangle(img, {x0, y0}, {x1, bottom}, cv::Scalar(200, 130, 60), cv::FILLED);
  }
  const int xl = left + static_cast<int>(plot_w * limit / top);
  cv::line(img, {xl, bottom - plot_h}, {xl, bottom}, cv::Scalar(0, 0, 200), 2);
  cv::line(img, {left, bottom}, {left + plot_w, bottom}, cv::Scalar(0, 0, 0), 1);
  char buf[96];
  std::snprintf(buf, sizeof buf, "0");
  cv::putText(img, buf, {left - 4, bottom + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  std::snprintf(buf, sizeof buf, "%.0f %s", top, unit.c_str());
  cv::putText(img, buf, {left + plot_w - 50, bottom + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  std::snprintf(buf, sizeof buf, "limit %.0f", limit);
  cv::putText(img, buf, {xl + 4, bottom - plot_h + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 200), 1);
  std::snprintf(buf, sizeof buf, "max count %d", cmax);
  cv::putText(img, buf, {left, bottom - plot_h - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80), 1);
  cv::putText(img, title, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

}  // namespace

bool makeDirs(const std::string& d, std::string* error) {
  std::string cur;
  for (std::size_t i = 0; i <= d.size(); ++i) {
    if (i == d.size() || d[i] == '/') {
      if (!cur.empty() && ::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) {
        *error = cur + ": " + std::strerror(errno);
        return false;
      }
    }
    if (i < d.size()) cur += d[i];
  }
  return true;
}

bool drawSnapshot(const TrialResult& partial, const Box* model_world, const std::vector<std::string>& lines,
                  const std::string& png_path, int size_px) {
  cv::Mat img(size_px, size_px, CV_8UC3);
  drawTrialInto(img, partial, lines.empty() ? std::string() : lines[0]);
  // Blank the trial's outcome line; the caller's lines replace it.
  cv::rectangle(img, {0, 20}, {size_px - 1, 40}, cv::Scalar(255, 255, 255), cv::FILLED);
  if (model_world) {
    // Redo the view to place the model: same fit as drawTrialInto.
    double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
    auto grow = [&](double x, double y, double r) {
      xmin = std::min(xmin, x - r); xmax = std::max(xmax, x + r);
      ymin = std::min(ymin, y - r); ymax = std::max(ymax, y + r);
    };
    grow(partial.box_start.pose.x, partial.box_start.pose.y, 0.6 * (partial.box_start.size_x_mm + partial.box_start.size_y_mm));
    grow(partial.box_end.pose.x, partial.box_end.pose.y, 0.6 * (partial.box_end.size_x_mm + partial.box_end.size_y_mm));
    grow(partial.goal.x, partial.goal.y, 150.0);
    for (const Sample& s : partial.path) grow(s.robot.x, s.robot.y, 200.0);
    View v;
    v.cx = 0.5 * (xmin + xmax);
    v.cy = 0.5 * (ymin + ymax);
    v.size = size_px;
    v.scale = 0.9 * size_px / std::max(300.0, std::max(xmax - xmin, ymax - ymin));
    drawBox(img, v, *model_world, cv::Scalar(180, 40, 180), 1);
  }
  for (std::size_t i = 1; i < lines.size(); ++i)
    cv::putText(img, lines[i], {6, 16 + 18 * static_cast<int>(i)}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  return cv::imwrite(png_path, img);
}

bool drawTrial(const TrialResult& t, const std::string& png_path, int size_px, const std::string& title) {
  cv::Mat img(size_px, size_px, CV_8UC3);
  drawTrialInto(img, t, title);
  return cv::imwrite(png_path, img);
}

bool writeReport(const SuiteResult& r, const SuiteOptions& o, const std::string& dir, std::string* error) {
  if (!makeDirs(dir, error)) return false;
  // Trajectories: up to 12 recorded trials, failures first.
  std::vector<const TrialResult*> show;
  for (const TrialResult& t : r.results)
    if (!t.path.empty() && !t.success) show.push_back(&t);
  for (const TrialResult& t : r.results)
    if (!t.path.empty() && t.success) show.push_back(&t);
  if (show.size() > 12) show.resize(12);
  const int cell = 320, cols = 4;
  const int rows = std::max<int>(1, static_cast<int>((show.size() + cols - 1) / cols));
  cv::Mat grid(rows * cell, cols * cell, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < show.size(); ++i) {
    cv::Mat sub = grid(cv::Rect(static_cast<int>(i % cols) * cell, static_cast<int>(i / cols) * cell, cell, cell));
    char title[80];
    std::snprintf(title, sizeof title, "%s #%d %s", suiteName(r.suite), show[i]->index, show[i]->fault.c_str());
    drawTrialInto(sub, *show[i], title);
    cv::rectangle(sub, {0, 0}, {cell - 1, cell - 1}, cv::Scalar(180, 180, 180), 1);
  }
  if (!cv::imwrite(dir + "/trajectories.png", grid)) {
    *error = dir + "/trajectories.png: cannot write";
    return false;
  }
  std::vector<double> em, ed;
  for (const TrialResult& t : r.results)
    if (!t.hung) {
      if (!std::isnan(t.error_mm)) em.push_back(t.error_mm);
      ed.push_back(t.error_deg);
    }
  const double lim_mm = r.suite == Suite::kGoto ? 40.0 : r.suite == Suite::kPushTo ? 50.0 : 75.0;
  cv::Mat hist(260, 1000, CV_8UC3);
  cv::Mat left = hist(cv::Rect(0, 0, 500, 260)), right = hist(cv::Rect(500, 0, 500, 260));
  histogram(left, em, lim_mm, std::string(suiteName(r.suite)) + ": final position error", "mm");
  histogram(right, ed, 10.0, std::string(suiteName(r.suite)) + ": final angle error", "deg");
  if (!cv::imwrite(dir + "/errors.png", hist)) {
    *error = dir + "/errors.png: cannot write";
    return false;
  }
  {
    std::ofstream js(dir + "/result.json");
    js << resultsJson(r) << "\n";
    if (!js) {
      *error = dir + "/result.json: cannot write";
      return false;
    }
  }
  {
    std::ofstream csv(dir + "/trials.csv");
    csv << trialsCsv(r, o);
    if (!csv) {
      *error = dir + "/trials.csv: cannot write";
      return false;
    }
  }
  std::ofstream md(dir + "/report.md");
  if (!md) {
    *error = dir + "/report.md: cannot write";
    return false;
  }
  md << "# hakobu eval: " << suiteName(r.suite) << "\n\n";
  md << "World: **" << r.world << "**.\n\n";
  if (!o.command.empty()) md << "Command: `" << o.command << "`\n\n";
  else
    md << "Command: `hakobu eval --suite " << suiteName(r.suite) << " --trials " << o.trials << " --seed " << o.seed
       << (o.kind == WorldKind::kPlan ? " --world plan" : "") << (o.legged ? " --legged" : "") << " --report " << dir
       << "`\n\n";
  md << "```\n" << resultsTable(r) << "```\n\n";
  md << "JSON (`--json`): `" << resultsJson(r) << "`\n\n";
  md << "Every trial's outcome is in `trials.csv`; `hakobu eval --compare OTHER_DIR " << dir
     << "` tells a change of the success rate from chance, trial by trial (same suite and seed).\n\n";
  // Failures by reason, with trials to rerun one at a time.
  std::map<std::string, std::vector<int>> by_reason;
  for (const TrialResult& t : r.results)
    if (!t.success) by_reason[t.failure.empty() ? "UNKNOWN" : t.failure].push_back(t.index);
  if (!by_reason.empty()) {
    md << "## Failures by reason\n\nRerun one: `hakobu eval --suite " << suiteName(r.suite) << " --seed " << o.seed
       << (o.kind == WorldKind::kPlan ? " --world plan" : "") << " --trial I"
       << (o.kind == WorldKind::kSim ? " [--log trial.hlog]" : "") << "`.\n\n";
    for (const auto& f : by_reason) {
      md << "- **" << f.first << "** (" << f.second.size() << "): trials";
      for (std::size_t i = 0; i < f.second.size() && i < 12; ++i) md << " " << f.second[i];
      if (f.second.size() > 12) md << " ...";
      md << "\n";
    }
    md << "\n";
  }
  int wrong = 0;
  for (const TrialResult& t : r.results)
    if (!t.hung && t.claim_wrong) ++wrong;
  if (wrong > 0) {
    md << "## The Pilot's claim against the truth\n\n" << wrong
       << " ended trials where the Pilot's event (success or failure) disagrees with the ground truth:";
    int n = 0;
    for (const TrialResult& t : r.results)
      if (!t.hung && t.claim_wrong && n++ < 20) md << " " << t.index << (t.pilot_success ? " (claimed success)" : " (claimed failure)");
    md << "\n\n";
  }
  md << "Criteria: ";
  switch (r.suite) {
    case Suite::kGoto: md << "within 40 mm and 10 deg of the goal, no contact during the approach."; break;
    case Suite::kPush: md << "box displacement within 15 % of the request, box heading within 10 deg of the request."; break;
    case Suite::kPushTo: md << "box within 50 mm and 10 deg of the goal pose."; break;
    case Suite::kFaults: md << "every trial recovers (meets its base criterion) or fails cleanly with a reason; none hangs."; break;
  }
  md << "\n\nStrokes / standing: the error of the push as the Pilot believed it (the box's distance from where it stood "
        "when the push began, and its turn since; belief minus truth) that its decisions after a stroke added, and "
        "those while the box stood (re-models, re-measures from nearer, drift corrections); the two add up to the "
        "belief's error of the push at its last decision.";
  md << "\n\n![trajectories](trajectories.png)\n\nRed: robot (orange while pushing), blue: box (grey: at the start), "
        "green: goal.\n\n![errors](errors.png)\n\n";
  md << "| trial | fault | success | Pilot said | error mm | error deg | time s | CPU s | cycles | contacts | odometry off mm/deg | belief off mm/deg | strokes: belief error added mm/deg | standing: mm/deg | outcome |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TrialResult& t : r.results) {
    char row[480], split[64] = "- | -";
    if (t.strokes >= 0)
      std::snprintf(split, sizeof split, "%d: %+.0f / %+.1f | %+.0f / %+.1f", t.strokes, t.stroke_err_mm, t.stroke_err_deg,
                    t.stand_err_mm, t.stand_err_deg);
    std::snprintf(row, sizeof row, "| %d | %s | %s | %s | %.1f | %.2f | %.1f | %.1f | %d | %d | %.0f / %.1f | %.0f / %.1f | %s | %s |\n", t.index,
                  t.fault.empty() ? "-" : t.fault.c_str(), t.success ? "yes" : "no",
                  t.hung ? "-" : t.pilot_success ? "success" : "failure", t.error_mm, t.error_deg, t.time_s, t.cpu_s,
                  t.cycles, t.approach_contacts, t.odo_err_mm, t.odo_err_deg, t.belief_err_mm, t.belief_err_deg, split,
                  t.success ? t.text.c_str() : (t.failure + " " + t.text).c_str());
    md << row;
  }
  return static_cast<bool>(md);
}

}  // namespace hakobu::eval
