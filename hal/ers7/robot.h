// The Sony AIBO ERS-7, described once.  Every number about the robot that
// hakobu uses lives here; nothing else in the code repeats them.
//
// Units: lengths in mm, angles in rad, times in us unless a name says
// otherwise.  Sources: Sony "Model Information for ERS-7", the OPEN-R SDK
// 1.1.5 documentation, Tekkotsu and rUNSWift robot descriptions
// (../shared/ERS7.md collects them).
//
// Sign conventions, in words:
//   - Joint zero is a forward-looking, fully extended standing posture.
//   - Positive neck tilt looks up; positive pan looks left; positive nod
//     looks up.
//   - Leg: positive rotator swings the leg forward/out, positive elevator
//     lifts it away from the body, positive knee bends it.  "Out" along x, as
//     the leg DH tables below give it: positive rotator moves a front paw
//     forward and a rear paw backward.
//   - At tilt = pan = nod = 0 the optical axis points along body +x, level;
//     image right is body -y, image down is body -z.
//   - Body frame: origin at the midpoint of the four shoulder/hip joints,
//     x forward, y left, z up.  Egocentric frame: that origin dropped onto
//     the floor along its normal, x along the heading, z up.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::ers7 {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg(double d) { return d * kPi / 180.0; }

// ---- Timing -----------------------------------------------------------------
constexpr std::uint32_t kMotionFramePeriodUs = 8000;     // one effector/sensor frame
constexpr std::uint32_t kFramesPerSensorMessage = 4;     // 32 ms per sensor message
constexpr std::uint32_t kMaxFramesPerEffectorMessage = 16;
constexpr std::uint32_t kCameraFramePeriodUs = 33367;    // 29.97 fps (33.4 ms)

// ---- Joints -----------------------------------------------------------------
// The order hakobu uses everywhere (sensor frames, effector commands, logs).
enum Joint : std::uint8_t {
  kHeadTilt, kHeadPan, kHeadNod,
  kLFRotator, kLFElevator, kLFKnee,
  kRFRotator, kRFElevator, kRFKnee,
  kLRRotator, kLRElevator, kLRKnee,
  kRRRotator, kRRElevator, kRRKnee,
  kNumJoints
};
constexpr std::size_t kNumHeadJoints = 3;
constexpr std::size_t kNumLegs = 4;
constexpr std::size_t kJointsPerLeg = 3;

enum Leg : std::uint8_t { kLeftFront, kRightFront, kLeftRear, kRightRear };

constexpr Joint legJoint(Leg leg, std::size_t j) {   // j: 0 rotator, 1 elevator, 2 knee
  return static_cast<Joint>(kLFRotator + leg * kJointsPerLeg + j);
}
constexpr bool isFront(Leg leg) { return leg == kLeftFront || leg == kRightFront; }
constexpr bool isLeft(Leg leg) { return leg == kLeftFront || leg == kLeftRear; }

struct JointInfo {
  const char* name;        // hakobu's name
  const char* primitive;   // OPEN-R primitive locator
  double min_rad;
  double max_rad;
  double max_speed_rad_s;
};

// Leg primitives: r2 left front, r3 left rear, r4 right front, r5 right rear.
constexpr JointInfo kJoints[kNumJoints] = {
    {"head_tilt", "PRM:/r1/c1-Joint2:11", deg(-75), deg(0), 3.19},
    {"head_pan", "PRM:/r1/c1/c2-Joint2:12", deg(-88), deg(88), 10.06},
    {"head_nod", "PRM:/r1/c1/c2/c3-Joint2:13", deg(-15), deg(45), 5.78},
    {"lf_rotator", "PRM:/r2/c1-Joint2:21", deg(-115), deg(130), 4.87},
    {"lf_elevator", "PRM:/r2/c1/c2-Joint2:22", deg(-10), deg(88), 5.28},
    {"lf_knee", "PRM:/r2/c1/c2/c3-Joint2:23", deg(-25), deg(122), 5.28},
    {"rf_rotator", "PRM:/r4/c1-Joint2:41", deg(-115), deg(130), 4.87},
    {"rf_elevator", "PRM:/r4/c1/c2-Joint2:42", deg(-10), deg(88), 5.28},
    {"rf_knee", "PRM:/r4/c1/c2/c3-Joint2:43", deg(-25), deg(122), 5.28},
    {"lr_rotator", "PRM:/r3/c1-Joint2:31", deg(-130), deg(115), 4.87},
    {"lr_elevator", "PRM:/r3/c1/c2-Joint2:32", deg(-10), deg(88), 5.28},
    {"lr_knee", "PRM:/r3/c1/c2/c3-Joint2:33", deg(-25), deg(122), 5.28},
    {"rr_rotator", "PRM:/r5/c1-Joint2:51", deg(-130), deg(115), 4.87},
    {"rr_elevator", "PRM:/r5/c1/c2-Joint2:52", deg(-10), deg(88), 5.28},
    {"rr_knee", "PRM:/r5/c1/c2/c3-Joint2:53", deg(-25), deg(122), 5.28},
};

constexpr JointInfo kMouth = {"mouth", "PRM:/r1/c1/c2/c3/c4-Joint2:14", deg(-55), deg(-3), 0.0};
constexpr const char* kCameraPrimitive = "PRM:/r1/c1/c2/c3/i1-FbkImageSensor:F1";

// ---- Denavit-Hartenberg geometry -------------------------------------------
// Standard DH: a link transform is Rz(theta) Tz(d) Tx(a) Rx(alpha); for a
// joint link the joint angle adds to theta.
struct DHLink {
  double theta;   // rad
  double d;       // mm
  double a;       // mm
  double alpha;   // rad
};

// Camera chain from the body frame: fixed, tilt, pan, nod, fixed (camera).
// The last frame is the camera, with its z axis the optical axis.
constexpr DHLink kHeadChainFixed = {0.0, 19.5, 67.5, kPi / 2};
constexpr DHLink kHeadChainJoints[kNumHeadJoints] = {
    {0.0, 0.0, 0.0, -kPi / 2},       // neck tilt
    {0.0, 80.0, 0.0, kPi / 2},       // neck pan
    {-kPi / 2, 0.0, 14.6, -kPi / 2}, // head nod
};
constexpr DHLink kCameraLink = {-kPi / 2, 81.06, 0.0, 0.0};

// Leg chains from the body frame: fixed, rotator, elevator, knee; the end of
// each chain is the point where the paw touches the floor.
struct LegChain {
  DHLink fixed;
  DHLink joints[kJointsPerLeg];
};
constexpr LegChain kLegChains[kNumLegs] = {
    // left front
    {{0.0, 0.0, 65.0, kPi / 2},
     {{-kPi / 2, -62.5, 0.0, -kPi / 2}, {0.0, 9.0, 69.5, kPi / 2}, {-0.07122, -4.7, 70.1646, 0.0}}},
    // right front
    {{0.0, 0.0, 65.0, kPi / 2},
     {{-kPi / 2, 62.5, 0.0, kPi / 2}, {0.0, -9.0, 69.5, -kPi / 2}, {-0.07122, 4.7, 70.1646, 0.0}}},
    // left rear
    {{0.0, 0.0, -65.0, -kPi / 2},
     {{kPi / 2, 62.5, 0.0, kPi / 2}, {0.0, -9.0, 69.5, -kPi / 2}, {-0.26686, 4.7, 70.1646, kPi}}},
    // right rear
    {{0.0, 0.0, -65.0, -kPi / 2},
     {{kPi / 2, -62.5, 0.0, -kPi / 2}, {0.0, 9.0, 69.5, kPi / 2}, {-0.26686, -4.7, 70.1646, kPi}}},
};

constexpr double kShoulderX = 65.0;    // shoulders/hips at x = +-65
constexpr double kShoulderY = 62.5;    // and y = +-62.5 from the body origin
constexpr double kUpperLeg = 69.5;
constexpr double kUpperLegOffset = 9.0;
constexpr double kLowerLeg = 70.16;
constexpr double kLowerLegOffset = 4.7;
constexpr double kKneeToBallFront = 65.43;
constexpr double kKneeToBallRear = 67.65;

// Body outline (for collision shapes and approach clearance).
constexpr double kBodyLength = 130.0;   // between the legs, x
constexpr double kBodyWidth = 134.4;    // between the legs, y
constexpr double kMassKg = 1.6;
// Torque (N m) at which a joint servo stalls or its clutch slips: an
// estimate (no published figure), taken for the head joints as for the legs.
constexpr double kServoStallTorqueNm = 1.5;
// Plan-view footprint, standing with the head up (Sony: 180 mm wide, 319 mm
// long with the head): approach clearance and the pushing face (the chest).
constexpr double kFootprintFront = 120.0;      // chest and front paws ahead of the body origin
constexpr double kFootprintRear = 125.0;       // rear behind the body origin
constexpr double kFootprintHalfWidth = 90.0;
constexpr double kChestHalfWidth = 80.0;       // what meets a pushed box: chest and front legs
// The flat of the chest between its rounded sides: a box is held square
// against the chest (pushed without turning) only while the line of action
// through its centre crosses this part.  Fitted to 337 MuJoCo push strokes
// (pushto and push suites, seed 3): the observed turn per mm against the
// pushing model's, rms 9.8 deg/100 mm with the whole 80 mm, 5.7 with 40.
constexpr double kChestFlatHalfWidth = 40.0;

// ---- Camera -----------------------------------------------------------------
// Layer H of OFbkImageVectorData (odataFBK_YCrCb_HPF).  A row is six bands
// of kImageWidth bytes: Y_LL, Cr, Cb, Y_LH, Y_HL, Y_HH; chroma offset 128;
// the last row carries a frame counter.  Cr is V, Cb is U.
constexpr int kImageWidth = 208;
constexpr int kImageHeight = 160;
constexpr int kNumBands = 6;
constexpr int kBandY = 0, kBandCr = 1, kBandCb = 2, kBandYLH = 3, kBandYHL = 4, kBandYHH = 5;
constexpr int kRowStride = kImageWidth * kNumBands;            // 1,248 bytes
constexpr int kFrameBytes = kRowStride * kImageHeight;          // 199,680 bytes
constexpr int kSensorWidth = 416, kSensorHeight = 320;          // picture elements
constexpr double kFocalLengthMm = 3.27;
constexpr double kHorizontalFov = deg(56.9);
constexpr double kVerticalFov = deg(45.2);

// Intrinsic calibration at 208x160 (Tekkotsu, Bouguet toolbox).  Bouguet's
// origin is the centre of the top-left pixel; add kPixelCornerOffset to get
// a coordinate measured from the top-left pixel's corner (hakobu's image
// convention: origin at that corner, x right, y down).
struct CameraIntrinsics {
  double fx, fy, cx, cy;   // px
  double k1, k2, p1, p2;   // radial-tangential on normalised coordinates
};
constexpr CameraIntrinsics kCamera = {198.807, 200.333, 102.689, 85.040,
                                      -0.147, 0.385, -0.00348, 0.000129};
constexpr double kPixelCornerOffset = 0.5;

// Camera settings (OPEN-R): white balance 2856/5000/6500 K, shutter
// 1/50, 1/100, 1/200 s, gain -6/0/+6 dB.
constexpr int kWhiteBalanceK[3] = {2856, 5000, 6500};
constexpr int kDefaultWhiteBalanceK = 5000;
constexpr double kDefaultShutterS = 1.0 / 100.0;

// ---- Walking ----------------------------------------------------------------
constexpr double kMaxForwardMmS = 180.0;
constexpr double kMaxSidewaysMmS = 140.0;
constexpr double kMaxTurnRadS = 1.8;
// The walk's gain errors (1 sigma), fitted to the walkcal runs of a real
// ERS-7 (tools/sim/walk_model.h says how): the error on an achieved axis
// (rows: forward mm/s, sideways mm/s, turn rad/s) per unit of command on an
// axis (columns: vx mm/s, vy mm/s, omega rad/s).  They persist over a walk
// (the runs' residuals are systematic), so odometry's error grows with the
// distance, not its square root: sideways walking turns the body 0.5 mrad
// per mm (3 deg over 100 mm), turns are 8 % off.
constexpr double kWalkGainError[3][3] = {{0.06, 0.11, 0.0}, {0.06, 0.09, 0.0}, {0.00017, 0.00053, 0.08}};

// ---- Sensors ----------------------------------------------------------------
constexpr double kIrNearMinMm = 50.0, kIrNearMaxMm = 500.0;
constexpr double kIrFarMinMm = 200.0, kIrFarMaxMm = 1500.0;
constexpr double kIrChestMinMm = 100.0, kIrChestMaxMm = 900.0;

}  // namespace hakobu::ers7
