#include "render/camera.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ldy::render {
namespace {

TEST(Camera, PhantomFourFocalLength) {
  CameraIntrinsics k;  // 1280x720, 94 deg diagonal
  EXPECT_NEAR(k.focal_px(), 734.3 / std::tan(47.0 * M_PI / 180.0), 0.05);
  EXPECT_NEAR(k.focal_px(), 684.7, 0.1);
  k.fov_axis = FovAxis::kHorizontal;
  EXPECT_NEAR(k.focal_px(), 640.0 / std::tan(47.0 * M_PI / 180.0), 1e-9);
  k.fov_axis = FovAxis::kVertical;
  EXPECT_NEAR(k.focal_px(), 360.0 / std::tan(47.0 * M_PI / 180.0), 1e-9);
}

TEST(Camera, NadirViewOrientation) {
  CameraPose pose;
  pose.position_world = {0, 0, 10};
  pose.world_from_cam = nadir_world_from_cam(0, 0, 0);
  const PinholeCamera cam(CameraIntrinsics{}, pose);
  const auto centre = cam.project({0, 0, 0});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 639.5, 1e-9);
  EXPECT_NEAR(centre->y(), 359.5, 1e-9);
  // World +y (north) is image up, +x (east) is image right at yaw 0.
  EXPECT_LT(cam.project({0, 1, 0})->y(), 359.5);
  EXPECT_GT(cam.project({1, 0, 0})->x(), 639.5);
  // A metre at 10 m spans f/10 pixels.
  EXPECT_NEAR(cam.project({1, 0, 0})->x() - 639.5, cam.focal_px() / 10.0, 1e-9);
  // Yaw 90: the camera's right now points to world +y.
  pose.world_from_cam = nadir_world_from_cam(90, 0, 0);
  const PinholeCamera turned(CameraIntrinsics{}, pose);
  EXPECT_NEAR(turned.project({0, 1, 0})->x() - 639.5, turned.focal_px() / 10.0, 1e-9);
  EXPECT_FALSE(turned.project({0, 0, 20}).has_value());  // behind the camera
}

TEST(Camera, TiltMovesTheViewForward) {
  CameraPose pose;
  pose.position_world = {0, 0, 10};
  pose.world_from_cam = nadir_world_from_cam(0, 5, 0);
  const PinholeCamera cam(CameraIntrinsics{}, pose);
  // Pitching toward the image top brings the point below the drone down the image.
  EXPECT_GT(cam.project({0, 0, 0})->y(), 359.5 + 0.9 * cam.focal_px() * std::tan(5 * M_PI / 180));
  pose.world_from_cam = nadir_world_from_cam(0, 0, 5);
  const PinholeCamera rolled(CameraIntrinsics{}, pose);
  EXPECT_LT(rolled.project({0, 0, 0})->x(), 639.5);
}

TEST(Camera, RayThroughPixelProjectsBack) {
  CameraPose pose;
  pose.position_world = {3, -2, 25};
  pose.world_from_cam = nadir_world_from_cam(33, 2, -1.5);
  const PinholeCamera cam(CameraIntrinsics{}, pose);
  for (double u : {0.0, 100.25, 1279.0})
    for (double v : {0.0, 359.5, 719.0}) {
      const Eigen::Vector3d p = pose.position_world + 7.0 * cam.ray_direction(u, v);
      const auto back = cam.project(p);
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x(), u, 1e-9);
      EXPECT_NEAR(back->y(), v, 1e-9);
      EXPECT_NEAR(cam.to_camera(p).z(), 7.0, 1e-9);  // ray parameter is depth
    }
}

}  // namespace
}  // namespace ldy::render
