#include "tools/sim/stack.h"

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "tools/sim/legged_drive.h"
#include "tools/sim/simulation.h"

namespace hakobu::sim {

std::string defaultTmPath() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/7general.tm"; }
std::string defaultColPath() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/default.col"; }

Stack::Stack(const StackOptions& o) : legged_walkcal_path_(o.legged_walkcal_path) {
  const std::string tm = o.tm_path.empty() ? defaultTmPath() : o.tm_path;
  const std::string col = o.col_path.empty() ? defaultColPath() : o.col_path;
  vision::LoadError le;
  if (!vision.loadColorTable(tm.c_str(), col.c_str(), le)) throw std::runtime_error(le.text);
  vision::SpecError se;
  if (!o.target_spec_path.empty()) {
    if (!vision::loadTargetSpec(o.target_spec_path.c_str(), &spec, &se)) throw std::runtime_error(se.text);
  } else if (o.target_spec_json.empty()) {
    spec = vision::defaultTargetSpec();   // what the robot assumes without a TARGET.CFG
  } else {
    const std::string& j = o.target_spec_json;
    if (!vision::parseTargetSpec(j.data(), j.size(), "<scenario target>", &spec, &se)) throw std::runtime_error(se.text);
  }
  // The colour roles: the spec's names against the table's class names.
  vision::ColorTable names_table;
  if (!names_table.load(tm.c_str(), col.c_str(), le)) throw std::runtime_error(le.text);
  std::vector<const char*> names(static_cast<std::size_t>(names_table.numClasses()));
  for (int i = 0; i < names_table.numClasses(); ++i) names[static_cast<std::size_t>(i)] = names_table.colorClass(i).name;
  if (!vision::bindRoles(spec, names.data(), names.size(), col.c_str(), &roles, &se)) throw std::runtime_error(se.text);
  cognition.setTarget(spec, roles);
  if (!o.floor_tapes.empty()) {
    // The map as a person would write it: LANDMARK.CFG text, parsed by the robot's reader.
    std::string cfg = "# floor landmarks of the simulated scene\n";
    char rec[160];
    // In the robot's start frame (the odometry's origin, where the Pilot's
    // requests are given): the map's world is the one the goals are in.
    const control::Pose2D start(o.robot_start.x_mm, o.robot_start.y_mm, o.robot_start.theta_rad);
    for (const FloorTape& t : o.floor_tapes) {
      const Eigen::Vector2d a = start.inverseTransform({t.x1_mm, t.y1_mm}), b = start.inverseTransform({t.x2_mm, t.y2_mm});
      std::snprintf(rec, sizeof rec, "line %s %.1f %.1f %.1f %.1f\n", t.colour.c_str(), a.x(), a.y(), b.x(), b.y());
      cfg += rec;
    }
    std::snprintf(rec, sizeof rec, "width %.1f\nstart 0 0 0\n", o.floor_tapes.front().width_mm);
    cfg += rec;
    if (!vision::parseLandmarkMap(cfg.data(), cfg.size(), "<scenario floor_tapes>", names.data(), names.size(),
                                  &landmarks, &se))
      throw std::runtime_error(se.text);
    cognition.setLandmarks(landmarks);
  }
  cognition.setProjector(&projector);
  cognition.setPilot(&pilot);
}

void Stack::addTo(Simulation& sim) {
  // In the closed loop each LineSet waits for the sensor frame covering its
  // exposure: the head angles are those at exposure while the head moves.
  vision.config().sensor_wait_us = vision::kSensorWaitUs;
  sim.add(vision);
  sim.add(cognition);
  sim.add(locomotion);
  if (!legged_walkcal_path_.empty()) locomotion.setCalibration(loadLeggedCalibration(legged_walkcal_path_), true);
  else if (sim.walkFit().samples > 0) locomotion.setCalibration(sim.walkFit().calibration, true);
  locomotion::LocomotionObject* loco = &locomotion;
  sim.setWalkSource([loco] { return loco->walk().executed(); });
}

}  // namespace hakobu::sim
