// The pushing model of the Pilot: how a box moves when the robot's chest
// walks into one of its faces.  Quasi-static pushing with Coulomb friction
// on the floor and an ellipsoidal limit surface (Lynch, Maekawa and Tanie
// 1992): the chest is a line contact, flat in the middle and rounded at its
// sides; when the line of action through the box's centre of friction
// crosses the flat the box is held against the chest and translates with it
// ("stable pushing", Lynch and Mason); otherwise it is pushed at the contact
// nearest the centre and turns.  The numbers are a prior: the Pilot scales them by what it observes
// (PushAdaptation) because the real pressure distribution is unknown.
#pragma once

#include "control/pilot_geometry.h"

namespace hakobu::control::pilot {

// Box motion per mm of pusher travel after contact, in the box's own
// (object-centric) frame at the start of the push.
struct PushResponse {
  double dx = 0.0, dy = 0.0;   // (mm per mm)
  double dtheta = 0.0;         // (rad per mm)
};

// A push: the chest meets the face whose inward normal is push_angle_object
// (one of 0, pi/2, pi, -pi/2: the face opposite to that direction), with the
// line of action offset_mm to the left of the box centre (looking along the
// push).
struct PushPrimitive {
  int face = 0;              // 0: push +x (on the back), 1: +y (on the right), 2: -x, 3: -y
  double offset_mm = 0.0;    // line of action left of the centre (mm)
};

double faceAngle(int face);                    // object-centric push heading (rad)
// The face (0..3) a push along object_angle meets: the face-normal direction nearest it.
int faceForAngle(double object_angle);
// Where a line along the face's push direction through object_point meets
// the face: left of its centre (mm, the PushPrimitive offset).
double faceOffset(int face, const Vec2& object_point);
double faceHalfLength(const Box& box, int face);   // half the face's length (mm)
double faceDepth(const Box& box, int face);        // centre to the face (mm)

// The start position of a push, object-centric: on the line of action, the
// chest standoff_mm from the face.
Vec2 pushStart(const Box& box, const PushPrimitive& p, const Footprint& fp, double standoff_mm);

PushResponse predictPush(const Box& box, const PushPrimitive& p, const Footprint& fp);

// Observed/predicted ratios for one kind of push, smoothed and bounded.
struct PushAdaptation {
  double translation = 1.0;   // scale on (dx, dy)
  double rotation = 1.0;      // scale on dtheta
  int samples = 0;
  // One observation: the box moved by `observed` (box frame, totals) for
  // `travel_mm` of pusher travel after contact, where `predicted` is per mm.
  void update(const PushResponse& predicted, const PushResponse& observed, double travel_mm);
  PushResponse apply(const PushResponse& r) const;
};

}  // namespace hakobu::control::pilot
