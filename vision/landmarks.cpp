#include "vision/landmarks.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace hakobu::vision {

namespace {

using control::Pose2D;

constexpr double kPi = 3.14159265358979323846;

void fail(SpecError* err, const char* fmt, ...) {
  if (!err) return;
  std::va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(err->text, sizeof err->text, fmt, ap);
  va_end(ap);
}

// Splits a NUL-terminated line into blank-separated tokens (in place).
std::size_t tokens(char* s, char** out, std::size_t max) {
  std::size_t n = 0;
  while (*s) {
    while (*s == ' ' || *s == '\t' || *s == '\r') *s++ = '\0';
    if (!*s) break;
    if (n == max) return max + 1;
    out[n++] = s;
    while (*s && *s != ' ' && *s != '\t' && *s != '\r') ++s;
  }
  return n;
}

bool number(const char* tok, double* out) {
  char* end = nullptr;
  const double v = std::strtod(tok, &end);
  if (end == tok || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

bool parseLandmarkMap(const char* text, std::size_t len, const char* file, const char* const* names,
                      std::size_t num_names, LandmarkMap* out, SpecError* err) {
  const char* f = file ? file : "<landmarks>";
  LandmarkMap map;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < len) {
    ++line_no;
    std::size_t end = pos;
    while (end < len && text[end] != '\n') ++end;
    char buf[200];
    const std::size_t n = end - pos;
    if (n >= sizeof buf) {
      fail(err, "%s:%d: line longer than %zu characters", f, line_no, sizeof buf - 1);
      return false;
    }
    std::memcpy(buf, text + pos, n);
    buf[n] = '\0';
    pos = end + 1;
    if (char* hash = std::strchr(buf, '#')) *hash = '\0';
    char* tok[8];
    const std::size_t nt = tokens(buf, tok, 7);
    if (nt == 0) continue;
    const char* rec = tok[0];
    double v[5];
    if (std::strcmp(rec, "line") == 0) {
      if (nt != 6) {
        fail(err, "%s:%d: \"line\" takes a colour and four numbers (x1 y1 x2 y2, mm)", f, line_no);
        return false;
      }
      std::size_t c = 0;
      while (c < num_names && std::strcmp(names[c], tok[1]) != 0) ++c;
      if (c == num_names || c == 0 || c >= 32) {
        fail(err, "%s:%d: colour: \"%s\" is not a colour class of the colour table", f, line_no, tok[1]);
        return false;
      }
      static const char* kField[4] = {"x1", "y1", "x2", "y2"};
      for (int k = 0; k < 4; ++k) {
        if (!number(tok[2 + k], &v[k])) {
          fail(err, "%s:%d: %s: \"%s\" is not a number", f, line_no, kField[k], tok[2 + k]);
          return false;
        }
      }
      if (std::hypot(v[2] - v[0], v[3] - v[1]) < 100.0) {
        fail(err, "%s:%d: line shorter than 100 mm: not a usable landmark", f, line_no);
        return false;
      }
      if (map.count == LandmarkMap::kMaxLines) {
        fail(err, "%s:%d: more than %zu lines", f, line_no, LandmarkMap::kMaxLines);
        return false;
      }
      FloorLine& l = map.line[map.count++];
      l.colour = static_cast<std::uint8_t>(c);
      l.a = {static_cast<float>(v[0]), static_cast<float>(v[1])};
      l.b = {static_cast<float>(v[2]), static_cast<float>(v[3])};
      map.colour_mask |= 1u << c;
    } else if (std::strcmp(rec, "width") == 0) {
      if (nt != 2 || !number(tok[1], &v[0]) || v[0] < 5.0 || v[0] > 200.0) {
        fail(err, "%s:%d: width: the tape width in mm (5-200)", f, line_no);
        return false;
      }
      map.tape_width_mm = static_cast<float>(v[0]);
    } else if (std::strcmp(rec, "start") == 0) {
      static const char* kField[3] = {"x_mm", "y_mm", "theta_deg"};
      if (nt != 4) {
        fail(err, "%s:%d: \"start\" takes x_mm y_mm theta_deg", f, line_no);
        return false;
      }
      for (int k = 0; k < 3; ++k) {
        if (!number(tok[1 + k], &v[k])) {
          fail(err, "%s:%d: start %s: \"%s\" is not a number", f, line_no, kField[k], tok[1 + k]);
          return false;
        }
      }
      map.start = Pose2D(v[0], v[1], v[2] * kPi / 180.0);
    } else {
      fail(err, "%s:%d: unknown record \"%s\" (line, width, start)", f, line_no, rec);
      return false;
    }
  }
  if (map.count == 0) {
    fail(err, "%s: no \"line\" record: a landmark map needs at least one line", f);
    return false;
  }
  *out = map;
  return true;
}

bool loadLandmarkMap(const char* path, const char* const* names, std::size_t num_names, LandmarkMap* out,
                     SpecError* err) {
  char buf[4097];
  std::size_t n = 0;
  if (!readConfigFile(path, "landmark map", buf, sizeof buf, &n, err)) return false;
  return parseLandmarkMap(buf, n, path, names, num_names, out, err);
}

void Localiser::setMap(const LandmarkMap& map, double sigma_mm, double sigma_rad) {
  map_ = map;
  counters_ = {};
  rejects_in_row_ = 0;
  have_odom_ = false;
  have_fix_ = false;
  reset(map.start, Pose2D(), sigma_mm, sigma_rad);
}

void Localiser::reset(const Pose2D& world_pose, const Pose2D& odom_pose, double sigma_mm, double sigma_rad) {
  x_ = world_pose;
  odom_ = odom_pose;
  std::memset(P_, 0, sizeof P_);
  P_[0][0] = P_[1][1] = sigma_mm * sigma_mm;
  P_[2][2] = sigma_rad * sigma_rad;
  drift_rad_ = drift_mm_ = 0.0;
}

void Localiser::onOdometry(const Pose2D& odom_pose, double distance_mm) {
  if (!have_odom_) {
    // The odometry's origin is the map's start: the first pose places the robot.
    x_ = map_.start * odom_pose;
    odom_ = odom_pose;
    dist_ = distance_mm;
    have_odom_ = true;
    return;
  }
  const Pose2D d = odom_.inverse() * odom_pose;
  const double walked = std::max(distance_mm - dist_, std::hypot(d.x, d.y));
  const double c = std::cos(x_.theta), s = std::sin(x_.theta);
  // F = d(x * d)/dx; only the heading column differs from the identity.
  const double f02 = -s * d.x - c * d.y, f12 = c * d.x - s * d.y;
  double FP[3][3];
  for (int j = 0; j < 3; ++j) {
    FP[0][j] = P_[0][j] + f02 * P_[2][j];
    FP[1][j] = P_[1][j] + f12 * P_[2][j];
    FP[2][j] = P_[2][j];
  }
  double N[3][3];
  for (int i = 0; i < 3; ++i) {
    N[i][0] = FP[i][0] + FP[i][2] * f02;
    N[i][1] = FP[i][1] + FP[i][2] * f12;
    N[i][2] = FP[i][2];
  }
  std::memcpy(P_, N, sizeof P_);
  // The gain errors' sigma since the last correction grows by dh (rad) and
  // dp (mm): its variance by (s + d)^2 - s^2.
  const double dh = p_.heading_per_mm_forward * std::fabs(d.x) + p_.heading_per_mm_sideways * std::fabs(d.y) +
                    p_.heading_per_rad * std::fabs(d.theta);
  const double dp = p_.position_per_mm_forward * std::fabs(d.x) + p_.position_per_mm_sideways * std::fabs(d.y);
  const double qp = p_.position_per_sqrt_mm * p_.position_per_sqrt_mm * walked + dp * (2.0 * drift_mm_ + dp);
  const double qh = p_.heading_per_sqrt_mm * p_.heading_per_sqrt_mm * walked + dh * (2.0 * drift_rad_ + dh);
  drift_rad_ += dh;
  drift_mm_ += dp;
  P_[0][0] += qp;
  P_[1][1] += qp;
  P_[2][2] += qh;
  x_ = x_ * d;
  odom_ = odom_pose;
  dist_ = std::max(dist_, distance_mm);
}

bool Localiser::observe(const PlaneLine& seg, std::uint8_t colour, const Pose2D& odom_from_ego, std::uint64_t t_us) {
  if (map_.empty() || colour >= 32 || !(map_.colour_mask & (1u << colour))) return false;
  ++counters_.segments;
  const double len = std::hypot(seg.b.x - seg.a.x, seg.b.y - seg.a.y);
  if (len < p_.min_segment_mm) {
    ++counters_.short_;
    return false;
  }
  // The ends in the body frame of the estimate (latest odometry), then in the world.
  const Pose2D body_from_ego = odom_.inverse() * odom_from_ego;
  const Eigen::Vector2d pa = body_from_ego.transform(Eigen::Vector2d(seg.a.x, seg.a.y));
  const Eigen::Vector2d pb = body_from_ego.transform(Eigen::Vector2d(seg.b.x, seg.b.y));
  const Eigen::Vector2d qa = x_.transform(pa), qb = x_.transform(pb);
  const Eigen::Vector2d xr(x_.x, x_.y);
  const double range_a = std::hypot(seg.a.x, seg.a.y), range_b = std::hypot(seg.b.x, seg.b.y);
  if (range_a > p_.max_range_mm || range_b > p_.max_range_mm) {
    ++counters_.far;
    return false;
  }
  auto endVar = [&](double sigma, double range_mm) {
    const double r = p_.range_sigma_mm_per_m2 * (range_mm * 1e-3) * (range_mm * 1e-3);
    return sigma * sigma + p_.end_floor_mm * p_.end_floor_mm + r * r;
  };
  const double ra2 = endVar(seg.sigma_a_mm, range_a), rb2 = endVar(seg.sigma_b_mm, range_b);
  const Eigen::Vector2d dir = (qb - qa) / len;
  int best = -1;
  double best_d2 = p_.gate_chi2, second_d2 = p_.gate_chi2;
  double bH[2][3] = {}, bnu[2] = {}, bS[2][2] = {};
  for (std::size_t i = 0; i < map_.count; ++i) {
    const FloorLine& L = map_.line[i];
    if (L.colour != colour) continue;
    const Eigen::Vector2d a(L.a.x, L.a.y), b(L.b.x, L.b.y);
    const double llen = (b - a).norm();
    const Eigen::Vector2d u = (b - a) / llen, n(-u.y(), u.x());
    if (std::fabs(dir.x() * u.y() - dir.y() * u.x()) > std::sin(p_.max_angle_rad)) continue;
    const double ta = (qa - a).dot(u), tb = (qb - a).dot(u);
    const double m = p_.along_margin_mm;
    if (ta < -m || ta > llen + m || tb < -m || tb > llen + m) continue;
    // Perpendicular offsets of the two ends (the measurement: 0).
    double H[2][3], nu[2];
    const Eigen::Vector2d q[2] = {qa, qb};
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d rel = q[k] - xr;
      H[k][0] = n.x();
      H[k][1] = n.y();
      H[k][2] = n.x() * -rel.y() + n.y() * rel.x();
      nu[k] = -(q[k] - a).dot(n);
    }
    double S[2][2];
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        double acc = 0;
        for (int j = 0; j < 3; ++j)
          for (int l = 0; l < 3; ++l) acc += H[r][j] * P_[j][l] * H[c][l];
        S[r][c] = acc;
      }
    }
    S[0][0] += ra2;
    S[1][1] += rb2;
    const double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    if (!(det > 0.0)) continue;
    const double d2 = (S[1][1] * nu[0] * nu[0] - 2.0 * S[0][1] * nu[0] * nu[1] + S[0][0] * nu[1] * nu[1]) / det;
    if (d2 < best_d2) {
      second_d2 = best_d2;
      best_d2 = d2;
      best = static_cast<int>(i);
      std::memcpy(bH, H, sizeof H);
      std::memcpy(bnu, nu, sizeof nu);
      std::memcpy(bS, S, sizeof S);
    } else if (d2 < second_d2) {
      second_d2 = d2;
    }
  }
  if (best >= 0 && second_d2 < best_d2 + p_.ambiguity_chi2) {
    // Another line of the map explains it nearly as well (parallel lines
    // of a grid, an estimate unsure across them): which one it is, this
    // segment cannot tell.  Neither refused nor used.
    ++counters_.ambiguous;
    return false;
  }
  if (best < 0) {
    ++counters_.rejected;
    if (++rejects_in_row_ >= p_.lost_after_rejects) {
      rejects_in_row_ = 0;
      ++counters_.widened;
      P_[0][0] += p_.lost_sigma_mm * p_.lost_sigma_mm;
      P_[1][1] += p_.lost_sigma_mm * p_.lost_sigma_mm;
      P_[2][2] += p_.lost_sigma_rad * p_.lost_sigma_rad;
    }
    return false;
  }
  rejects_in_row_ = 0;
  last_.seg = seg;
  last_.odom_from_ego = odom_from_ego;
  last_.line = best;
  last_.d2 = static_cast<float>(best_d2);
  last_.offset_a_mm = static_cast<float>(-bnu[0]);
  last_.offset_b_mm = static_cast<float>(-bnu[1]);
  // K = P H^T S^-1; x += K nu; P = (I - K H) P.
  const double det = bS[0][0] * bS[1][1] - bS[0][1] * bS[1][0];
  const double Si[2][2] = {{bS[1][1] / det, -bS[0][1] / det}, {-bS[1][0] / det, bS[0][0] / det}};
  double PHt[3][2];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k) PHt[i][k] = P_[i][0] * bH[k][0] + P_[i][1] * bH[k][1] + P_[i][2] * bH[k][2];
  double K[3][2];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k) K[i][k] = PHt[i][0] * Si[0][k] + PHt[i][1] * Si[1][k];
  double dx[3];
  for (int i = 0; i < 3; ++i) dx[i] = K[i][0] * bnu[0] + K[i][1] * bnu[1];
  double KH[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) KH[i][j] = K[i][0] * bH[0][j] + K[i][1] * bH[1][j];
  double N[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = P_[i][j];
      for (int l = 0; l < 3; ++l) acc -= KH[i][l] * P_[l][j];
      N[i][j] = acc;
    }
  // Symmetric again (rounding).
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < i; ++j) N[i][j] = N[j][i] = 0.5 * (N[i][j] + N[j][i]);
  const double prior_pos = P_[0][0] + P_[1][1], prior_rad = P_[2][2];
  std::memcpy(P_, N, sizeof P_);
  const double min_mm2 = p_.min_sigma_mm * p_.min_sigma_mm, min_rad2 = p_.min_sigma_rad * p_.min_sigma_rad;
  P_[0][0] = std::max(P_[0][0], min_mm2);
  P_[1][1] = std::max(P_[1][1], min_mm2);
  P_[2][2] = std::max(P_[2][2], min_rad2);
  // What the segment measured of the gain errors' drift is gone from it.
  if (prior_pos > 0.0) drift_mm_ *= std::sqrt(std::min(1.0, (P_[0][0] + P_[1][1]) / prior_pos));
  if (prior_rad > 0.0) drift_rad_ *= std::sqrt(std::min(1.0, P_[2][2] / prior_rad));
  x_ = Pose2D(x_.x + dx[0], x_.y + dx[1], x_.theta + dx[2]);
  ++counters_.accepted;
  have_fix_ = true;
  last_fix_us_ = t_us;
  return true;
}

Pose2D Localiser::worldFromOdom() const { return x_ * odom_.inverse(); }

double Localiser::positionSigma() const {
  const double a = P_[0][0], b = P_[0][1], d = P_[1][1];
  const double mid = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::sqrt(std::max(0.0, mid + r));
}

double Localiser::headingSigma() const { return std::sqrt(std::max(0.0, P_[2][2])); }

}  // namespace hakobu::vision
