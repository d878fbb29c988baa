// What the robot's objects read from the Memory Stick when they start.
// `make ms` puts hakobu's configuration under fixed FAT 8.3 names in
// OPEN-R/MW/DATA (tools/make-ms.sh); each OPEN-R object's DoInit
// (hal/openr/*.cc) calls the set-up below on that directory:
//
//   COLOR.TM      the colour table (.tm threshold map)      Vision: required
//   COLOR.COL     its class list (.col)                     Vision, Cognition: required
//   TARGET.CFG    the target spec (vision/target_spec.h)    Cognition: absent -> defaultTargetSpec()
//   LANDMARK.CFG  floor landmarks (vision/landmarks.h)      Cognition: absent -> no localisation
//   WALKCAL.TXT   this robot's walk calibration: walkcal   Locomotion: absent -> the walk as commanded
//                 rows, every axis measured (control/walk_calibration.h;
//                 `hakobu walk measure` writes such tables)
//
// A file that is there but bad is an error naming the file, the line and
// the field; the object then starts without that part (Vision segments
// nothing, Cognition models nothing and counts its views "unprojected"),
// never with a guess in its place.  Every step, done or failed, is a line
// in the SetupLog, which the glue prints to the robot's console.
//
//   setup::SetupLog log;
//   setup::setUpVision(vision_object, setup::kStickDataDir, &log);
//   setup::setUpLocomotion(locomotion_object, setup::kStickDataDir, &log);
//   setup::CognitionParts parts;     // lives as long as the object
//   parts.setUp(cognition_object, setup::kStickDataDir, &log);
//
// Start-up only: no heap, no exceptions; fixed buffers.
#pragma once

#include <cstdarg>
#include <cstddef>

#include "firmware/cognition/CognitionObject.h"
#include "firmware/cognition/PilotAdapter.h"
#include "firmware/locomotion/LocomotionObject.h"
#include "firmware/vision/VisionObject.h"
#include "vision/color_table.h"
#include "vision/landmarks.h"
#include "vision/target_project.h"
#include "vision/target_spec.h"

namespace hakobu::setup {

constexpr const char* kStickDataDir = "/MS/OPEN-R/MW/DATA";
constexpr const char* kColourTableFile = "COLOR.TM";
constexpr const char* kColourClassesFile = "COLOR.COL";
constexpr const char* kTargetFile = "TARGET.CFG";
constexpr const char* kLandmarkFile = "LANDMARK.CFG";
constexpr const char* kWalkCalFile = "WALKCAL.TXT";

// The lines a set-up wrote, oldest first; a full log keeps its first lines.
class SetupLog {
 public:
  static constexpr std::size_t kMaxLines = 12;
  static constexpr std::size_t kLineLen = 240;
  void add(const char* fmt, ...) __attribute__((format(printf, 2, 3)));     // what was done
  void error(const char* fmt, ...) __attribute__((format(printf, 2, 3)));   // what failed
  std::size_t size() const { return n_; }
  const char* line(std::size_t i) const { return lines_[i]; }
  bool isError(std::size_t i) const { return error_[i]; }
  std::size_t errors() const { return errors_; }

 private:
  void addv(bool error, const char* fmt, std::va_list ap);
  char lines_[kMaxLines][kLineLen] = {};
  bool error_[kMaxLines] = {};
  std::size_t n_ = 0;
  std::size_t errors_ = 0;
};

// dir + "/" + name into out; false (and a log line) when it does not fit.
bool stickPath(const char* dir, const char* name, char* out, std::size_t cap, SetupLog* log);

// Loads COLOR.TM and COLOR.COL into the object's own table.  False when
// either is missing or bad (the object keeps no table).
bool setUpVision(vision::VisionObject& object, const char* dir, SetupLog* log);

// Fits WALKCAL.TXT and gives the object the calibration, compensated (the
// walk is commanded so that it achieves what was asked; odometry through
// it).  Absent: true, the walk as commanded.  Bad or too few rows to fit:
// false, the walk as commanded.
bool setUpLocomotion(locomotion::LocomotionObject& object, const char* dir, SetupLog* log);

// The parts the cognition object points at (it keeps pointers, so they
// live as long as the object does): the Pilot behind its seam, the ERS-7
// camera projector, the target spec and its colour roles, the landmarks.
struct CognitionParts {
  cognition::PilotAdapter pilot;
  vision::CameraProjector projector;
  vision::TargetSpec spec{};
  vision::RoleTable roles{};
  vision::LandmarkMap landmarks{};
  vision::ColorClass classes[vision::ColorTable::kMaxClasses] = {};
  int num_classes = 0;

  // Reads COLOR.COL, TARGET.CFG (or the default spec) and LANDMARK.CFG
  // from dir and hands the object what loaded.  The Pilot and the
  // projector are set whatever the files say.  False when a file failed.
  bool setUp(cognition::CognitionObject& object, const char* dir, SetupLog* log);
};

}  // namespace hakobu::setup
