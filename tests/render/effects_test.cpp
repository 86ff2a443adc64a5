// Camera effects: lens distortion, fog and sensor noise, each checked against
// its physical model on rendered pixels.
#include <cmath>

#include <gtest/gtest.h>

#include "render/ground_truth.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "tests/render/image_measure.h"

namespace ldy::render {
namespace {

using testing::render_still;
using testing::still_scene;

LensDistortion barrel() {
  LensDistortion d;
  d.k1 = -0.15;
  d.k2 = 0.03;
  d.p1 = 0.001;
  d.p2 = -0.0008;
  return d;
}

TEST(LensDistortion, UndistortInvertsDistort) {
  const LensDistortion d = barrel();
  for (double x : {-0.9, -0.3, 0.0, 0.45, 0.93})
    for (double y : {-0.5, 0.0, 0.2, 0.52}) {
      const Eigen::Vector2d p(x, y);
      EXPECT_LT((d.undistort(d.distort(p)) - p).norm(), 1e-9) << x << ", " << y;
    }
  EXPECT_FALSE(LensDistortion{}.enabled());
}

// A straight paint line on the ground, seen through a barrel lens, must bend
// exactly as the Brown-Conrady formula says.
TEST(LensDistortion, StraightLineProjectsWhereTheFormulaSays) {
  SceneDescription scene = still_scene(10.0);
  scene.marker.enabled = false;
  scene.ground.texture.uniform_albedo = Eigen::Vector3d(0.9, 0.9, 0.9);
  scene.camera.distortion = barrel();
  scene.render.samples_per_pixel = 4;
  BoxObject line;  // 80 mm wide, 40 m long, flush with the ground, along world x at y = 4 m
  line.centre_m = Eigen::Vector2d(0.0, 4.0);
  line.size_m = Eigen::Vector3d(40.0, 0.08, 0.002);
  line.albedo = Eigen::Vector3d(0.02, 0.02, 0.02);
  scene.boxes.push_back(line);
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  const PinholeCamera cam = renderer.camera(0);
  double worst = 0.0;
  double lo = 1e9, hi = -1e9;
  for (int u = 100; u <= 1180; u += 90) {
    // The world point of the line's centre that lands on column u (bisection on x).
    double a = -20.0, b = 20.0;
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (a + b);
      (cam.project({m, 4.0, 0.002})->x() < u ? a : b) = m;
    }
    const double predicted = cam.project({0.5 * (a + b), 4.0, 0.002})->y();
    // Measured: the darkness-weighted centroid down the column near the prediction.
    double weight = 0.0, moment = 0.0;
    for (int v = int(predicted) - 12; v <= int(predicted) + 12; ++v) {
      const double darkness = std::max(0.0, double(image.luma(u, 20) - image.luma(u, v)));
      weight += darkness;
      moment += darkness * v;
    }
    ASSERT_GT(weight, 0.0) << "no line at column " << u;
    const double measured = moment / weight;
    worst = std::max(worst, std::abs(measured - predicted));
    lo = std::min(lo, predicted);
    hi = std::max(hi, predicted);
  }
  EXPECT_LT(worst, 0.5) << "line centre off the Brown-Conrady prediction by " << worst << " px";
  EXPECT_GT(hi - lo, 5.0) << "the test needs a visibly curved line";
}

TEST(LensDistortion, GroundTruthCentreStillMatchesTheImage) {
  SceneDescription scene = still_scene(5.0, 40.0, {-2.2, 1.1});
  scene.camera.distortion = barrel();
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  const auto truth = compute_ground_truth(ray_scene, renderer, 0, "f.png");
  const Eigen::Vector2d gt((*truth.center_px)[0], (*truth.center_px)[1]);
  const auto ring = testing::fit_edge_circle(image, gt + Eigen::Vector2d(2.0, 2.0),
                                             MarkerGeometry::kRingOuterRadius * *truth.marker_width_px);
  EXPECT_LT((ring.centre - gt).norm(), 0.5);
  // The distorted centre differs from the pinhole one: the lens matters here.
  SceneDescription pinhole = scene;
  pinhole.camera.distortion = LensDistortion{};
  const RayScene pinhole_scene(pinhole);
  const FrameRenderer pinhole_renderer(pinhole_scene);
  const auto pinhole_truth = compute_ground_truth(pinhole_scene, pinhole_renderer, 0, "f.png");
  EXPECT_GT(std::abs((*pinhole_truth.center_px)[0] - gt.x()), 5.0);
}

// Koschmieder: contrast between two surfaces at distance d falls as exp(-3.912 d / V).
TEST(Fog, ContrastFallsAsKoschmiederSays) {
  for (double altitude : {20.0, 60.0}) {
    SceneDescription clear = still_scene(altitude);
    clear.render.samples_per_pixel = 4;
    SceneDescription foggy = clear;
    foggy.atmosphere.fog_visibility_m = 150.0;
    const LinearImage a = render_still(clear), b = render_still(foggy);
    const RayScene ray_scene(clear);
    const FrameRenderer renderer(ray_scene);
    const PinholeCamera cam = renderer.camera(0);
    // A white point (outer disc) and a black one (ring), away from spokes.
    const double deg = 22.5 * M_PI / 180.0;
    const Eigen::Vector3d white(0.40 * std::cos(deg), 0.40 * std::sin(deg), 0.0);
    const Eigen::Vector3d black(0.19 * std::cos(deg), 0.19 * std::sin(deg), 0.0);
    const auto pw = cam.project(white), pb = cam.project(black);
    auto at = [](const LinearImage& im, const Eigen::Vector2d& p) {
      return testing::sample_luma(im, p.x(), p.y());
    };
    const double contrast_clear = at(a, *pw) - at(a, *pb);
    const double contrast_fog = at(b, *pw) - at(b, *pb);
    const double distance = 0.5 * ((white - cam.pose().position_world).norm() + (black - cam.pose().position_world).norm());
    const double expected = std::exp(-3.912 * distance / 150.0);
    ASSERT_GT(contrast_clear, 0.3);
    EXPECT_NEAR(contrast_fog / contrast_clear, expected, 0.02 * expected) << "altitude " << altitude;
  }
}

TEST(Fog, DistantGroundTurnsIntoAirlight) {
  SceneDescription scene = still_scene(400.0);
  scene.marker.enabled = false;
  scene.atmosphere.fog_visibility_m = 50.0;  // 8 visibilities away: exp(-31) of the ground is left
  scene.render.samples_per_pixel = 1;
  scene.camera.width = 64;
  scene.camera.height = 36;
  const LinearImage image = render_still(scene);
  scene.ground.texture.uniform_albedo = Eigen::Vector3d(0.05, 0.05, 0.05);
  const LinearImage dark = render_still(scene);
  EXPECT_NEAR(image.luma(30, 18), dark.luma(30, 18), 1e-6);
  EXPECT_GT(image.luma(30, 18), 0.1);
}

// Shot noise is Poisson in electrons and read noise Gaussian: the variance of
// a pixel of mean value v is v / E + (sigma_read / E)^2, E = electrons per unit.
TEST(SensorNoise, VarianceFollowsThePoissonGaussianModelAtTwoIsos) {
  for (double iso : {100.0, 1600.0}) {
    SceneDescription scene = still_scene(10.0);
    scene.marker.enabled = false;
    scene.render.samples_per_pixel = 1;
    const LinearImage clean = render_still(scene);
    scene.sensor.noise = true;
    scene.sensor.iso = iso;
    const LinearImage noisy = render_still(scene);
    const double v = clean.at(100, 100, 1);
    double sum = 0.0, sum2 = 0.0;
    const size_t n = size_t(noisy.width) * noisy.height;
    for (int y = 0; y < noisy.height; ++y)
      for (int x = 0; x < noisy.width; ++x) {
        const double value = noisy.at(x, y, 1);
        sum += value;
        sum2 += value * value;
      }
    const double mean = sum / n, variance = sum2 / n - mean * mean;
    const double e = scene.sensor.electrons_per_unit();
    const double expected = v / e + std::pow(scene.sensor.read_noise_e / e, 2);
    EXPECT_NEAR(mean, v, 3.0 * std::sqrt(expected / n) + 1e-4) << "ISO " << iso;
    EXPECT_NEAR(variance / expected, 1.0, 0.03) << "ISO " << iso;
  }
}

TEST(SensorNoise, IsDeterministicPerFrameAndDiffersBetweenFrames) {
  SceneDescription scene = still_scene(10.0);
  scene.camera.width = 160;
  scene.camera.height = 96;
  scene.sensor.noise = true;
  scene.sensor.iso = 800;
  scene.trajectory.start_altitude_m = 12.0;
  scene.trajectory.end_altitude_m = 10.0;
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  EXPECT_TRUE(renderer.render(1).rgb == renderer.render(1).rgb);
  const LinearImage a = renderer.render(1);
  SceneDescription still = scene;
  still.sensor.noise = false;
  const RayScene clean_scene(still);
  const FrameRenderer clean(clean_scene);
  EXPECT_FALSE(a.rgb == clean.render(1).rgb);
}

}  // namespace
}  // namespace ldy::render
