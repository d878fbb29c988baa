#include "firmware/setup/stick_setup.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hakobu::setup {
namespace {

bool present(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  std::fclose(f);
  return true;
}

}  // namespace

void SetupLog::addv(bool error, const char* fmt, std::va_list ap) {
  if (error) ++errors_;
  if (n_ >= kMaxLines) return;
  std::vsnprintf(lines_[n_], kLineLen, fmt, ap);
  error_[n_] = error;
  ++n_;
}

void SetupLog::add(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  addv(false, fmt, ap);
  va_end(ap);
}

void SetupLog::error(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  addv(true, fmt, ap);
  va_end(ap);
}

bool stickPath(const char* dir, const char* name, char* out, std::size_t cap, SetupLog* log) {
  const int n = std::snprintf(out, cap, "%s/%s", dir, name);
  if (n < 0 || static_cast<std::size_t>(n) >= cap) {
    log->error("setup: %s/%s: path longer than %zu characters", dir, name, cap - 1);
    return false;
  }
  return true;
}

bool setUpVision(vision::VisionObject& object, const char* dir, SetupLog* log) {
  char tm[160], col[160];
  if (!stickPath(dir, kColourTableFile, tm, sizeof tm, log) || !stickPath(dir, kColourClassesFile, col, sizeof col, log))
    return false;
  vision::LoadError err;
  if (!object.loadColorTable(tm, col, err)) {
    log->error("Vision: %s; %s", err.text,
               object.colorTable() ? "the table it had is kept" : "no colour table, nothing is segmented");
    return false;
  }
  log->add("Vision: colour table %s, %s", tm, col);
  return true;
}

bool setUpLocomotion(locomotion::LocomotionObject& object, const char* dir, SetupLog* log) {
  char path[160];
  if (!stickPath(dir, kWalkCalFile, path, sizeof path, log)) return false;
  if (!present(path)) {
    log->add("Locomotion: no %s: the walk as commanded (no calibration)", path);
    return true;
  }
  control::WalkCalibration cal;
  control::WalkCalFitReport rep;
  std::size_t n = 0;
  control::WalkCalError err;
  if (!control::loadWalkCalTable(path, &cal, &rep, &n, &err)) {
    log->error("Locomotion: %s; the walk as commanded", err.text);
    return false;
  }
  object.setCalibration(cal, true);
  log->add("Locomotion: walk calibration from %s (%zu rows; forward residual %.1f mm/s, turn %.3f rad/s)", path, n,
           rep.rms_calibrated[control::kAxisForward], rep.rms_calibrated[control::kAxisTurn]);
  return true;
}

bool CognitionParts::setUp(cognition::CognitionObject& object, const char* dir, SetupLog* log) {
  object.setPilot(&pilot);
  object.setProjector(&projector);
  bool ok = true;
  char col[160], target[160], marks[160];
  if (!stickPath(dir, kColourClassesFile, col, sizeof col, log) || !stickPath(dir, kTargetFile, target, sizeof target, log) ||
      !stickPath(dir, kLandmarkFile, marks, sizeof marks, log))
    return false;
  // The colour roles need the class names.
  vision::LoadError le;
  if (!vision::loadColClasses(col, classes, vision::ColorTable::kMaxClasses, &num_classes, le)) {
    log->error("Cognition: %s; no target, the box is not modelled", le.text);
    return false;
  }
  const char* names[vision::ColorTable::kMaxClasses];
  for (int i = 0; i < num_classes; ++i) names[i] = classes[i].name;
  const std::size_t num_names = static_cast<std::size_t>(num_classes);
  vision::SpecError se;
  if (present(target)) {
    if (!vision::loadTargetSpec(target, &spec, &se)) {
      log->error("Cognition: %s; no target, the box is not modelled", se.text);
      ok = false;
    }
  } else {
    spec = vision::defaultTargetSpec();
    log->add("Cognition: no %s: the default target (%.0f mm high, front %s, back %s, side %s)", target,
             static_cast<double>(spec.height_mm), spec.front, spec.back, spec.side);
  }
  if (ok) {
    if (vision::bindRoles(spec, names, num_names, col, &roles, &se)) {
      object.setTarget(spec, roles);
      log->add("Cognition: target %.0f mm high, front %s, back %s, side %s", static_cast<double>(spec.height_mm),
               spec.front, spec.back, spec.side);
    } else {
      log->error("Cognition: %s; no target, the box is not modelled", se.text);
      ok = false;
    }
  }
  if (present(marks)) {
    if (vision::loadLandmarkMap(marks, names, num_names, &landmarks, &se)) {
      object.setLandmarks(landmarks);
      log->add("Cognition: %zu floor landmarks from %s", landmarks.count, marks);
    } else {
      log->error("Cognition: %s; no floor landmarks", se.text);
      ok = false;
    }
  } else {
    log->add("Cognition: no %s: no floor landmarks", marks);
  }
  return ok;
}

}  // namespace hakobu::setup
