#include "control/walk_calibration.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/ers7/robot.h"

namespace hakobu::control {
namespace {

// Normalisation scale per axis: the walk limits.
constexpr double kScale[kNumWalkAxes] = {ers7::kMaxForwardMmS, ers7::kMaxSidewaysMmS,
                                         ers7::kMaxTurnRadS};
constexpr double kRidge = 0.01;   // pull toward the identity, relative to the data's mean feature energy

void features(const double c[kNumWalkAxes], double f[WalkCalibration::kFeatures]) {
  const double x = c[kAxisForward];
  f[0] = x > 0 ? x : 0;
  f[1] = x < 0 ? x : 0;
  f[2] = c[kAxisStrafe];
  f[3] = c[kAxisTurn];
}

int featureScaleAxis(int feature) { return feature <= 1 ? kAxisForward : feature - 1; }

}  // namespace

std::uint8_t walkCalMeasuredAxes(const char* file_name) {
  if (!file_name) return 0;
  const char* base = std::strrchr(file_name, '/');
  base = base ? base + 1 : file_name;
  const char* dot = std::strrchr(base, '.');
  const std::size_t len = dot ? static_cast<std::size_t>(dot - base) : std::strlen(base);
  if (len < 2) return 0;
  const char a = base[len - 2], b = base[len - 1];
  const std::uint8_t F = axisBit(kAxisForward), S = axisBit(kAxisStrafe), T = axisBit(kAxisTurn);
  // "...fsr": every axis measured (hakobu walk measure --legged writes such tables).
  if (len >= 3 && base[len - 3] == 'f' && a == 's' && b == 'r') return F | S | T;
  if ((a == 'f' || a == 'b') && b == 's') return F | S;   // forward/backward + strafe
  if ((a == 'f' || a == 'b') && b == 'r') return F | T;   // forward/backward + rotate
  if (a == 's' && b == 'r') return S | T;                 // strafe + rotate
  if (a == 'r' && b == 'r') return T;                     // pure rotation
  return 0;
}

bool parseWalkCal(const char* text, std::size_t length, const char* file_name,
                  std::uint8_t measured_mask, WalkCalSample* out, std::size_t capacity,
                  std::size_t* count, WalkCalError* err) {
  const char* name = file_name ? file_name : "(walkcal)";
  auto fail = [&](int line, const char* what, int field) {
    if (err) {
      if (field > 0)
        std::snprintf(err->text, sizeof err->text, "%s:%d: field %d: %s", name, line, field, what);
      else
        std::snprintf(err->text, sizeof err->text, "%s:%d: %s", name, line, what);
    }
    return false;
  };
  if (measured_mask == 0 || measured_mask > 7) return fail(0, "no measured axes known for this file", 0);
  std::size_t pos = 0;
  int line = 0;
  char buf[256];
  while (pos < length) {
    ++line;
    std::size_t end = pos;
    while (end < length && text[end] != '\n') ++end;
    const std::size_t n = end - pos;
    if (n >= sizeof buf) return fail(line, "line too long", 0);
    std::memcpy(buf, text + pos, n);
    buf[n] = '\0';
    pos = end + 1;
    const char* p = buf;
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0' || *p == '#') continue;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      while (*p == ' ' || *p == '\t') ++p;
      if (*p == '\0' || *p == '\r') return fail(line, "missing (need 6 numbers)", i + 1);
      char* e = nullptr;
      v[i] = std::strtod(p, &e);
      if (e == p || !(*e == '\0' || *e == ' ' || *e == '\t' || *e == '\r'))
        return fail(line, "not a number", i + 1);
      if (!std::isfinite(v[i])) return fail(line, "not finite", i + 1);
      p = e;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p != '\0') return fail(line, "extra text after 6 numbers", 7);
    if (*count >= capacity) return fail(line, "too many samples for the caller's buffer", 0);
    WalkCalSample& s = out[(*count)++];
    for (int a = 0; a < kNumWalkAxes; ++a) {
      s.measured[a] = v[a];
      s.commanded[a] = v[3 + a];
    }
    s.measured_mask = measured_mask;
  }
  return true;
}

WalkCalibration::WalkCalibration() {
  for (int a = 0; a < kNumWalkAxes; ++a)
    for (int f = 0; f < kFeatures; ++f) gain_[a][f] = 0;
  gain_[kAxisForward][0] = gain_[kAxisForward][1] = 1;
  gain_[kAxisStrafe][2] = 1;
  gain_[kAxisTurn][3] = 1;
}

bool WalkCalibration::isIdentity() const {
  const WalkCalibration id;
  for (int a = 0; a < kNumWalkAxes; ++a)
    for (int f = 0; f < kFeatures; ++f)
      if (gain_[a][f] != id.gain_[a][f]) return false;
  return true;
}

bool WalkCalibration::fit(const WalkCalSample* samples, std::size_t n, WalkCalFitReport* report) {
  const WalkCalibration identity;
  WalkCalFitReport rep;
  double fitted[kNumWalkAxes][kFeatures];
  for (int a = 0; a < kNumWalkAxes; ++a) {
    Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
    Eigen::Vector4d atb = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const WalkCalSample& s = samples[i];
      if (!(s.measured_mask & axisBit(static_cast<WalkAxis>(a)))) continue;
      double f[kFeatures];
      features(s.commanded, f);
      Eigen::Vector4d x;
      for (int k = 0; k < kFeatures; ++k) x[k] = f[k] / kScale[featureScaleAxis(k)];
      ata += x * x.transpose();
      atb += x * (s.measured[a] / kScale[a]);
      ++rep.rows[a];
    }
    if (rep.rows[a] < static_cast<std::size_t>(kFeatures)) return false;
    // Ridge toward the identity's normalised gains.
    Eigen::Vector4d prior;
    for (int k = 0; k < kFeatures; ++k)
      prior[k] = identity.gain_[a][k] * kScale[featureScaleAxis(k)] / kScale[a];
    const double ridge = kRidge * ata.trace() / kFeatures;
    ata += ridge * Eigen::Matrix4d::Identity();
    atb += ridge * prior;
    const Eigen::Vector4d g = ata.ldlt().solve(atb);
    for (int k = 0; k < kFeatures; ++k) {
      if (!std::isfinite(g[k])) return false;
      fitted[a][k] = g[k] * kScale[a] / kScale[featureScaleAxis(k)];
    }
  }
  for (int a = 0; a < kNumWalkAxes; ++a)
    for (int k = 0; k < kFeatures; ++k) gain_[a][k] = fitted[a][k];
  // Residuals before and after.
  double se0[kNumWalkAxes] = {}, se1[kNumWalkAxes] = {}, sm[kNumWalkAxes] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const WalkCalSample& s = samples[i];
    const WalkVelocity c{s.commanded[0], s.commanded[1], s.commanded[2]};
    const WalkVelocity p = predict(c);
    const double pred[kNumWalkAxes] = {p.vx_mm_s, p.vy_mm_s, p.omega_rad_s};
    for (int a = 0; a < kNumWalkAxes; ++a) {
      if (!(s.measured_mask & axisBit(static_cast<WalkAxis>(a)))) continue;
      const double r0 = s.measured[a] - s.commanded[a];
      const double r1 = s.measured[a] - pred[a];
      se0[a] += r0 * r0;
      se1[a] += r1 * r1;
      sm[a] += std::fabs(s.measured[a]);
      if (std::fabs(r1) > rep.max_calibrated[a]) rep.max_calibrated[a] = std::fabs(r1);
    }
  }
  for (int a = 0; a < kNumWalkAxes; ++a) {
    const double m = static_cast<double>(rep.rows[a]);
    rep.rms_uncalibrated[a] = std::sqrt(se0[a] / m);
    rep.rms_calibrated[a] = std::sqrt(se1[a] / m);
    rep.mean_abs_measured[a] = sm[a] / m;
  }
  if (report) *report = rep;
  return true;
}

WalkVelocity WalkCalibration::predict(const WalkVelocity& c) const {
  const double cmd[kNumWalkAxes] = {c.vx_mm_s, c.vy_mm_s, c.omega_rad_s};
  double f[kFeatures];
  features(cmd, f);
  double out[kNumWalkAxes];
  for (int a = 0; a < kNumWalkAxes; ++a) {
    out[a] = 0;
    for (int k = 0; k < kFeatures; ++k) out[a] += gain_[a][k] * f[k];
  }
  return {out[0], out[1], out[2]};
}

WalkVelocity WalkCalibration::commandFor(const WalkVelocity& d) const {
  // predict() is linear on each side of vx = 0: solve both, keep the
  // consistent one (vx = 0 plane if neither is).
  const Eigen::Vector3d want(d.vx_mm_s, d.vy_mm_s, d.omega_rad_s);
  Eigen::Vector3d best = want;
  bool found = false;
  for (int side = 0; side < 2 && !found; ++side) {
    Eigen::Matrix3d m;
    for (int a = 0; a < kNumWalkAxes; ++a) {
      m(a, 0) = gain_[a][side];
      m(a, 1) = gain_[a][2];
      m(a, 2) = gain_[a][3];
    }
    if (std::fabs(m.determinant()) < 1e-12) continue;
    const Eigen::Vector3d x = m.partialPivLu().solve(want);
    if ((side == 0 && x[0] >= 0) || (side == 1 && x[0] <= 0)) {
      best = x;
      found = true;
    }
  }
  if (!found) {
    Eigen::Matrix2d m;
    m << gain_[1][2], gain_[1][3], gain_[2][2], gain_[2][3];
    if (std::fabs(m.determinant()) > 1e-12) {
      const Eigen::Vector2d x = m.partialPivLu().solve(Eigen::Vector2d(want[1], want[2]));
      best = Eigen::Vector3d(0, x[0], x[1]);
    }
  }
  return {best[0], best[1], best[2]};
}

bool loadWalkCalTable(const char* path, WalkCalibration* out, WalkCalFitReport* report, std::size_t* rows,
                      WalkCalError* err) {
  *rows = 0;
  std::FILE* f = std::fopen(path, "rb");
  if (!f) {
    std::snprintf(err->text, sizeof err->text, "%s: cannot read the walk calibration table", path);
    return false;
  }
  // One byte more than the largest table tells "too large" apart.
  static char text[kMaxTableBytes + 1];
  static WalkCalSample samples[kMaxTableRows];
  const std::size_t len = std::fread(text, 1, sizeof text, f);
  std::fclose(f);
  if (len == sizeof text) {
    std::snprintf(err->text, sizeof err->text, "%s: larger than %zu bytes: not a walk calibration table", path,
                  kMaxTableBytes);
    return false;
  }
  const std::uint8_t all = axisBit(kAxisForward) | axisBit(kAxisStrafe) | axisBit(kAxisTurn);
  if (!parseWalkCal(text, len, path, all, samples, kMaxTableRows, rows, err)) return false;
  WalkCalibration cal;
  WalkCalFitReport rep;
  if (!cal.fit(samples, *rows, &rep)) {
    std::snprintf(err->text, sizeof err->text, "%s: %zu rows: too few to fit a walk calibration (%d per axis needed)",
                  path, *rows, WalkCalibration::kFeatures);
    return false;
  }
  *out = cal;
  if (report) *report = rep;
  return true;
}

}  // namespace hakobu::control
