#include "tools/sim/walk_model.h"

#include "hal/ers7/robot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hakobu::sim {
namespace {

constexpr int kAxes = control::kNumWalkAxes;

double commandOn(const control::WalkVelocity& c, int b) {
  return b == 0 ? c.vx_mm_s : b == 1 ? c.vy_mm_s : c.omega_rad_s;
}

// Solves the n x n system m x = v in place (Gaussian elimination with
// partial pivoting); false when singular.
bool solve(double m[kAxes][kAxes], double v[kAxes], int n, double x[kAxes]) {
  for (int i = 0; i < n; ++i) {
    int p = i;
    for (int r = i + 1; r < n; ++r)
      if (std::fabs(m[r][i]) > std::fabs(m[p][i])) p = r;
    if (std::fabs(m[p][i]) < 1e-300) return false;
    if (p != i) {
      for (int c = 0; c < n; ++c) std::swap(m[i][c], m[p][c]);
      std::swap(v[i], v[p]);
    }
    for (int r = i + 1; r < n; ++r) {
      const double f = m[r][i] / m[i][i];
      for (int c = i; c < n; ++c) m[r][c] -= f * m[i][c];
      v[r] -= f * v[i];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = v[i];
    for (int c = i + 1; c < n; ++c) s -= m[i][c] * x[c];
    x[i] = s / m[i][i];
  }
  return true;
}

// Non-negative least squares of y on the columns of x (3 columns): the best
// of the 7 column subsets whose unconstrained solution is non-negative.
void nnls3(const std::vector<std::array<double, kAxes>>& x, const std::vector<double>& y, double out[kAxes]) {
  double best_sse = -1;
  for (int a = 0; a < kAxes; ++a) out[a] = 0;
  for (int mask = 1; mask < (1 << kAxes); ++mask) {
    int cols[kAxes], n = 0;
    for (int b = 0; b < kAxes; ++b)
      if (mask & (1 << b)) cols[n++] = b;
    double m[kAxes][kAxes] = {}, v[kAxes] = {}, g[kAxes] = {};
    for (std::size_t i = 0; i < x.size(); ++i)
      for (int r = 0; r < n; ++r) {
        v[r] += x[i][cols[r]] * y[i];
        for (int c = 0; c < n; ++c) m[r][c] += x[i][cols[r]] * x[i][cols[c]];
      }
    if (!solve(m, v, n, g)) continue;
    bool feasible = true;
    for (int r = 0; r < n; ++r) feasible = feasible && g[r] >= 0;
    if (!feasible) continue;
    double sse = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      double p = 0;
      for (int r = 0; r < n; ++r) p += g[r] * x[i][cols[r]];
      sse += (p - y[i]) * (p - y[i]);
    }
    if (best_sse < 0 || sse < best_sse) {
      best_sse = sse;
      for (int b = 0; b < kAxes; ++b) out[b] = 0;
      for (int r = 0; r < n; ++r) out[cols[r]] = g[r];
    }
  }
}

}  // namespace

WalkFit fitWalkcal(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      std::string n = e->d_name;
      if (n.rfind("final3", 0) == 0 && n.size() > 4 && n.substr(n.size() - 4) == ".txt") files.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir + ": no walkcal final3*.txt files");
  std::vector<control::WalkCalSample> samples(4096);
  std::size_t count = 0;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    control::WalkCalError err;
    if (!control::parseWalkCal(text.data(), text.size(), f.c_str(), control::walkCalMeasuredAxes(f.c_str()),
                               samples.data(), samples.size(), &count, &err))
      throw std::runtime_error(err.text);
  }
  WalkFit fit;
  if (!fit.calibration.fit(samples.data(), count, &fit.report))
    throw std::runtime_error(dir + ": too few walkcal samples to fit");
  for (int a = 0; a < kAxes; ++a) fit.sigma[a] = fit.report.rms_calibrated[a];
  // Error gains: squared residuals of the rows that measured axis a against
  // the squared commands, non-negative.
  for (int a = 0; a < kAxes; ++a) {
    std::vector<std::array<double, kAxes>> x;
    std::vector<double> y;
    for (std::size_t i = 0; i < count; ++i) {
      const control::WalkCalSample& s = samples[i];
      if (!(s.measured_mask & control::axisBit(static_cast<control::WalkAxis>(a)))) continue;
      const control::WalkVelocity c{s.commanded[0], s.commanded[1], s.commanded[2]};
      const double r = s.measured[a] - commandOn(fit.calibration.predict(c), a);
      x.push_back({c.vx_mm_s * c.vx_mm_s, c.vy_mm_s * c.vy_mm_s, c.omega_rad_s * c.omega_rad_s});
      y.push_back(r * r);
    }
    const double n = static_cast<double>(y.size());
    const double p = control::WalkCalibration::kFeatures;
    if (n <= p + 1) throw std::runtime_error(dir + ": too few walkcal rows for the walk error of an axis");
    double var[kAxes];
    nnls3(x, y, var);
    for (int b = 0; b < kAxes; ++b) fit.k[a][b] = std::sqrt(var[b] * n / (n - p));
  }
  fit.samples = count;
  fit.source = dir;
  return fit;
}

WalkFit defaultWalkFit() {
  WalkFit fit;
  fit.sigma[0] = 10.9;   // mm/s
  fit.sigma[1] = 9.8;    // mm/s
  fit.sigma[2] = 0.074;  // rad/s
  for (int a = 0; a < kAxes; ++a)
    for (int b = 0; b < kAxes; ++b) fit.k[a][b] = ers7::kWalkGainError[a][b];
  fit.source = "built-in";
  return fit;
}

void walkErrorSigma(const WalkFit& fit, const control::WalkVelocity& commanded, double out[kAxes]) {
  for (int a = 0; a < kAxes; ++a) {
    double v = 0;
    for (int b = 0; b < kAxes; ++b) {
      const double e = fit.k[a][b] * commandOn(commanded, b);
      v += e * e;
    }
    out[a] = std::sqrt(v);
  }
}

WalkModel::WalkModel(const WalkFit& fit, double noise_scale, std::uint64_t seed, double tau_s)
    : fit_(fit), scale_(noise_scale), tau_s_(tau_s), rng_(seed * 0xD1B54A32D192ED03ull + 0x2545F4914F6CDD1Dull) {
  if (!(tau_s > 0)) throw std::invalid_argument("walk error correlation time must be positive");
  for (auto& row : z_)
    for (double& e : row) e = gauss();   // start in the stationary distribution
}

double WalkModel::gauss() {
  auto uni = [this] {
    rng_ ^= rng_ << 13; rng_ ^= rng_ >> 7; rng_ ^= rng_ << 17;
    return (static_cast<double>(rng_ >> 11) + 0.5) / 9007199254740992.0;
  };
  double u1 = uni(), u2 = uni();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

control::WalkVelocity WalkModel::achieved(const control::WalkVelocity& commanded, double dt_s) {
  // The gain errors evolve with time whether or not the robot walks.
  const double a = std::exp(-dt_s / tau_s_);
  const double b = std::sqrt(1.0 - a * a);
  for (auto& row : z_)
    for (double& e : row) e = a * e + b * gauss();
  if (control::isZero(commanded)) return commanded;   // standing still is exact
  const control::WalkVelocity mean = fit_.calibration.predict(commanded);
  double err[kAxes];
  for (int ax = 0; ax < kAxes; ++ax) {
    err[ax] = 0;
    for (int c = 0; c < kAxes; ++c) err[ax] += fit_.k[ax][c] * commandOn(commanded, c) * z_[ax][c];
    err[ax] *= scale_;
  }
  return {mean.vx_mm_s + err[0], mean.vy_mm_s + err[1], mean.omega_rad_s + err[2]};
}

}  // namespace hakobu::sim
