// Profile Checker v1 and v2 on rendered markers of known centre and direction.
#include "tracker/profile_checker.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "render/ground_truth.h"
#include "render/image_io.h"
#include "render/ray_scene.h"
#include "tests/render/image_measure.h"
#include "evaluation/metrics.h"

namespace ldy::tracker {
namespace {

using evaluation::wrapped_angle_difference_deg;

struct Rendered {
  cv::Mat gray;
  annotations::FrameRecord truth;
};

// A still frame: the marker at `yaw` seen from `altitude` with the camera
// offset a little, so the marker is not at the image centre.
Rendered render_marker(double altitude, double yaw) {
  render::SceneDescription scene = ldy::testing::still_scene(altitude, yaw, {0.3, -0.2}, 10.0);
  scene.ground.texture.uniform_albedo = Eigen::Vector3d(0.25, 0.25, 0.25);
  const render::LinearImage image = ldy::testing::render_still(scene);
  const std::vector<uint8_t> rgb = render::to_srgb8(image);
  cv::Mat colour(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  Rendered r;
  cv::cvtColor(colour, r.gray, cv::COLOR_RGB2GRAY);
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  r.truth = render::compute_ground_truth(ray_scene, renderer, 0, "frame.png");
  return r;
}

// A detector's box is never exact: shift and grow the true box a little.
std::array<double, 4> rough_box(const annotations::FrameRecord& truth, double shift) {
  const auto& b = *truth.bbox_px;
  const double w = b[2] - b[0];
  return {b[0] + shift * w - 0.03 * w, b[1] - shift * w - 0.03 * w, b[2] + shift * w + 0.03 * w,
          b[3] - shift * w + 0.03 * w};
}

class ProfileCheckerAngles : public ::testing::TestWithParam<double> {};

TEST_P(ProfileCheckerAngles, V2FindsCentreAndDirection) {
  // 4 m: the sheet is about 171 px wide, a "large" box (>= 150 px).
  const Rendered r = render_marker(4.0, GetParam());
  ASSERT_TRUE(r.truth.center_px && r.truth.direction_deg);
  const ProfileResult result = profile_checker_v2(r.gray, rough_box(r.truth, 0.04));
  ASSERT_TRUE(result.found);
  const double centre_error = std::hypot(result.center_px[0] - (*r.truth.center_px)[0],
                                         result.center_px[1] - (*r.truth.center_px)[1]);
  // Measured: 0.02 - 0.20 px over these nine yaws (a 171 px sheet).
  EXPECT_LT(centre_error, 0.5);
  ASSERT_TRUE(result.direction_deg);
  EXPECT_LT(wrapped_angle_difference_deg(*result.direction_deg, *r.truth.direction_deg), 3.0)
      << "measured " << *result.direction_deg << " truth " << *r.truth.direction_deg;
  EXPECT_NEAR(result.marker_width_px, *r.truth.marker_width_px, 0.05 * *r.truth.marker_width_px);
}

TEST_P(ProfileCheckerAngles, V1FindsFourteenSubProfilesAndTheDirection) {
  const Rendered r = render_marker(4.0, GetParam());
  const ProfileResult result = profile_checker_v1(r.gray, rough_box(r.truth, 0.03));
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.sub_profiles, 14);
  const double centre_error = std::hypot(result.center_px[0] - (*r.truth.center_px)[0],
                                         result.center_px[1] - (*r.truth.center_px)[1]);
  EXPECT_LT(centre_error, 4.0);
  ASSERT_TRUE(result.direction_deg);
  EXPECT_LT(wrapped_angle_difference_deg(*result.direction_deg, *r.truth.direction_deg), 4.0)
      << "measured " << *result.direction_deg << " truth " << *r.truth.direction_deg;
}

INSTANTIATE_TEST_SUITE_P(MarkerYaws, ProfileCheckerAngles,
                         ::testing::Values(0.0, 37.0, 80.0, 125.0, 170.0, 212.0, 260.0, 301.0, 345.0));

TEST(ProfileChecker, PlainGroundHasNoMarker) {
  // Gaussian noise of three strengths, each from its own seed; neither
  // version may report a marker (a centre, with or without a direction).
  for (const double sigma : {3.0, 6.0, 12.0})
    for (const uint64_t seed : {1u, 2u, 3u}) {
      cv::Mat gray(400, 400, CV_8U);
      cv::RNG rng(seed);
      rng.fill(gray, cv::RNG::NORMAL, 90, sigma);
      const ProfileResult v2 = profile_checker_v2(gray, {100, 100, 300, 300});
      EXPECT_FALSE(v2.found) << "sigma " << sigma << " seed " << seed << ": centre " << v2.center_px[0] << ", "
                             << v2.center_px[1];
      EXPECT_FALSE(v2.direction_deg) << "sigma " << sigma << " seed " << seed;
      EXPECT_FALSE(profile_checker_v1(gray, {100, 100, 300, 300}).found) << "sigma " << sigma << " seed " << seed;
    }
}

TEST(ProfileChecker, CircularProfileFindsTheDarkArc) {
  // A bright disc with a dark 45-degree sector centred at 100 degrees (image convention).
  cv::Mat gray(201, 201, CV_8U, cv::Scalar(230));
  std::vector<cv::Point> sector = {{100, 100}};
  for (double a = 77.5; a <= 122.5; a += 0.5)
    sector.emplace_back(static_cast<int>(std::lround(100 + 95 * std::cos(a * M_PI / 180))),
                        static_cast<int>(std::lround(100 - 95 * std::sin(a * M_PI / 180))));
  cv::fillPoly(gray, std::vector<std::vector<cv::Point>>{sector}, cv::Scalar(20));
  const ProfileArc arc = circular_profile(gray, 100, 100, 60, true);
  EXPECT_NEAR(arc.mid_deg, 100.0, 1.0);
  EXPECT_NEAR(arc.length_deg, 45.0, 2.0);
  EXPECT_EQ(arc.runs, 2);
}

}  // namespace
}  // namespace ldy::tracker
