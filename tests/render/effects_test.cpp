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

// With every effect at its "off" value the renderer takes the plain path: the
// frames equal those of a scene that never mentions the effects.
TEST(Effects, OffMeansTheRendererWithoutEffects) {
  SceneDescription plain = still_scene(12.0, 20.0, {0.5, -0.5});
  plain.trajectory.start_altitude_m = 14.0;
  plain.render.samples_per_pixel = 4;
  plain.drone_shadow = false;
  SceneDescription off = plain;
  off.wind.mean_mps = 0.0;
  off.wind.gust_mps = 0.0;
  off.exposure.shutter_s = 0.0;
  off.exposure.rolling_shutter_s = 0.0;
  off.sensor.noise = false;
  off.atmosphere.fog_visibility_m = 0.0;
  off.camera.distortion = LensDistortion{};
  const RayScene a(plain), b(off);
  const FrameRenderer ra(a), rb(b);
  EXPECT_TRUE(ra.render(3).rgb == rb.render(3).rgb);
  // And each effect, switched on alone, changes the frame.
  for (int effect = 0; effect < 5; ++effect) {
    SceneDescription on = off;
    if (effect == 0) on.wind = WindSpec{5.0, 0.0, -1.0, 0.95};  // gusts from the mean wind
    if (effect == 1) on.exposure.shutter_s = 0.02;
    if (effect == 2) on.sensor.noise = true;
    if (effect == 3) on.atmosphere.fog_visibility_m = 500.0;
    if (effect == 4) on.camera.distortion = barrel();
    const RayScene c(on);
    const FrameRenderer rc(c);
    EXPECT_FALSE(ra.render(3).rgb == rc.render(3).rgb) << "effect " << effect;
  }
}

TEST(Vignetting, FollowsTheCosineFourthLaw) {
  SceneDescription scene = still_scene(10.0);
  scene.marker.enabled = false;
  scene.render.samples_per_pixel = 1;
  const LinearImage flat = render_still(scene);
  scene.exposure.vignetting = 1.0;
  const LinearImage dim = render_still(scene);
  const double f = scene.camera.focal_px();
  const double r2 = (std::pow(0 - scene.camera.cx(), 2) + std::pow(0 - scene.camera.cy(), 2)) / (f * f);
  EXPECT_NEAR(dim.luma(0, 0) / flat.luma(0, 0), 1.0 / ((1 + r2) * (1 + r2)), 1e-3);
  EXPECT_NEAR(dim.luma(640, 360) / flat.luma(640, 360), 1.0, 1e-4);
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

TEST(LensDistortion, JacobianIsTheDerivativeOfDistort) {
  LensDistortion d = barrel();
  d.p1 = 0.002;
  d.p2 = -0.001;
  const double h = 1e-6;
  for (double x : {-0.9, 0.0, 0.45})
    for (double y : {-0.5, 0.2}) {
      const Eigen::Vector2d p(x, y);
      const Eigen::Matrix2d j = d.jacobian(p);
      const Eigen::Vector2d dx = (d.distort(p + Eigen::Vector2d(h, 0)) - d.distort(p - Eigen::Vector2d(h, 0))) / (2 * h);
      const Eigen::Vector2d dy = (d.distort(p + Eigen::Vector2d(0, h)) - d.distort(p - Eigen::Vector2d(0, h))) / (2 * h);
      EXPECT_LT((j.col(0) - dx).norm(), 1e-7) << x << ", " << y;
      EXPECT_LT((j.col(1) - dy).norm(), 1e-7) << x << ", " << y;
    }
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
  // ISO 100 and 1600 on a mid-grey ground (thousands and a hundred electrons),
  // and ISO 3200 on a dark one (about 6 electrons: the exact Poisson branch).
  for (const auto& [iso, albedo] : {std::pair{100.0, 0.5}, std::pair{1600.0, 0.5}, std::pair{3200.0, 0.05}}) {
    SceneDescription scene = still_scene(10.0);
    scene.ground.texture.uniform_albedo = Eigen::Vector3d::Constant(albedo);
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
    const double e = scene.sensor.electrons_per_unit(scene.sensor.iso);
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


// A camera flying sideways: the left edge of the sheet (dark grey corner
// against a white ground) is smeared over the image motion during the shutter.
SceneDescription sideways(double shutter_s, double readout_s) {
  SceneDescription scene = still_scene(10.0);
  scene.trajectory.descent_speed_mps = 0.01;
  scene.trajectory.velocity_mps = Eigen::Vector2d(5.0, 0.0);
  scene.ground.texture.uniform_albedo = Eigen::Vector3d(1.0, 1.0, 1.0);
  scene.exposure.shutter_s = shutter_s;
  scene.exposure.rolling_shutter_s = readout_s;
  scene.render.samples_per_pixel = 64;
  return scene;
}

// Spread (variance) of the edge's derivative along rows near the sheet's
// top-left corner, where the sheet's left edge is a clean white-to-grey step.
double edge_variance(const LinearImage& image, const annotations::FrameRecord& truth, double& position) {
  const double w = *truth.marker_width_px;
  const double cx = (*truth.center_px)[0], cy = (*truth.center_px)[1];
  const int x0 = int(cx - 0.5 * w) - 14, x1 = int(cx - 0.5 * w) + 10;
  double total = 0.0, first = 0.0, second = 0.0;
  for (double fy = 0.40; fy <= 0.47; fy += 0.01) {
    const int y = int(std::lround(cy - fy * w));
    for (int x = x0; x < x1; ++x) {
      const double drop = image.luma(x, y) - image.luma(x + 1, y);
      const double at = x + 0.5;
      total += drop;
      first += drop * at;
      second += drop * at * at;
    }
  }
  position = first / total;
  return second / total - position * position;
}

TEST(MotionBlur, BlurLengthMatchesTheImageMotionDuringTheShutter) {
  const double shutter = 1.0 / 50.0;
  double sharp_at = 0.0, blur_at = 0.0;
  const SceneDescription sharp = sideways(0.0, 0.0), blurred = sideways(shutter, 0.0);
  const RayScene sharp_scene(sharp), blur_scene(blurred);
  const FrameRenderer sharp_renderer(sharp_scene), blur_renderer(blur_scene);
  const auto truth = compute_ground_truth(sharp_scene, sharp_renderer, 0, "f.png");
  const double v_sharp = edge_variance(sharp_renderer.render(0), truth, sharp_at);
  const double v_blur = edge_variance(blur_renderer.render(0), truth, blur_at);
  // A box of length L adds L^2 / 12 to the variance.
  const double measured = std::sqrt(12.0 * (v_blur - v_sharp));
  const double expected = sharp.camera.focal_px() * 5.0 * shutter / 10.0;  // f v t / h
  EXPECT_NEAR(measured / expected, 1.0, 0.10) << "measured " << measured << " px, expected " << expected;
  // Mid-exposure convention: the smear is centred on the instant of the ground truth.
  EXPECT_NEAR(blur_at, sharp_at, 0.2);
  // The ground truth is the same with and without blur.
  const auto blur_truth = compute_ground_truth(blur_scene, blur_renderer, 0, "f.png");
  EXPECT_NEAR((*blur_truth.center_px)[0], (*truth.center_px)[0], 1e-9);
}

TEST(RollingShutter, ShearsAMovingEdgeAndTheGroundTruthFollows) {
  const double readout = 0.05;
  const SceneDescription scene = sideways(0.0, readout);
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  const auto truth = compute_ground_truth(ray_scene, renderer, 0, "f.png");
  // Find the left edge (50 % crossing) on a row near the top and one near the
  // bottom of the sheet's left side; later rows see the content further left.
  const double w = *truth.marker_width_px, cx = (*truth.center_px)[0], cy = (*truth.center_px)[1];
  auto edge_x = [&](int y) {
    const double hi = image.luma(int(cx - 0.5 * w) - 12, y), lo = image.luma(int(cx - 0.5 * w) + 8, y);
    for (int x = int(cx - 0.5 * w) - 12; x < int(cx - 0.5 * w) + 8; ++x) {
      const double a = image.luma(x, y), b = image.luma(x + 1, y);
      if ((a - 0.5 * (hi + lo)) * (b - 0.5 * (hi + lo)) <= 0 && a != b) return x + (a - 0.5 * (hi + lo)) / (a - b);
    }
    return -1.0;
  };
  const int top = int(std::lround(cy - 0.45 * w)), bottom = int(std::lround(cy + 0.45 * w));
  const double shear = edge_x(bottom) - edge_x(top);
  const double expected = -scene.camera.focal_px() * 5.0 / 10.0 * readout * (bottom - top) / (scene.camera.height - 1);
  EXPECT_NEAR(shear, expected, 0.15 * std::abs(expected) + 0.1) << "shear " << shear << " expected " << expected;
  // The ground-truth centre is where the centre's own row saw it.
  const SceneDescription global = sideways(0.0, 0.0);
  const RayScene global_scene(global);
  const FrameRenderer global_renderer(global_scene);
  const auto global_truth = compute_ground_truth(global_scene, global_renderer, 0, "f.png");
  const double row_time = readout * ((*global_truth.center_px)[1] / (scene.camera.height - 1) - 0.5);
  EXPECT_NEAR((*truth.center_px)[0] - (*global_truth.center_px)[0],
              -scene.camera.focal_px() * 5.0 * row_time / 10.0, 0.02);
}

TEST(Wind, JitterGrowsWithTheWindAndIsSeeded) {
  double rms[3] = {0, 0, 0};
  const double winds[3] = {0.0, 3.0, 8.0};
  for (int i = 0; i < 3; ++i) {
    WindSpec spec;
    spec.mean_mps = winds[i];
    const WindModel model(spec, 7, 20.0, 30.0);
    const WindModel again(spec, 7, 20.0, 30.0);
    double sum = 0.0;
    for (int k = 0; k < 200; ++k) {
      const CameraJitter j = model.at(0.1 * k), same = again.at(0.1 * k);
      EXPECT_EQ(j.dx_m, same.dx_m);
      sum += j.dx_m * j.dx_m + j.dy_m * j.dy_m;
    }
    rms[i] = std::sqrt(sum / 200);
  }
  EXPECT_EQ(rms[0], 0.0);
  EXPECT_GT(rms[1], 0.01);
  EXPECT_GT(rms[2], 2.0 * rms[1]);
  WindSpec spec;
  spec.mean_mps = 6.0;
  const WindModel a(spec, 7, 20.0, 30.0), b(spec, 8, 20.0, 30.0);
  EXPECT_NE(a.at(5.0).dx_m, b.at(5.0).dx_m);
  // A perfect gimbal removes the tilt; the drift stays.
  spec.gimbal_stabilization = 1.0;
  const WindModel steady(spec, 7, 20.0, 30.0);
  EXPECT_EQ(steady.at(5.0).roll_deg, 0.0);
  EXPECT_NE(steady.at(5.0).dx_m, 0.0);
}

// The must-show of the camera-effects issue: with blur, wind jitter and lens
// distortion all on, the ground-truth centre is still where the image shows it.
TEST(Effects, GroundTruthCentreMatchesTheImageWithBlurJitterAndDistortion) {
  SceneDescription scene = still_scene(5.0, 70.0, {1.1, -0.6});
  scene.trajectory.start_altitude_m = 5.2;
  scene.trajectory.end_altitude_m = 1.0;
  scene.trajectory.descent_speed_mps = 4.0;
  scene.camera.distortion = barrel();
  scene.wind.mean_mps = 6.5;
  scene.exposure.shutter_s = 1.0 / 120.0;
  scene.render.samples_per_pixel = 36;
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  for (int frame : {1, 4}) {
    const LinearImage image = renderer.render(frame);
    const auto truth = compute_ground_truth(ray_scene, renderer, frame, "f.png");
    const Eigen::Vector2d gt((*truth.center_px)[0], (*truth.center_px)[1]);
    const auto ring = testing::fit_edge_circle(image, gt + Eigen::Vector2d(2.0, -1.0),
                                               MarkerGeometry::kRingOuterRadius * *truth.marker_width_px);
    EXPECT_LT((ring.centre - gt).norm(), 0.5) << "frame " << frame;
  }
  // The jitter really moved the camera.
  SceneDescription calm = scene;
  calm.wind.mean_mps = 0.0;
  const RayScene calm_scene(calm);
  const FrameRenderer calm_renderer(calm_scene);
  EXPECT_NE(compute_ground_truth(ray_scene, renderer, 4, "f").center_px,
            compute_ground_truth(calm_scene, calm_renderer, 4, "f").center_px);
}

TEST(AutoExposure, MetersMidGreyAndLagsThenSettles) {
  SceneDescription scene = still_scene(10.0);
  scene.trajectory.start_altitude_m = 50.0;
  scene.trajectory.end_altitude_m = 10.0;
  scene.exposure.mode = ExposureMode::kAuto;
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const FrameExposure first = renderer.exposure(0), settled = renderer.exposure(200);
  // Settled: an 18 % grey under the scene's light maps to (pi/4) q K / 78.
  const SkyLight& sky = renderer.sky();
  const double grey_radiance = 0.18 * sky.horizontal_lux() / M_PI;
  EXPECT_NEAR(grey_radiance * luminance(settled.gain), M_PI / 4.0 * 0.65 * 12.5 / 78.0, 1e-3);
  // The first frame starts ae_initial_error_ev (0.7 EV) over.
  EXPECT_NEAR(std::log2(luminance(first.gain) / luminance(settled.gain)), 0.7, 0.01);
  EXPECT_GE(settled.shutter_s, 1.0 / 8000.0);
  EXPECT_LE(settled.shutter_s, scene.exposure.max_shutter_s);
  // Evening light: a longer shutter (more blur) and, past 1/30 s, more ISO.
  SceneDescription evening = scene;
  evening.lighting.time.hours = 18.3;
  evening.lighting.time.month = 9;
  evening.lighting.time.day = 22;
  const RayScene evening_scene(evening);
  const FrameRenderer evening_renderer(evening_scene);
  const FrameExposure late = evening_renderer.exposure(200);
  EXPECT_GT(late.shutter_s * late.iso, 4.0 * settled.shutter_s * settled.iso);
  EXPECT_GE(late.shutter_s, settled.shutter_s);
}

TEST(Distractors, DecoyHasTheRingsButNoDirectionWedge) {
  SceneDescription scene = still_scene(5.0, 0.0, {0.9, 0.0});
  Decal decoy;
  decoy.kind = DecalKind::kDecoy;
  decoy.centre_m = Eigen::Vector2d(1.8, 0.0);
  decoy.radius_m = 0.5;
  scene.decals.push_back(decoy);
  Decal disc;
  disc.centre_m = Eigen::Vector2d(0.0, 1.6);
  disc.radius_m = 0.3;
  scene.decals.push_back(disc);
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  const PinholeCamera cam = renderer.camera(0);
  const double width = cam.focal_px() / 5.0;
  // The longest dark arc at r = 0.4 W: ~43 deg on the marker, a spoke's ~2 deg on the decoy.
  auto longest_dark_arc_deg = [&](const Eigen::Vector2d& centre) {
    constexpr int kSamples = 720;
    std::vector<double> v(kSamples);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < kSamples; ++i) {
      const double a = 2 * M_PI * i / kSamples;
      v[i] = testing::sample_luma(image, centre.x() + 0.4 * width * std::cos(a), centre.y() - 0.4 * width * std::sin(a));
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    int best = 0, run = 0;
    for (int i = 0; i < 2 * kSamples; ++i) best = std::max(best, run = v[i % kSamples] < 0.5 * (lo + hi) ? run + 1 : 0);
    return std::min(best, kSamples) * 360.0 / kSamples;
  };
  EXPECT_GT(longest_dark_arc_deg(*cam.project({0, 0, 0})), 35.0);
  EXPECT_LT(longest_dark_arc_deg(*cam.project({1.8, 0, -0.002})), 8.0);
  // The disc is paint; just beyond its rim the ground shows.
  const auto inside = cam.project({0.0, 1.6, -0.002}), outside = cam.project({0.0, 1.6 + 0.45, -0.002});
  EXPECT_NEAR(image.luma(int(inside->x()), int(inside->y())), 0.85 * scene.render.exposure_key, 0.01);
  EXPECT_NEAR(image.luma(int(outside->x()), int(outside->y())), 0.5 * scene.render.exposure_key, 0.01);
}

TEST(Distractors, TheDroneCastsItsShadowBelowItAwayFromTheSun) {
  SceneDescription scene = still_scene(2.0);
  scene.marker.enabled = false;
  scene.lighting.shadows = true;
  scene.lighting.time.month = 6;  // a high summer sun: the shadow lands in view
  scene.lighting.time.day = 21;
  scene.lighting.time.hours = 12.5;
  scene.render.samples_per_pixel = 4;
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  scene.drone_shadow = false;
  const LinearImage without = render_still(scene);
  // The body's centre is 0.15 m over the lens; its shadow falls along -sun.
  const Eigen::Vector3d sun = renderer.sky().sun_direction_world;
  const Eigen::Vector3d body(0.0, 0.0, 2.0 + 0.05 + 0.1);
  const Eigen::Vector3d shadow = body - sun * ((body.z() + 0.003) / sun.z());
  const auto p = renderer.camera(0).project(shadow);
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->x() >= 0 && p->y() >= 0 && p->x() < image.width && p->y() < image.height) << p->transpose();
  const double dark = image.luma(int(p->x()), int(p->y())), lit = without.luma(int(p->x()), int(p->y()));
  EXPECT_LT(dark, 0.5 * lit);
  EXPECT_NEAR(image.luma(10, 10), without.luma(10, 10), 1e-6);  // elsewhere, unchanged
}

}  // namespace
}  // namespace ldy::render
