#include "render/camera.h"

#include <cmath>

namespace ldy::render {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

Eigen::Vector2d LensDistortion::distort(const Eigen::Vector2d& p) const {
  const BrownConradyAt<double> at = brown_conrady(k1, k2, p1, p2, p.x(), p.y());
  return Eigen::Vector2d(at.x, at.y);
}

Eigen::Vector2d LensDistortion::undistort(const Eigen::Vector2d& d) const {
  Eigen::Vector2d p = d;
  for (int i = 0; i < 20; ++i) {
    const double x = p.x(), y = p.y(), r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    const Eigen::Vector2d tangential(2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                                     p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
    p = (d - tangential) / radial;
  }
  return p;
}

Eigen::Matrix2d LensDistortion::jacobian(const Eigen::Vector2d& u) const {
  const BrownConradyAt<double> at = brown_conrady(k1, k2, p1, p2, u.x(), u.y());
  Eigen::Matrix2d j;
  j << at.a, at.b, at.b, at.d;
  return j;
}

double CameraIntrinsics::focal_px() const {
  double half_extent = 0.0;
  switch (fov_axis) {
    case FovAxis::kDiagonal:
      half_extent = 0.5 * std::hypot(double(width), double(height));
      break;
    case FovAxis::kHorizontal:
      half_extent = 0.5 * width;
      break;
    case FovAxis::kVertical:
      half_extent = 0.5 * height;
      break;
  }
  return half_extent / std::tan(0.5 * fov_deg * kDegToRad);
}

std::optional<FovAxis> parse_fov_axis(const std::string& name) {
  if (name == "diagonal") return FovAxis::kDiagonal;
  if (name == "horizontal") return FovAxis::kHorizontal;
  if (name == "vertical") return FovAxis::kVertical;
  return std::nullopt;
}

Eigen::Matrix3d nadir_world_from_cam(double yaw_deg, double pitch_deg, double roll_deg) {
  const double yaw = yaw_deg * kDegToRad;
  Eigen::Matrix3d nadir;
  // Columns: camera x (image right), y (image down), z (optical axis) in world.
  nadir.col(0) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  nadir.col(1) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0.0);
  nadir.col(2) = Eigen::Vector3d(0.0, 0.0, -1.0);
  // Positive pitch about camera x moves the optical axis toward -y (image top).
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(pitch_deg * kDegToRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // Positive roll about camera -y moves the optical axis toward +x (image right).
  const Eigen::Matrix3d roll =
      Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return nadir * pitch * roll;
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics, const CameraPose& pose)
    : intrinsics_(intrinsics), pose_(pose), focal_px_(intrinsics.focal_px()) {}

Eigen::Vector3d PinholeCamera::to_camera(const Eigen::Vector3d& point_world) const {
  return pose_.world_from_cam.transpose() * (point_world - pose_.position_world);
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& point_world) const {
  const Eigen::Vector3d p = to_camera(point_world);
  if (p.z() <= 1e-9) return std::nullopt;
  Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  if (intrinsics_.distortion.enabled()) n = intrinsics_.distortion.distort(n);
  return Eigen::Vector2d(focal_px_ * n.x() + intrinsics_.cx(), focal_px_ * n.y() + intrinsics_.cy());
}

Eigen::Vector3d PinholeCamera::ray_direction(double u, double v) const {
  Eigen::Vector2d n((u - intrinsics_.cx()) / focal_px_, (v - intrinsics_.cy()) / focal_px_);
  if (intrinsics_.distortion.enabled()) n = intrinsics_.distortion.undistort(n);
  return pose_.world_from_cam * Eigen::Vector3d(n.x(), n.y(), 1.0);
}

}  // namespace ldy::render
