// The ground truth must agree with what the image shows, measured on pixels.
#include "render/ground_truth.h"

#include <cmath>

#include <gtest/gtest.h>

#include "render/ray_scene.h"
#include "tests/render/image_measure.h"

namespace ldy::render {
namespace {

using testing::fit_edge_circle;
using testing::measure_direction_deg;
using testing::render_still;
using testing::still_scene;

annotations::FrameRecord truth_of(const SceneDescription& scene) {
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  return compute_ground_truth(ray_scene, renderer, 0, "frame.png");
}

double wrapped_difference_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

// Width from the image alone: the darkening the sheet causes, summed over the
// frame, divided by the darkening per pixel of sheet, is the sheet's area.
TEST(GroundTruthVsImage, ProjectedWidthIsFocalOverAltitude) {
  for (double altitude : {5.0, 20.0, 50.0}) {
    SceneDescription with = still_scene(altitude, 0.0);
    // A white ground: its contrast with the sheet (mean reflectance 0.49) is large.
    with.ground.texture.uniform_albedo = Eigen::Vector3d(1.0, 1.0, 1.0);
    SceneDescription without = with;
    without.marker.enabled = false;
    const LinearImage a = render_still(with), b = render_still(without);
    const double ground = b.luma(10, 10);
    const double ground_albedo = with.ground.texture.uniform_albedo.x();
    const double darkening_per_px = ground * (1.0 - MarkerPattern(with.marker.inks).mean_albedo() / ground_albedo);
    double darkening = 0.0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) darkening += b.luma(x, y) - a.luma(x, y);
    const double measured_width = std::sqrt(darkening / darkening_per_px);
    const double expected = with.camera.focal_px() * 1.0 / altitude;
    EXPECT_NEAR(measured_width / expected, 1.0, 0.02) << "altitude " << altitude;
    const auto truth = truth_of(with);
    ASSERT_TRUE(truth.marker_width_px);
    EXPECT_NEAR(*truth.marker_width_px / expected, 1.0, 1e-9);
    EXPECT_NEAR(*truth.altitude_m, altitude, 1e-12);
  }
}

struct Pose {
  double marker_yaw, camera_yaw, offset_x, offset_y, altitude, pitch;
};

void PrintTo(const Pose& p, std::ostream* os) {
  *os << "marker yaw " << p.marker_yaw << ", camera yaw " << p.camera_yaw << ", offset (" << p.offset_x
      << ", " << p.offset_y << ") m, altitude " << p.altitude << " m, pitch " << p.pitch;
}

class CentreAndDirection : public ::testing::TestWithParam<Pose> {};

TEST_P(CentreAndDirection, MatchTheMarkerMeasuredInTheImage) {
  const Pose p = GetParam();
  SceneDescription scene = still_scene(p.altitude, p.marker_yaw, {p.offset_x, p.offset_y}, p.camera_yaw);
  scene.trajectory.gimbal_pitch_deg = p.pitch;
  const LinearImage image = render_still(scene);
  const auto truth = truth_of(scene);
  ASSERT_TRUE(truth.center_px && truth.direction_deg && truth.marker_width_px);
  const Eigen::Vector2d gt((*truth.center_px)[0], (*truth.center_px)[1]);
  const double width = *truth.marker_width_px;
  // Start the fit away from the truth so that it has to find the edge itself.
  const testing::Circle ring =
      fit_edge_circle(image, gt + Eigen::Vector2d(3.0, -2.0), 0.9 * MarkerGeometry::kRingOuterRadius * width);
  ASSERT_GT(ring.edge_points, 60);
  EXPECT_LT((ring.centre - gt).norm(), 0.5) << "ring centre " << ring.centre.transpose()
                                            << " truth " << gt.transpose();
  EXPECT_NEAR(ring.radius / (MarkerGeometry::kRingOuterRadius * width), 1.0, 0.02);
  const double direction = measure_direction_deg(image, ring.centre, 0.4 * width);
  EXPECT_LT(wrapped_difference_deg(direction, *truth.direction_deg), 1.5)
      << "measured " << direction << " truth " << *truth.direction_deg;
}

INSTANTIATE_TEST_SUITE_P(
    CloseRange, CentreAndDirection,
    ::testing::Values(Pose{0, 0, 0, 0, 5, 0}, Pose{30, 0, 0.8, -0.4, 4, 0},
                      Pose{117, 25, -1.1, 0.6, 5, 0}, Pose{200, -60, 0.3, 1.2, 6, 0},
                      Pose{301, 140, -0.5, -0.9, 3, 0}, Pose{75, 10, 0.4, 0.2, 5, 3}));

TEST(GroundTruth, DirectionFollowsTheMarkerAndCameraYaw) {
  // Straight down, camera yaw 0: image angle = marker yaw + 67.5 deg.
  for (double yaw : {0.0, 45.0, 190.0}) {
    const auto t = truth_of(still_scene(10.0, yaw));
    EXPECT_NEAR(*t.direction_deg, std::fmod(yaw + 67.5, 360.0), 1e-6);
  }
  // Turning the camera by +30 deg turns the image content by -30 deg.
  const auto t = truth_of(still_scene(10.0, 0.0, {0, 0}, 30.0));
  EXPECT_NEAR(*t.direction_deg, 37.5, 1e-6);
}

TEST(GroundTruth, BorderTruncationClipsTheBoxAndHalvesVisibility) {
  // Camera 5 m up; the image's right edge is 640 px / f * 5 m = 4.67 m away.
  // Put the marker centre exactly there: half the sheet is out of view.
  SceneDescription scene = still_scene(5.0);
  const double edge_m = (scene.camera.width - 0.5 - scene.camera.cx()) / scene.camera.focal_px() * 5.0;
  scene.trajectory.offset_start_m = scene.trajectory.offset_end_m = Eigen::Vector2d(-edge_m, 0.0);
  const auto t = truth_of(scene);
  ASSERT_TRUE(t.bbox_px && t.bbox_unclipped_px);
  EXPECT_NEAR(t.visible_fraction, 0.5, 0.04);
  EXPECT_NEAR((*t.bbox_px)[2], scene.camera.width - 0.5, 1e-9);
  EXPECT_GT((*t.bbox_unclipped_px)[2], scene.camera.width);
  // Entirely out of view: a negative, with no box.
  scene.trajectory.offset_start_m = scene.trajectory.offset_end_m = Eigen::Vector2d(-edge_m - 2.0, 0.0);
  const auto out = truth_of(scene);
  EXPECT_EQ(out.visible_fraction, 0.0);
  EXPECT_FALSE(out.bbox_px.has_value());
}

TEST(GroundTruth, BoxCoveringHalfTheSheetHidesHalf) {
  SceneDescription scene = still_scene(20.0);
  BoxObject lid;  // a slab 0.5 m up covering the sheet's x > 0 half
  lid.centre_m = Eigen::Vector2d(0.5, 0.0);
  lid.size_m = Eigen::Vector3d(1.0, 1.4, 0.5);
  scene.boxes.push_back(lid);
  const auto t = truth_of(scene);
  // From 20 m the slab's top edge hides a little more than half (parallax).
  EXPECT_NEAR(t.visible_fraction, 0.5, 0.05);
  ASSERT_TRUE(t.bbox_px);  // partly visible: still a positive
  scene.boxes[0].centre_m = Eigen::Vector2d(0.0, 0.0);
  scene.boxes[0].size_m = Eigen::Vector3d(2.0, 2.0, 0.5);
  EXPECT_EQ(truth_of(scene).visible_fraction, 0.0);
}

TEST(GroundTruth, BoxIsTheProjectedSheet) {
  const SceneDescription scene = still_scene(10.0, 30.0);
  const auto t = truth_of(scene);
  // A square rotated 30 deg has a bounding box (cos 30 + sin 30) W wide.
  const double w = scene.camera.focal_px() / 10.0 * (std::cos(M_PI / 6) + std::sin(M_PI / 6));
  EXPECT_NEAR((*t.bbox_px)[2] - (*t.bbox_px)[0], w, 0.01 * w);
  EXPECT_NEAR((*t.bbox_px)[3] - (*t.bbox_px)[1], w, 0.01 * w);
  EXPECT_NEAR(0.5 * ((*t.bbox_px)[0] + (*t.bbox_px)[2]), (*t.center_px)[0], 1e-6);
}

}  // namespace
}  // namespace ldy::render
