// Walk calibration: what the walk really does for a commanded velocity.
//
// Fitted to measured speeds (Tekkotsu's CMPack walk calibration files,
// ../shared/data/ers7/walkcal/final3*.txt: columns 1-3 measured forward
// mm/s, strafe mm/s, turn rad/s; 4-6 commanded).  Each file measured only
// some axes (its name says which: fs forward+strafe, fr forward+turn, ...);
// a 0 in an unmeasured column means "not measured", not "stood still".
//
// Model, per achieved axis a (forward, strafe, turn):
//   achieved_a = g_a0 max(vx,0) + g_a1 min(vx,0) + g_a2 vy + g_a3 omega
// No constant term: a zero command stands still.  Forward and backward
// get separate gains because the walk's reach differs (160 vs 156 mm/s).
// The fit is least squares in units normalised by the walk limits, with a
// small pull toward the identity so that an axis with few rows stays sane.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/walk_velocity.h"

namespace hakobu::control {

enum WalkAxis : std::uint8_t { kAxisForward = 0, kAxisStrafe = 1, kAxisTurn = 2, kNumWalkAxes = 3 };
constexpr std::uint8_t axisBit(WalkAxis a) { return static_cast<std::uint8_t>(1u << a); }

struct WalkCalSample {
  double measured[kNumWalkAxes];    // mm/s, mm/s, rad/s
  double commanded[kNumWalkAxes];   // mm/s, mm/s, rad/s
  std::uint8_t measured_mask;       // axisBit() of the axes that were measured
};

struct WalkCalError {
  char text[160] = {};              // "file:line: field N: what is wrong"
};

// Axes a walkcal file measured, from its name (".../final3fs.txt" -> forward
// and strafe, "...fsr.txt" -> all three, as hakobu walk measure --legged
// writes); 0 when the name says nothing known.
std::uint8_t walkCalMeasuredAxes(const char* file_name);

// Parses one walkcal file's text: 6 numbers per non-empty line.  Appends up
// to `capacity` samples to out[*count...]; false with err naming the file,
// line and field on bad input or when the capacity is exhausted.
bool parseWalkCal(const char* text, std::size_t length, const char* file_name,
                  std::uint8_t measured_mask, WalkCalSample* out, std::size_t capacity,
                  std::size_t* count, WalkCalError* err);

struct WalkCalFitReport {
  std::size_t rows[kNumWalkAxes] = {};         // samples used per axis
  double rms_uncalibrated[kNumWalkAxes] = {};  // measured - commanded (mm/s | rad/s)
  double rms_calibrated[kNumWalkAxes] = {};    // measured - predicted
  double max_calibrated[kNumWalkAxes] = {};    // largest |measured - predicted|
  double mean_abs_measured[kNumWalkAxes] = {}; // for relative figures
};

class WalkCalibration {
 public:
  static constexpr int kFeatures = 4;   // max(vx,0), min(vx,0), vy, omega
  WalkCalibration();                    // identity: achieved == commanded

  // Least-squares fit; false (and the identity kept) when an axis has
  // fewer than kFeatures samples.
  bool fit(const WalkCalSample* samples, std::size_t n, WalkCalFitReport* report);

  // What the walk achieves for a commanded velocity.
  WalkVelocity predict(const WalkVelocity& commanded) const;
  // The command that achieves `desired` (inverse of predict).
  WalkVelocity commandFor(const WalkVelocity& desired) const;

  double gain(int axis, int feature) const { return gain_[axis][feature]; }
  bool isIdentity() const;

 private:
  double gain_[kNumWalkAxes][kFeatures];
};

// Reads and fits a walkcal table in which every axis was measured (as
// `hakobu walk measure` writes, whatever the file is called): what the
// Locomotion object loads from the stick and the simulator's legged mode
// from the host.  At most kMaxTableRows rows in kMaxTableBytes.  False with
// err naming the file (and line and field) when it cannot be read, is bad
// or has too few rows to fit; *rows: the rows read.  Start-up only: static
// buffers, not reentrant.
constexpr std::size_t kMaxTableRows = 512;
constexpr std::size_t kMaxTableBytes = 65536;
bool loadWalkCalTable(const char* path, WalkCalibration* out, WalkCalFitReport* report, std::size_t* rows,
                      WalkCalError* err);

}  // namespace hakobu::control
