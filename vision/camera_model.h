// The ERS-7 camera: intrinsics with radial-tangential distortion, pixels to
// rays and back, and projection of image points and segments onto horizontal
// planes (the floor, a box's top face).
//
// Image coordinates (hakobu's, used by every function here unless a name
// says Bouguet): origin at the top-left CORNER of the top-left pixel, u to the
// right, v down, in pixels of the layer (208x160 for layer H); pixel (col,
// row) covers [col, col+1) x [row, row+1), its centre is (col+0.5, row+0.5).
// The calibration (hal/ers7/robot.h, Bouguet toolbox) puts the origin at the
// top-left pixel's CENTRE: image = bouguet + 0.5 (bouguetToImage).
//
// Camera frame (control/head_kinematics.h, docs/frames.md): origin at the
// optical centre, z the optical axis, x image right (+u), y image down (+v).
// A normalised point (x, y) is the ray (x, y, 1).
//
// Model (Bouguet / OpenCV radial-tangential, on normalised coordinates):
//   r2 = x^2 + y^2,  s = 1 + k1 r2 + k2 r2^2
//   xd = x s + 2 p1 x y + p2 (r2 + 2 x^2),  yd = y s + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx xd + cx + 0.5,  v = fy yd + cy + 0.5
//
// Robot-side geometry in double precision (the cognition object's camera
// model; the integer vision pipeline does not call it per pixel).  No heap,
// no exceptions; nothing returns NaN: failures come back as a status.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "hal/ers7/robot.h"

namespace hakobu::vision {

// Bouguet (origin at the top-left pixel's centre) <-> hakobu image
// coordinates (origin at its corner).
inline Eigen::Vector2d bouguetToImage(const Eigen::Vector2d& b) {
  return b + Eigen::Vector2d::Constant(ers7::kPixelCornerOffset);
}
inline Eigen::Vector2d imageToBouguet(const Eigen::Vector2d& uv) {
  return uv - Eigen::Vector2d::Constant(ers7::kPixelCornerOffset);
}
// The image coordinates of a pixel's centre.
inline Eigen::Vector2d pixelCentre(int col, int row) { return {col + 0.5, row + 0.5}; }

// Projections farther than this from the camera are refused (kBeyondRange):
// near the horizon a pixel spans metres of floor.
constexpr double kDefaultMaxRangeMm = 10000.0;

enum class ProjectStatus : std::uint8_t {
  kOk,
  kBehindCamera,     // ray/point not in front of the lens (camera z <= 0)
  kParallel,         // the viewing ray is parallel to the plane (on its horizon)
  kAboveHorizon,     // the ray points away from the plane: it never meets it
  kCameraNotAbove,   // the camera is at or below the plane: its upper face is not visible
  kBeyondRange,      // the ray meets the plane farther than the range limit
  kBadInput,         // a non-finite coordinate, or undistortion did not converge
};
const char* projectStatusName(ProjectStatus s);

// A point on a horizontal plane z = h of some frame whose z is up (the
// egocentric, world or object frame; the body frame when level).
struct PlanePoint {
  ProjectStatus status = ProjectStatus::kBadInput;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // on the plane (z = h), mm; zero unless kOk
  double range_mm = 0.0;                              // camera to point (mm)
};

// A segment projected onto a plane.  When one end's ray misses the plane (or
// meets it beyond the range limit) the segment is cut where it stops being
// projectable and that end is flagged: it is not a real end of the line.
struct PlaneSegment {
  ProjectStatus status = ProjectStatus::kBadInput;   // kOk if at least part was projected
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();   // mm
  bool clipped_a = false, clipped_b = false;
  double t_a = 0.0, t_b = 1.0;   // the kept part of the image segment: a + t (b - a)
};

// How a pixel error moves a projected point.
struct PlaneUncertainty {
  ProjectStatus status = ProjectStatus::kBadInput;
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();  // d(x, y on the plane)/d(u, v) (mm/px)
  double max_mm_per_px = 0.0;   // largest displacement for a 1-px error (largest singular value)
  double min_mm_per_px = 0.0;   // smallest (along the best-conditioned direction)
  Eigen::Vector2d worst_direction = Eigen::Vector2d::UnitX();   // plane direction of the largest
  // Covariance of the plane point (mm^2) for independent pixel errors of
  // sigma_px in u and v.
  Eigen::Matrix2d covariance(double sigma_px) const {
    return sigma_px * sigma_px * jacobian * jacobian.transpose();
  }
};

class CameraModel {
 public:
  // The ERS-7 calibration at layer H (208x160) from hal/ers7/robot.h.
  CameraModel();
  // Any intrinsics (Bouguet convention) for an image of width x height pixels.
  CameraModel(const ers7::CameraIntrinsics& k, int width, int height);
  // The same camera seen through a layer of another resolution (e.g. M =
  // 104x80): focal lengths and principal point scale with the image.
  CameraModel forLayer(int width, int height) const;

  const ers7::CameraIntrinsics& intrinsics() const { return k_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The principal point in image coordinates (cx + 0.5, cy + 0.5).
  Eigen::Vector2d principalPoint() const;
  // Inside the image: 0 <= u < width, 0 <= v < height.
  bool inImage(const Eigen::Vector2d& uv) const;

  // Normalised undistorted -> normalised distorted coordinates, and its
  // 2x2 Jacobian d(distorted)/d(undistorted).
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  Eigen::Matrix2d distortJacobian(const Eigen::Vector2d& xn) const;
  // The inverse by Newton iteration; false if it does not converge to 1e-12.
  bool undistort(const Eigen::Vector2d& xd, Eigen::Vector2d* xn) const;

  // Normalised undistorted coordinates <-> image coordinates (with distortion).
  Eigen::Vector2d normalizedToImage(const Eigen::Vector2d& xn) const;
  bool imageToNormalized(const Eigen::Vector2d& uv, Eigen::Vector2d* xn) const;

  // The unit viewing ray (camera frame) through image point uv; false on
  // non-finite input or no convergence.
  bool imageToRay(const Eigen::Vector2d& uv, Eigen::Vector3d* ray_cam) const;
  // The image point of a direction or point in the camera frame; kBehindCamera
  // if its z <= 0.  The point may fall outside the image (check inImage).
  ProjectStatus rayToImage(const Eigen::Vector3d& ray_cam, Eigen::Vector2d* uv) const;

  // The image point of a point given in a frame, with the camera's pose
  // frame_from_camera in that frame.
  ProjectStatus pointToImage(const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector3d& p,
                             Eigen::Vector2d* uv) const;

  // The point where the viewing ray through uv meets the plane z = plane_z_mm
  // of the frame that frame_from_camera is given in (z up).  Never behind the
  // camera; the plane must be below the camera.
  PlanePoint projectToPlane(const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector2d& uv,
                            double plane_z_mm, double max_range_mm = kDefaultMaxRangeMm) const;
  // Both ends of an image segment, cut where the segment crosses out of the
  // projectable part of the image (horizon or range limit).  The image
  // segment is taken as straight in image coordinates; only its ends are
  // projected.
  PlaneSegment projectSegmentToPlane(const Eigen::Isometry3d& frame_from_camera,
                                     const Eigen::Vector2d& uv_a, const Eigen::Vector2d& uv_b,
                                     double plane_z_mm,
                                     double max_range_mm = kDefaultMaxRangeMm) const;
  // How far a 1-px error at uv moves its projection on the plane (Jacobian of
  // projectToPlane): weight observations by it.
  PlaneUncertainty planeUncertainty(const Eigen::Isometry3d& frame_from_camera,
                                    const Eigen::Vector2d& uv, double plane_z_mm,
                                    double max_range_mm = kDefaultMaxRangeMm) const;

 private:
  // The ray direction (unnormalised, camera z = 1) in the frame, and status.
  ProjectStatus planeRay(const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector2d& uv,
                         double plane_z_mm, double max_range_mm, Eigen::Vector2d* xn,
                         Eigen::Vector3d* dir, double* lambda) const;

  ers7::CameraIntrinsics k_;
  int width_, height_;
};

}  // namespace hakobu::vision
