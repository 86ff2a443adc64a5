// The pattern fit (tracker/marker_fit.h) on rendered markers 20 to 200 px
// wide, at eight yaws each, with camera tilt, motion blur and textured
// ground, from a detector-like box (shifted and grown).
#include "tracker/marker_fit.h"

#include <cmath>
#include <cstdio>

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

// f = 685 px: the sheet is 685 / altitude px wide. Tilted 3 degrees and
// rolled 2, flying at 2 m/s under a 1/60 s shutter (2.3 px of blur at 10 m),
// over grass or concrete.
Rendered render_marker(double width_px, double yaw_deg, bool concrete) {
  const double altitude = 685.0 / width_px;
  render::SceneDescription scene = ldy::testing::still_scene(altitude, yaw_deg, {0.08 * altitude, -0.05 * altitude}, 17.0);
  scene.ground.texture.family = concrete ? render::GroundFamily::kConcrete : render::GroundFamily::kGrass;
  scene.trajectory.gimbal_pitch_deg = 3.0;
  scene.trajectory.gimbal_roll_deg = -2.0;
  scene.trajectory.velocity_mps = Eigen::Vector2d(2.0, 1.0);
  scene.exposure.shutter_s = 1.0 / 60;
  scene.render.samples_per_pixel = 4;
  const render::LinearImage image = ldy::testing::render_still(scene);
  const std::vector<uint8_t> rgb = render::to_srgb8(image);
  cv::Mat colour(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  Rendered r;
  cv::transform(colour, r.gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));  // the tracker's gray
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  r.truth = render::compute_ground_truth(ray_scene, renderer, 0, "frame.png");
  return r;
}

// A detector's box: shifted by 6 % of its width and grown by 8 %.
std::array<double, 4> detector_box(const annotations::FrameRecord& truth, int variant) {
  const auto& b = *truth.bbox_px;
  const double w = b[2] - b[0], h = b[3] - b[1];
  const double sx = (variant % 2 ? 0.06 : -0.06) * w, sy = (variant % 3 ? -0.06 : 0.06) * h;
  return {b[0] + sx - 0.04 * w, b[1] + sy - 0.04 * h, b[2] + sx + 0.04 * w, b[3] + sy + 0.04 * h};
}

struct SizeFigures {
  double mean_centre_px = 0, max_centre_px = 0, median_direction_deg = 0, max_direction_deg = 0;
  int found = 0, with_direction = 0, cases = 0;
};

SizeFigures measure(double width_px) {
  SizeFigures f;
  std::vector<double> directions;
  for (int k = 0; k < 8; ++k) {
    const double yaw = 11.0 + 45.0 * k + 3.0 * k * k;  // eight yaws, none on the pattern's symmetry
    const Rendered r = render_marker(width_px, yaw, k % 2 == 1);
    EXPECT_TRUE(r.truth.center_px && r.truth.direction_deg && r.truth.bbox_px);
    if (!r.truth.center_px || !r.truth.direction_deg || !r.truth.bbox_px) continue;
    ++f.cases;
    const MarkerFit fit = fit_marker(r.gray, detector_box(r.truth, k));
    if (!fit.found) {
      std::printf("  not found at yaw %.0f: contrast %.1f residual %.3f width %.1f (true %.1f) centre off %.2f px\n", yaw,
                  fit.contrast, fit.relative_residual, fit.width_px, *r.truth.marker_width_px,
                  std::hypot(fit.center_px[0] - (*r.truth.center_px)[0], fit.center_px[1] - (*r.truth.center_px)[1]));
      continue;
    }
    ++f.found;
    const double e = std::hypot(fit.center_px[0] - (*r.truth.center_px)[0], fit.center_px[1] - (*r.truth.center_px)[1]);
    f.mean_centre_px += e;
    f.max_centre_px = std::max(f.max_centre_px, e);
    EXPECT_NEAR(fit.width_px, *r.truth.marker_width_px, 0.05 * *r.truth.marker_width_px) << "yaw " << yaw;
    if (fit.direction_deg) {
      ++f.with_direction;
      const double d = wrapped_angle_difference_deg(*fit.direction_deg, *r.truth.direction_deg);
      directions.push_back(d);
      f.max_direction_deg = std::max(f.max_direction_deg, d);
    }
  }
  if (f.found) f.mean_centre_px /= f.found;
  if (!directions.empty()) {
    std::sort(directions.begin(), directions.end());
    f.median_direction_deg = directions[directions.size() / 2];
  }
  std::printf("marker fit at %.0f px: found %d/%d, centre error mean %.3f max %.3f px, direction %d/%d, "
              "median %.2f max %.2f deg\n",
              width_px, f.found, f.cases, f.mean_centre_px, f.max_centre_px, f.with_direction, f.cases,
              f.median_direction_deg, f.max_direction_deg);
  return f;
}

struct Expected {
  double width_px, mean_centre_px, max_centre_px, max_direction_deg;
};

class MarkerFitSizes : public ::testing::TestWithParam<Expected> {};

TEST_P(MarkerFitSizes, CentreAndDirectionAtEveryYaw) {
  const Expected e = GetParam();
  const SizeFigures f = measure(e.width_px);
  EXPECT_EQ(f.found, f.cases);
  EXPECT_EQ(f.with_direction, f.cases);
  EXPECT_LE(f.mean_centre_px, e.mean_centre_px);
  EXPECT_LE(f.max_centre_px, e.max_centre_px);
  EXPECT_LE(f.max_direction_deg, e.max_direction_deg);
}

// Thresholds near the figures measured (mean, max centre error;
// max direction error): 20 px 0.04, 0.06 px, 1.4 deg; 30 px 0.06, 0.07, 0.5;
// 45 px 0.07, 0.08, 0.4; 60 px 0.11, 0.13, 0.2; 100 px 0.22, 0.24, 0.1;
// 200 px 0.50, 0.57, 0.2 (the 3 degree tilt's perspective, which the
// similarity fit leaves out: 0.20 px without it).
INSTANTIATE_TEST_SUITE_P(Widths, MarkerFitSizes,
                         ::testing::Values(Expected{20, 0.15, 0.3, 3.0}, Expected{30, 0.15, 0.3, 2.0},
                                           Expected{45, 0.2, 0.3, 1.5}, Expected{60, 0.2, 0.3, 1.0},
                                           Expected{100, 0.35, 0.5, 1.0}, Expected{200, 0.7, 0.9, 1.0}));

// A drawn marker (OpenCV's anti-aliased discs and a filled sector for the
// wedge) on mid-grey, `width` px wide at (cx, cy), rotated by `rotation_deg`
// (image angle, CCW as displayed); without the wedge it is the decoy.
cv::Mat drawn_marker(double width, double cx, double cy, double rotation_deg, bool wedge) {
  cv::Mat image(240, 320, CV_8U, cv::Scalar(110));
  constexpr int kShift = 4;  // sub-pixel drawing, 1/16 px
  const cv::Point c(static_cast<int>(std::lround(cx * 16)), static_cast<int>(std::lround(cy * 16)));
  auto r = [&](double share) { return static_cast<int>(std::lround(share * width * 16)); };
  // The dark grey sheet (a rotated square), then the zones.
  cv::RotatedRect sheet(cv::Point2f(static_cast<float>(cx), static_cast<float>(cy)),
                        cv::Size2f(static_cast<float>(width), static_cast<float>(width)),
                        static_cast<float>(-rotation_deg));
  cv::Point2f corners[4];
  sheet.points(corners);
  std::vector<cv::Point> polygon;
  for (const auto& p : corners) polygon.emplace_back(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
  cv::fillConvexPoly(image, polygon, cv::Scalar(60), cv::LINE_AA, kShift);
  cv::circle(image, c, r(0.49), cv::Scalar(230), cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(image, c, r(0.28), cv::Scalar(15), cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(image, c, r(0.10), cv::Scalar(230), cv::FILLED, cv::LINE_AA, kShift);
  if (wedge) {
    // The sector 45-90 degrees of the sheet, inverted zone by zone. cv::ellipse
    // angles run clockwise on screen: image angle a is -a there.
    const double a0 = -(rotation_deg + 90.0), a1 = -(rotation_deg + 45.0);
    auto sector = [&](double radius, int value) {
      cv::ellipse(image, c, cv::Size(r(radius), r(radius)), 0.0, a0, a1, cv::Scalar(value), cv::FILLED, cv::LINE_AA,
                  kShift);
    };
    sector(0.60, 230);  // the corner beyond the outer disc: white
    sector(0.49, 15);
    sector(0.28, 230);
    sector(0.10, 15);
  }
  return image;
}

TEST(MarkerFit, DrawnMarkerGivesItsCentreAndDirection) {
  for (double rotation : {0.0, 100.0, 222.0, 318.0}) {
    const cv::Mat image = drawn_marker(40.0, 161.3, 118.6, rotation, true);
    const MarkerFit fit = fit_marker(image, {140.0, 98.0, 184.0, 141.0});
    ASSERT_TRUE(fit.found) << rotation;
    EXPECT_NEAR(fit.center_px[0], 161.3, 0.3) << rotation;
    EXPECT_NEAR(fit.center_px[1], 118.6, 0.3) << rotation;
    EXPECT_NEAR(fit.width_px, 40.0, 2.0) << rotation;
    ASSERT_TRUE(fit.direction_deg) << rotation;
    EXPECT_LT(wrapped_angle_difference_deg(*fit.direction_deg, rotation + 67.5), 2.0) << rotation;
    EXPECT_GT(fit.direction_confidence, 0.5) << rotation;
  }
}

// The decoy of the paper's section 4.2.3: rings without the wedge. Its
// centre is measured, its direction is not: every 45 degree turn fits alike.
TEST(MarkerFit, DecoyHasACentreButNoDirection) {
  const cv::Mat image = drawn_marker(40.0, 161.3, 118.6, 30.0, false);
  const MarkerFit fit = fit_marker(image, {140.0, 98.0, 184.0, 141.0});
  ASSERT_TRUE(fit.found);
  EXPECT_NEAR(fit.center_px[0], 161.3, 0.3);
  EXPECT_NEAR(fit.center_px[1], 118.6, 0.3);
  EXPECT_FALSE(fit.direction_deg) << "confidence " << fit.direction_confidence;
  EXPECT_LT(fit.direction_confidence, 0.3);
}

// The drawn marker blurred (sigma `blur` px) with Gaussian noise (sigma
// `noise` gray levels), a far camera's view.
cv::Mat degraded(const cv::Mat& image, double blur, double noise, uint64_t seed) {
  cv::Mat f;
  image.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), blur);
  cv::Mat n(f.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
  f += n;
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// A network-like box for a sheet `width` px wide turned by `rotation_deg`:
// its turned extent, grown by 10 % and shifted by a tenth of the width.
std::array<double, 4> far_box(double width, double cx, double cy, double rotation_deg) {
  const double a = rotation_deg * 3.14159265358979323846 / 180.0;
  const double half = 0.55 * width * (std::abs(std::cos(a)) + std::abs(std::sin(a)));
  return {cx + 0.1 * width - half, cy - 0.1 * width - half, cx + 0.1 * width + half, cy - 0.1 * width + half};
}

// The wedge evidence of tracker/marker_tracker.h: both the ring's rise and
// the disc's fall from 10 px, the disc's fall alone below.
bool passes(const WedgeProfile& p) {
  const WedgeStrength s = wedge_strength(p);
  if (p.width_px >= 10.0) return s.z >= 5.0 && s.ring_rise >= 0.25 && s.disc_fall >= 0.25;
  return s.disc_z >= 6.0 && s.disc_fall >= 0.45 && s.ring_rise >= 0.0;
}

// On one frame: a rendered marker's wedge is seen, where it is, from 9 px
// (tilted, motion-blurred, over grass and concrete, from a detector-like
// box), and the drawn decoy's (no wedge) is not.
TEST(WedgeEvidence, TheMarkerShowsItsWedgeAndTheDecoyDoesNot) {
  int passed = 0;
  for (double width : {9.0, 12.0, 20.0})
    for (int k = 0; k < 4; ++k) {
      const double yaw = 11.0 + 90.0 * k + 7.0 * k * k;
      const Rendered r = render_marker(width, yaw, k % 2 == 1);
      ASSERT_TRUE(r.truth.center_px && r.truth.direction_deg && r.truth.bbox_px);
      const WedgeProfile marker = wedge_profile(r.gray, detector_box(r.truth, k));
      ASSERT_TRUE(marker.valid) << width << " px, yaw " << yaw;
      EXPECT_NEAR(marker.center_px[0], (*r.truth.center_px)[0], 0.1 * width) << width << " px, yaw " << yaw;
      EXPECT_NEAR(marker.center_px[1], (*r.truth.center_px)[1], 0.1 * width) << width << " px, yaw " << yaw;
      const WedgeStrength s = wedge_strength(marker);
      if (passes(marker))
        ++passed;
      else
        std::printf("  wedge not seen at %.0f px, yaw %.0f: rise %.2f fall %.2f z %.1f disc z %.1f\n", width, yaw,
                    s.ring_rise, s.disc_fall, s.z, s.disc_z);
      EXPECT_LT(wrapped_angle_difference_deg(s.direction_deg, *r.truth.direction_deg), 12.0)
          << width << " px, yaw " << yaw;
      EXPECT_GT(s.disc_z, 6.0) << width << " px, yaw " << yaw;
    }
  // Measured 10 of 12 on one frame (the other two: z 4.4 and 4.5, under 5);
  // the tracker sums a track's detections.
  EXPECT_GE(passed, 10);
  uint64_t seed = 1;
  for (double width : {12.0, 20.0, 40.0})
    for (double rotation : {0.0, 100.0, 222.0, 318.0}) {
      const WedgeProfile decoy = wedge_profile(degraded(drawn_marker(width, 161.3, 118.6, rotation, false), 0.7, 3.0, ++seed),
                                               far_box(width, 161.3, 118.6, rotation));
      ASSERT_TRUE(decoy.valid) << width << " px, " << rotation;
      const WedgeStrength d = wedge_strength(decoy);
      EXPECT_FALSE(passes(decoy)) << width << " px, " << rotation << ": rise " << d.ring_rise << " fall "
                                  << d.disc_fall << " z " << d.z << " disc z " << d.disc_z;
      EXPECT_LT(std::min(d.ring_rise, d.disc_fall), 0.15) << width << " px, " << rotation;
    }
}

// A shadow across a decoy darkens a sector of its white disc, as the wedge
// does, but its ring stays dark: not the wedge.
TEST(WedgeEvidence, AShadowAcrossADecoyIsNotTheWedge) {
  for (double width : {14.0, 24.0}) {
    cv::Mat image = drawn_marker(width, 161.3, 118.6, 30.0, false);
    // A pole's shadow: a band 0.15 W wide from the centre outwards, at 40 %.
    cv::Mat shaded = image.clone();
    cv::rectangle(shaded, cv::Point2d(161.3, 118.6 - 0.075 * width), cv::Point2d(161.3 + width, 118.6 + 0.075 * width),
                  cv::Scalar(0), cv::FILLED);
    cv::addWeighted(image, 0.6, shaded, 0.4, 0.0, image);
    const WedgeProfile p = wedge_profile(degraded(image, 0.7, 2.0, 7), far_box(width, 161.3, 118.6, 30.0));
    ASSERT_TRUE(p.valid) << width;
    const WedgeStrength s = wedge_strength(p);
    EXPECT_GT(s.disc_fall, 0.1) << width << ": the shadow is there";
    EXPECT_LT(s.ring_rise, 0.25) << width;
    EXPECT_FALSE(passes(p)) << width << ": rise " << s.ring_rise << " fall " << s.disc_fall << " z " << s.z;
  }
}

TEST(WedgeEvidence, NothingThere) {
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(120));
  EXPECT_FALSE(wedge_profile(flat, {150.0, 110.0, 170.0, 130.0}).valid);
  cv::Mat noise(240, 320, CV_8U);
  cv::randu(noise, 0, 255);
  const WedgeProfile p = wedge_profile(noise, {150.0, 110.0, 170.0, 130.0});
  if (p.valid) {
    EXPECT_FALSE(passes(p));
  }
  // Too small, off the frame, not 8-bit: nothing, no crash.
  const cv::Mat marker = drawn_marker(12.0, 161.3, 118.6, 0.0, true);
  EXPECT_FALSE(wedge_profile(marker, {160.0, 117.0, 163.0, 120.0}).valid);
  EXPECT_FALSE(wedge_profile(marker, {400.0, 300.0, 420.0, 320.0}).valid);
  cv::Mat floats;
  marker.convertTo(floats, CV_32F);
  EXPECT_FALSE(wedge_profile(floats, far_box(12.0, 161.3, 118.6, 0.0)).valid);
  EXPECT_FALSE(wedge_strength(WedgeProfile{}).z > 0.0);
}

TEST(MarkerFit, NothingToFit) {
  cv::Mat flat(240, 320, CV_8U, cv::Scalar(120));
  EXPECT_FALSE(fit_marker(flat, {140.0, 98.0, 184.0, 141.0}).found);
  cv::Mat noise(240, 320, CV_8U);
  cv::randu(noise, 0, 255);
  EXPECT_FALSE(fit_marker(noise, {140.0, 98.0, 184.0, 141.0}).found);
  // Too small, off the frame, or not an 8-bit image: no fit, no crash.
  const cv::Mat marker = drawn_marker(40.0, 161.3, 118.6, 0.0, true);
  EXPECT_FALSE(fit_marker(marker, {150.0, 110.0, 160.0, 120.0}).found);
  EXPECT_FALSE(fit_marker(marker, {-500.0, -500.0, -400.0, -400.0}).found);
  cv::Mat colour;
  cv::cvtColor(marker, colour, cv::COLOR_GRAY2BGR);
  EXPECT_FALSE(fit_marker(colour, {140.0, 98.0, 184.0, 141.0}).found);
}

}  // namespace
}  // namespace ldy::tracker
