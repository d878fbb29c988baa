#include "vision/camera_model.h"

#include <algorithm>
#include <cmath>

namespace hakobu::vision {
namespace {

constexpr int kMaxNewtonIterations = 30;
constexpr double kUndistortTol = 1e-12;    // normalised units (~2e-10 px)
constexpr double kParallelTol = 1e-12;     // |sin| of the ray's angle to the plane
constexpr int kSegmentSamples = 16;        // search for a projectable part of a segment
constexpr int kSegmentBisections = 50;

bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

}  // namespace

const char* projectStatusName(ProjectStatus s) {
  switch (s) {
    case ProjectStatus::kOk: return "ok";
    case ProjectStatus::kBehindCamera: return "behind the camera";
    case ProjectStatus::kParallel: return "ray parallel to the plane";
    case ProjectStatus::kAboveHorizon: return "ray above the plane's horizon";
    case ProjectStatus::kCameraNotAbove: return "camera not above the plane";
    case ProjectStatus::kBeyondRange: return "beyond the range limit";
    case ProjectStatus::kBadInput: return "bad input";
  }
  return "?";
}

CameraModel::CameraModel() : CameraModel(ers7::kCamera, ers7::kImageWidth, ers7::kImageHeight) {}

CameraModel::CameraModel(const ers7::CameraIntrinsics& k, int width, int height)
    : k_(k), width_(width), height_(height) {}

CameraModel CameraModel::forLayer(int width, int height) const {
  const double sx = static_cast<double>(width) / width_, sy = static_cast<double>(height) / height_;
  ers7::CameraIntrinsics k = k_;
  k.fx *= sx;
  k.fy *= sy;
  k.cx = (k_.cx + ers7::kPixelCornerOffset) * sx - ers7::kPixelCornerOffset;
  k.cy = (k_.cy + ers7::kPixelCornerOffset) * sy - ers7::kPixelCornerOffset;
  return CameraModel(k, width, height);
}

Eigen::Vector2d CameraModel::principalPoint() const { return bouguetToImage({k_.cx, k_.cy}); }

bool CameraModel::inImage(const Eigen::Vector2d& uv) const {
  return uv.x() >= 0.0 && uv.x() < width_ && uv.y() >= 0.0 && uv.y() < height_;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double s = 1.0 + k_.k1 * r2 + k_.k2 * r2 * r2;
  return {x * s + 2.0 * k_.p1 * x * y + k_.p2 * (r2 + 2.0 * x * x),
          y * s + k_.p1 * (r2 + 2.0 * y * y) + 2.0 * k_.p2 * x * y};
}

Eigen::Matrix2d CameraModel::distortJacobian(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double s = 1.0 + k_.k1 * r2 + k_.k2 * r2 * r2;
  const double g = 2.0 * (k_.k1 + 2.0 * k_.k2 * r2);   // ds/dx = g x, ds/dy = g y
  Eigen::Matrix2d j;
  j << s + g * x * x + 2.0 * k_.p1 * y + 6.0 * k_.p2 * x, g * x * y + 2.0 * k_.p1 * x + 2.0 * k_.p2 * y,
       g * x * y + 2.0 * k_.p1 * x + 2.0 * k_.p2 * y, s + g * y * y + 6.0 * k_.p1 * y + 2.0 * k_.p2 * x;
  return j;
}

bool CameraModel::undistort(const Eigen::Vector2d& xd, Eigen::Vector2d* xn) const {
  if (!finite2(xd)) return false;
  Eigen::Vector2d x = xd;
  for (int i = 0; i < kMaxNewtonIterations; ++i) {
    const Eigen::Vector2d f = distort(x) - xd;
    if (f.cwiseAbs().maxCoeff() <= kUndistortTol) {
      *xn = x;
      return true;
    }
    const Eigen::Matrix2d j = distortJacobian(x);
    const double det = j.determinant();
    if (!(std::abs(det) > 1e-12)) return false;
    x -= j.inverse() * f;
    if (!finite2(x)) return false;
  }
  return false;
}

Eigen::Vector2d CameraModel::normalizedToImage(const Eigen::Vector2d& xn) const {
  const Eigen::Vector2d d = distort(xn);
  return bouguetToImage({k_.fx * d.x() + k_.cx, k_.fy * d.y() + k_.cy});
}

bool CameraModel::imageToNormalized(const Eigen::Vector2d& uv, Eigen::Vector2d* xn) const {
  if (!finite2(uv)) return false;
  const Eigen::Vector2d b = imageToBouguet(uv);
  return undistort({(b.x() - k_.cx) / k_.fx, (b.y() - k_.cy) / k_.fy}, xn);
}

bool CameraModel::imageToRay(const Eigen::Vector2d& uv, Eigen::Vector3d* ray_cam) const {
  Eigen::Vector2d xn;
  if (!imageToNormalized(uv, &xn)) return false;
  *ray_cam = Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
  return true;
}

ProjectStatus CameraModel::rayToImage(const Eigen::Vector3d& ray_cam, Eigen::Vector2d* uv) const {
  if (!ray_cam.allFinite()) return ProjectStatus::kBadInput;
  if (!(ray_cam.z() > 0.0)) return ProjectStatus::kBehindCamera;
  const Eigen::Vector2d xn(ray_cam.x() / ray_cam.z(), ray_cam.y() / ray_cam.z());
  if (!finite2(xn)) return ProjectStatus::kBadInput;
  const Eigen::Vector2d p = normalizedToImage(xn);
  if (!finite2(p)) return ProjectStatus::kBadInput;
  *uv = p;
  return ProjectStatus::kOk;
}

ProjectStatus CameraModel::pointToImage(const Eigen::Isometry3d& frame_from_camera,
                                        const Eigen::Vector3d& p, Eigen::Vector2d* uv) const {
  if (!p.allFinite() || !frame_from_camera.matrix().allFinite()) return ProjectStatus::kBadInput;
  return rayToImage(frame_from_camera.inverse() * p, uv);
}

ProjectStatus CameraModel::planeRay(const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector2d& uv,
                                    double plane_z_mm, double max_range_mm, Eigen::Vector2d* xn,
                                    Eigen::Vector3d* dir, double* lambda) const {
  if (!std::isfinite(plane_z_mm) || !frame_from_camera.matrix().allFinite()) return ProjectStatus::kBadInput;
  if (!imageToNormalized(uv, xn)) return ProjectStatus::kBadInput;
  const Eigen::Vector3d c = frame_from_camera.translation();
  if (!(c.z() > plane_z_mm)) return ProjectStatus::kCameraNotAbove;
  *dir = frame_from_camera.linear() * Eigen::Vector3d(xn->x(), xn->y(), 1.0);
  const double sin_elev = dir->z() / dir->norm();
  if (std::abs(sin_elev) <= kParallelTol) return ProjectStatus::kParallel;
  if (sin_elev > 0.0) return ProjectStatus::kAboveHorizon;
  *lambda = (plane_z_mm - c.z()) / dir->z();   // > 0: both negative
  if (!(*lambda * dir->norm() <= max_range_mm)) return ProjectStatus::kBeyondRange;
  return ProjectStatus::kOk;
}

PlanePoint CameraModel::projectToPlane(const Eigen::Isometry3d& frame_from_camera, const Eigen::Vector2d& uv,
                                       double plane_z_mm, double max_range_mm) const {
  PlanePoint out;
  Eigen::Vector2d xn;
  Eigen::Vector3d dir;
  double lambda = 0.0;
  out.status = planeRay(frame_from_camera, uv, plane_z_mm, max_range_mm, &xn, &dir, &lambda);
  if (out.status != ProjectStatus::kOk) return out;
  out.point = frame_from_camera.translation() + lambda * dir;
  out.point.z() = plane_z_mm;   // exactly on the plane
  out.range_mm = lambda * dir.norm();
  return out;
}

PlaneSegment CameraModel::projectSegmentToPlane(const Eigen::Isometry3d& frame_from_camera,
                                                const Eigen::Vector2d& uv_a, const Eigen::Vector2d& uv_b,
                                                double plane_z_mm, double max_range_mm) const {
  PlaneSegment out;
  auto at = [&](double t) {
    return projectToPlane(frame_from_camera, uv_a + t * (uv_b - uv_a), plane_z_mm, max_range_mm);
  };
  const PlanePoint pa = at(0.0), pb = at(1.0);
  if (pa.status == ProjectStatus::kOk && pb.status == ProjectStatus::kOk) {
    out.status = ProjectStatus::kOk;
    out.a = pa.point;
    out.b = pb.point;
    return out;
  }
  if (!finite2(uv_a) || !finite2(uv_b)) return out;   // kBadInput
  // Some part in between may still be projectable (a long floor line whose
  // ends lie beyond the range limit): look for it, then bisect both cuts.
  double t_ok = -1.0;
  PlanePoint p_ok;
  if (pa.status == ProjectStatus::kOk) { t_ok = 0.0; p_ok = pa; }
  else if (pb.status == ProjectStatus::kOk) { t_ok = 1.0; p_ok = pb; }
  for (int i = 1; i < kSegmentSamples && t_ok < 0.0; ++i) {
    const PlanePoint p = at(static_cast<double>(i) / kSegmentSamples);
    if (p.status == ProjectStatus::kOk) { t_ok = static_cast<double>(i) / kSegmentSamples; p_ok = p; }
  }
  if (t_ok < 0.0) {
    out.status = pa.status;
    return out;
  }
  auto cut = [&](double bad, PlanePoint* keep) {   // returns the kept parameter
    double good = t_ok;
    *keep = p_ok;
    for (int i = 0; i < kSegmentBisections; ++i) {
      const double mid = 0.5 * (good + bad);
      const PlanePoint p = at(mid);
      if (p.status == ProjectStatus::kOk) { good = mid; *keep = p; } else { bad = mid; }
    }
    return good;
  };
  out.status = ProjectStatus::kOk;
  PlanePoint keep;
  if (pa.status == ProjectStatus::kOk) {
    out.a = pa.point;
  } else {
    out.t_a = cut(0.0, &keep);
    out.a = keep.point;
    out.clipped_a = true;
  }
  if (pb.status == ProjectStatus::kOk) {
    out.b = pb.point;
  } else {
    out.t_b = cut(1.0, &keep);
    out.b = keep.point;
    out.clipped_b = true;
  }
  return out;
}

PlaneUncertainty CameraModel::planeUncertainty(const Eigen::Isometry3d& frame_from_camera,
                                               const Eigen::Vector2d& uv, double plane_z_mm,
                                               double max_range_mm) const {
  PlaneUncertainty out;
  Eigen::Vector2d xn;
  Eigen::Vector3d dir;
  double lambda = 0.0;
  out.status = planeRay(frame_from_camera, uv, plane_z_mm, max_range_mm, &xn, &dir, &lambda);
  if (out.status != ProjectStatus::kOk) return out;
  // uv -> xn: inverse of d(uv)/d(xn) = diag(fx, fy) * distortJacobian.
  Eigen::Matrix2d duv_dxn = distortJacobian(xn);
  duv_dxn.row(0) *= k_.fx;
  duv_dxn.row(1) *= k_.fy;
  const Eigen::Matrix2d dxn_duv = duv_dxn.inverse();
  // xn -> dir = R (x, y, 1) -> P = C + (h - Cz) dir / dir_z.
  const Eigen::Matrix<double, 3, 2> ddir_dxn = frame_from_camera.linear().leftCols<2>();
  const Eigen::Matrix3d dp_ddir =
      lambda * (Eigen::Matrix3d::Identity() - dir * Eigen::RowVector3d(0.0, 0.0, 1.0) / dir.z());
  const Eigen::Matrix<double, 3, 2> j = dp_ddir * ddir_dxn * dxn_duv;
  out.jacobian = j.topRows<2>();
  // Singular values of the 2x2 Jacobian from the eigenvalues of J J^T.
  const Eigen::Matrix2d m = out.jacobian * out.jacobian.transpose();
  const double half_tr = 0.5 * m.trace();
  const double disc = std::sqrt(std::max(0.0, half_tr * half_tr - m.determinant()));
  out.max_mm_per_px = std::sqrt(half_tr + disc);
  out.min_mm_per_px = std::sqrt(std::max(0.0, half_tr - disc));
  // Eigenvector of the largest eigenvalue.
  const double l = half_tr + disc;
  Eigen::Vector2d v(m(0, 1), l - m(0, 0));
  if (v.norm() < 1e-12 * (1.0 + l)) v = Eigen::Vector2d(l - m(1, 1), m(1, 0));
  if (v.norm() < 1e-12 * (1.0 + l)) v = Eigen::Vector2d::UnitX();   // isotropic
  out.worst_direction = v.normalized();
  return out;
}

}  // namespace hakobu::vision
