#include "tools/sim/robot_geometry.h"

#include <algorithm>
#include <cmath>

#include "control/leg_kinematics.h"

namespace hakobu::sim {

const vision::CameraModel& cameraModel() {
  static const vision::CameraModel model;   // the calibration at 208x160
  return model;
}

// A stance the head camera can see from: legs bent a little, body level-ish.
const double kDefaultStanceRad[12] = {
    0.0, ers7::deg(8), ers7::deg(30),    // left front
    0.0, ers7::deg(8), ers7::deg(30),    // right front
    ers7::deg(-20), ers7::deg(8), ers7::deg(45),   // left rear
    ers7::deg(-20), ers7::deg(8), ers7::deg(45),   // right rear
};

Stance stanceFor(const double legs_rad[12]) {
  // Paw positions in the body frame; pick the lowest front and rear paws.
  double front_z = 1e9, front_x = 0, rear_z = 1e9, rear_x = 0;
  for (int l = 0; l < 4; ++l) {
    auto leg = static_cast<ers7::Leg>(l);
    const double* q = legs_rad + 3 * l;
    Eigen::Vector3d p = control::pawInBody(leg, control::LegAngles{q[0], q[1], q[2]});
    if (ers7::isFront(leg)) {
      if (p.z() < front_z) { front_z = p.z(); front_x = p.x(); }
    } else if (p.z() < rear_z) {
      rear_z = p.z();
      rear_x = p.x();
    }
  }
  // Rotate the body by pitch so both contacts reach the same height.
  // Nose up positive: a point at body x rises by x*sin(pitch).
  double dx = front_x - rear_x;
  double pitch = std::atan2(rear_z - front_z, dx);   // front paw lower -> nose up
  // Height of the body origin: minus the contact height after rotation.
  double c = std::cos(pitch), s = std::sin(pitch);
  double zf = front_x * s + front_z * c;
  double zr = rear_x * s + rear_z * c;
  return {-std::min(zf, zr), pitch};
}

}  // namespace hakobu::sim
