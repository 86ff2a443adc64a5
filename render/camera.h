// Pinhole camera with the DJI Phantom 4's defaults and a downward gimbal.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ldy::render {

enum class FovAxis { kDiagonal, kHorizontal, kVertical };

// Brown-Conrady lens distortion on normalised coordinates (x, y) = (X/Z, Y/Z):
//   r^2 = x^2 + y^2,  radial = 1 + k1 r^2 + k2 r^4,
//   x_d = x radial + 2 p1 x y + p2 (r^2 + 2 x^2),
//   y_d = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y   (OpenCV's convention).
// The model and its Jacobian d distorted / d undistorted, [a b; b d] (it is
// symmetric), at an undistorted (x, y), in any floating type: double for
// LensDistortion, float in the renderer's SIMD lanes.
template <class T>
struct BrownConradyAt {
  T x, y;     // the distorted point
  T a, b, d;  // the Jacobian
};

template <class T>
inline BrownConradyAt<T> brown_conrady(T k1, T k2, T p1, T p2, T x, T y) {
  const T r2 = x * x + y * y;
  const T radial = T(1) + k1 * r2 + k2 * r2 * r2;
  const T slope = T(2) * (k1 + T(2) * k2 * r2);  // d radial / d(x or y), over x or y
  return {x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x),
          y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y,
          radial + slope * x * x + T(2) * p1 * y + T(6) * p2 * x,
          slope * x * y + T(2) * p1 * x + T(2) * p2 * y,
          radial + slope * y * y + T(6) * p1 * y + T(2) * p2 * x};
}

struct LensDistortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
  bool enabled() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0; }
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  // Inverse by fixed-point iteration (converges for the mild distortion of
  // drone cameras, |k1| < 0.5); exact to ~1e-9 after 20 steps.
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;
  // d distorted / d undistorted at an undistorted point (analytic).
  Eigen::Matrix2d jacobian(const Eigen::Vector2d& undistorted) const;
};

struct CameraIntrinsics {
  int width = 1280;          // image width in pixels
  int height = 720;          // image height in pixels
  double fov_deg = 94.0;     // field of view measured on fov_axis
  FovAxis fov_axis = FovAxis::kDiagonal;
  LensDistortion distortion; // none by default

  // Focal length in pixels implied by the FOV. Diagonal 94 deg on 1280x720 gives 684.7.
  double focal_px() const;
  // Principal point at the image centre, OpenCV pixel-centre convention.
  double cx() const { return 0.5 * (width - 1); }
  double cy() const { return 0.5 * (height - 1); }
};

std::optional<FovAxis> parse_fov_axis(const std::string& name);

// Camera pose: world frame x east, y north, z up; camera frame as OpenCV
// (x right, y down, z along the optical axis).
struct CameraPose {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_from_cam = Eigen::Matrix3d::Identity();

  Eigen::Matrix3d cam_from_world_rotation() const { return world_from_cam.transpose(); }
  Eigen::Vector3d cam_from_world_translation() const {
    return -(world_from_cam.transpose() * position_world);
  }
};

// The gimbal looks straight down. yaw_deg turns the camera about the vertical
// (counter-clockwise seen from above; at 0 the image's up is world +y).
// pitch_deg tilts the optical axis toward the image top (forward), roll_deg
// toward the image right: the gimbal's residual error.
Eigen::Matrix3d nadir_world_from_cam(double yaw_deg, double pitch_deg, double roll_deg);

class PinholeCamera {
 public:
  PinholeCamera(const CameraIntrinsics& intrinsics, const CameraPose& pose);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraPose& pose() const { return pose_; }
  double focal_px() const { return focal_px_; }

  // Projects a world point to pixels, through the lens distortion; nullopt if
  // it is not in front of the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point_world) const;
  Eigen::Vector3d to_camera(const Eigen::Vector3d& point_world) const;

  // Unnormalised world-space ray direction through continuous pixel (u, v),
  // undoing the lens distortion: its camera-frame z component is 1, so a ray
  // parameter t is depth along the axis.
  Eigen::Vector3d ray_direction(double u, double v) const;

 private:
  CameraIntrinsics intrinsics_;
  CameraPose pose_;
  double focal_px_;
};

}  // namespace ldy::render
