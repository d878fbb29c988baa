#include "tools/sim/walk_model.h"

#include <algorithm>
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hakobu::sim {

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
  for (int a = 0; a < control::kNumWalkAxes; ++a) fit.sigma[a] = fit.report.rms_calibrated[a];
  fit.samples = count;
  fit.source = dir;
  return fit;
}

WalkFit defaultWalkFit() {
  WalkFit fit;
  fit.sigma[0] = 9.0;    // mm/s
  fit.sigma[1] = 7.0;    // mm/s
  fit.sigma[2] = 0.06;   // rad/s
  fit.source = "built-in";
  return fit;
}

WalkModel::WalkModel(const WalkFit& fit, double noise_scale, std::uint64_t seed, double tau_s)
    : fit_(fit), scale_(noise_scale), tau_s_(tau_s), rng_(seed * 0xD1B54A32D192ED03ull + 0x2545F4914F6CDD1Dull) {
  for (double& e : err_) e = gauss();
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
  if (control::isZero(commanded)) return commanded;   // standing still is exact
  control::WalkVelocity v = fit_.calibration.predict(commanded);
  // OU update keeping unit stationary variance.
  double a = std::exp(-dt_s / tau_s_);
  double b = std::sqrt(1.0 - a * a);
  for (double& e : err_) e = a * e + b * gauss();
  // The error grows with how hard the walk is driven (no error at rest).
  double load = std::min(1.0, std::abs(commanded.vx_mm_s) / 100.0 + std::abs(commanded.vy_mm_s) / 80.0 +
                                  std::abs(commanded.omega_rad_s) / 1.0);
  v.vx_mm_s += scale_ * load * fit_.sigma[0] * err_[0];
  v.vy_mm_s += scale_ * load * fit_.sigma[1] * err_[1];
  v.omega_rad_s += scale_ * load * fit_.sigma[2] * err_[2];
  return v;
}

}  // namespace hakobu::sim
