#include "render/renderer.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "render/ground_truth.h"
#include "render/ray_scene.h"
#include "tests/render/image_measure.h"
#include "tests/test_files.h"

namespace ldy::render {
namespace {

using testing::render_still;
using testing::still_scene;

double mean_luma(const LinearImage& image) {
  double sum = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) sum += image.luma(x, y);
  return sum / (double(image.width) * image.height);
}

SceneDescription small(SceneDescription s) {
  s.camera.width = 320;
  s.camera.height = 180;
  s.render.samples_per_pixel = 4;
  return s;
}

TEST(Rendering, SunlitWhiteMapsToTheExposureKey) {
  SceneDescription scene = small(still_scene(10.0));
  scene.marker.enabled = false;
  scene.ground.texture.uniform_albedo = Eigen::Vector3d(1, 1, 1);
  const LinearImage image = render_still(scene);
  EXPECT_NEAR(image.luma(5, 5), scene.render.exposure_key, 1e-3);
  EXPECT_NEAR(image.at(5, 5, 0), image.at(5, 5, 2), 1e-3);  // auto white balance: neutral
}

TEST(Rendering, BoxCastsAShadowOfSkyLightOnly) {
  SceneDescription scene = small(still_scene(12.0));
  scene.marker.enabled = false;
  scene.lighting.shadows = true;
  BoxObject pole;
  pole.centre_m = Eigen::Vector2d(0.0, 0.0);
  pole.size_m = Eigen::Vector3d(0.6, 0.6, 3.0);
  scene.boxes.push_back(pole);
  const RayScene ray_scene(scene);
  const FrameRenderer renderer(ray_scene);
  const LinearImage image = renderer.render(0);
  const SkyLight& sky = renderer.sky();
  // The shadow falls away from the sun: 1.5 m along the anti-sun azimuth.
  const double az = sky.sun_azimuth_deg * M_PI / 180.0;
  const double reach = 3.0 / std::tan(sky.sun_elevation_deg * M_PI / 180.0);
  const Eigen::Vector3d in_shadow(-std::sin(az) * std::min(1.5, 0.6 * reach), -std::cos(az) * std::min(1.5, 0.6 * reach), 0);
  const Eigen::Vector3d lit(std::sin(az) * 2.0, std::cos(az) * 2.0, 0);
  const PinholeCamera cam = renderer.camera(0);
  const auto ps = cam.project(in_shadow), pl = cam.project(lit);
  const double shadow_value = image.luma(int(std::lround(ps->x())), int(std::lround(ps->y())));
  const double lit_value = image.luma(int(std::lround(pl->x())), int(std::lround(pl->y())));
  // In shadow only the sky lights the ground; in the sun both do.
  const Rgb gain = renderer.exposure(0).gain;
  const Rgb lit_light = sky.sun_normal_lux * sky.sun_direction_world.z() + sky.sky_horizontal_lux;
  const double expected = luminance(gain * sky.sky_horizontal_lux) / luminance(gain * lit_light);
  EXPECT_NEAR(shadow_value / lit_value, expected, 0.02);
  EXPECT_LT(expected, 0.5);
  // Without shadow rays the same spot is lit.
  scene.lighting.shadows = false;
  const LinearImage unshadowed = render_still(scene);
  EXPECT_NEAR(unshadowed.luma(int(std::lround(ps->x())), int(std::lround(ps->y()))), lit_value, 0.01);
}

TEST(Rendering, GroundImageIsLaidAtItsRealWorldScale) {
  // A 64x64 checkerboard of 8-texel squares at 0.05 m per texel: 0.4 m squares.
  const auto dir = ldy::testing::fresh_dir("ground_image");
  const std::string path = (dir / "checker.png").string();
  std::vector<uint8_t> texels(64 * 64 * 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) texels[(y * 64 + x) * 3 + c] = ((x / 8 + y / 8) % 2) ? 230 : 25;
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
  out->close();

  SceneDescription scene = still_scene(4.0);
  scene.marker.enabled = false;
  scene.ground.texture.family = GroundFamily::kImage;
  scene.ground.texture.image_path = path;
  scene.ground.texture.image_metres_per_pixel = 0.05;
  scene.render.samples_per_pixel = 4;
  const LinearImage image = render_still(scene);
  // Count light/dark changes along a row: one per 0.4 m of ground. Row 300 lies
  // 0.35 m from the image centre, inside a row of squares (y = 0 is a seam).
  const double row_m = scene.camera.width / scene.camera.focal_px() * 4.0;
  int changes = 0;
  bool bright = image.luma(0, 300) > 0.3;
  for (int x = 1; x < image.width; ++x) {
    const bool now = image.luma(x, 300) > 0.3;
    changes += now != bright;
    bright = now;
  }
  EXPECT_NEAR(changes, row_m / 0.4, 2.0);
  // From 200 m the squares are far below a pixel: the MIP map averages them.
  scene.trajectory.start_altitude_m = scene.trajectory.end_altitude_m = 200.0;
  const LinearImage far = render_still(small(scene));
  double lo = 1e9, hi = -1e9;
  for (int x = 0; x < far.width; ++x) {
    lo = std::min<double>(lo, far.luma(x, 90));
    hi = std::max<double>(hi, far.luma(x, 90));
  }
  EXPECT_LT(hi - lo, 0.12);
  std::filesystem::remove_all(dir);
}

TEST(Rendering, ATruncatedGroundImageIsAClearError) {
  // A cut-off PNG used to render black ground with exit 0.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ldy_truncated_ground_" + std::to_string(::getpid()) + ".png")).string();
  std::vector<uint8_t> texels(64 * 64 * 3, 128);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = uint8_t(i * 7919 % 251);  // does not compress away
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
  out->close();
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  SceneDescription scene = small(still_scene(4.0));
  scene.ground.texture.family = GroundFamily::kImage;
  scene.ground.texture.image_path = path;
  std::string error;
  try {
    RayScene ray_scene(scene);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  std::filesystem::remove(path);
  EXPECT_NE(error.find(path + ": ground image is truncated: no PNG IEND chunk"), std::string::npos) << error;
}

TEST(Rendering, UnreadableGroundImageIsAClearError) {
  SceneDescription scene = small(still_scene(4.0));
  scene.ground.texture.family = GroundFamily::kImage;
  scene.ground.texture.image_path = "/nonexistent/ground.png";
  try {
    RayScene ray_scene(scene);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ground.png"), std::string::npos) << e.what();
  }
}

TEST(Rendering, ProceduralFamiliesDifferAndFollowTheSeed) {
  std::vector<double> means;
  for (GroundFamily family : {GroundFamily::kGrass, GroundFamily::kAsphalt, GroundFamily::kConcrete,
                              GroundFamily::kSoil, GroundFamily::kGravel}) {
    // From 1.5 m a 320 px wide frame resolves gravel's 3 cm stones.
    SceneDescription scene = small(still_scene(1.5));
    scene.marker.enabled = false;
    scene.render.white_balance = WhiteBalance::kDaylight;
    scene.ground.texture.family = family;
    const LinearImage a = render_still(scene);
    scene.seed = 99;
    const LinearImage b = render_still(scene);
    EXPECT_NE(a.rgb, b.rgb) << ground_family_name(family) << ": the seed must change the ground";
    // Texture, not a flat colour.
    double lo = 1e9, hi = -1e9;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        lo = std::min<double>(lo, a.luma(x, y));
        hi = std::max<double>(hi, a.luma(x, y));
      }
    means.push_back(mean_luma(a));
    EXPECT_GT((hi - lo) / means.back(), 0.2) << ground_family_name(family);
  }
  // Asphalt is darker than concrete.
  EXPECT_LT(means[1], 0.5 * means[2]);
}

// Lattice noise built on a permutation table repeats every 256 cells; ours
// hashes the cell itself, so no shift by a power-of-two number of cells (of
// any octave, the largest being 16 m) maps the texture onto itself.
TEST(Rendering, ProceduralGroundDoesNotTile) {
  for (GroundFamily family : {GroundFamily::kGrass, GroundFamily::kSoil, GroundFamily::kAsphalt}) {
    GroundTextureSpec spec;
    spec.family = family;
    const auto texture = make_ground_texture(spec, 3);
    for (double period : {256.0, 512.0, 1024.0, 4096.0}) {
      double difference = 0.0, level = 0.0;
      for (int i = 0; i < 200; ++i) {
        const double x = 0.37 * i, y = 0.11 * i;
        const Eigen::Array3f a = texture->albedo_at(x, y, 0.005);
        const Eigen::Array3f b = texture->albedo_at(x + 16.0 * period, y, 0.005);
        difference += std::abs(a[1] - b[1]);
        level += a[1];
      }
      EXPECT_GT(difference / level, 0.05) << ground_family_name(family) << " repeats at " << period;
    }
  }
}

TEST(Rendering, HeightFieldReliefShowsAndKeepsTheMarkerPadFlat) {
  SceneDescription scene = small(still_scene(30.0));
  scene.ground.shape = GroundShape::kHeightField;
  scene.ground.heightfield_amplitude_m = 2.0;
  scene.lighting.shadows = true;
  const RayScene ray_scene(scene);
  EXPECT_EQ(ray_scene.terrain_height(0.2, -0.3), 0.0);  // inside the flat pad
  double spread = 0;
  for (int i = 0; i < 50; ++i) spread = std::max(spread, std::abs(ray_scene.terrain_height(10.0 + 3 * i, 7.0 - 2 * i)));
  EXPECT_GT(spread, 0.5);
  const FrameRenderer renderer(ray_scene);
  const LinearImage relief = renderer.render(0);
  const annotations::FrameRecord truth = compute_ground_truth(ray_scene, renderer, 0, "relief");
  scene.ground.shape = GroundShape::kPlane;
  const LinearImage flat = render_still(scene);
  ASSERT_TRUE(truth.bbox_px);
  const auto& box = *truth.bbox_px;
  // Mean |relief - flat| / mean flat, over the marker's box or away from it
  // (outside a margin of 30 px around the box).
  auto difference = [&](bool on_marker) {
    double diff = 0, level = 0;
    for (int y = 0; y < flat.height; ++y)
      for (int x = 0; x < flat.width; ++x) {
        const bool inside = x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
        const bool far = x < box[0] - 30 || x > box[2] + 30 || y < box[1] - 30 || y > box[3] + 30;
        if (on_marker ? !inside : !far) continue;
        diff += std::abs(relief.luma(x, y) - flat.luma(x, y));
        level += flat.luma(x, y);
      }
    return diff / level;
  };
  // Slopes face the sun at other angles, and hills shade their lee sides.
  // Measured 2026-12-15: 0.053 away from the marker, 0.0000 on it.
  EXPECT_GT(difference(false), 0.03);
  // The pad under the marker is flat: the sheet renders as on a plane.
  EXPECT_LT(difference(true), 1e-3);
}

}  // namespace
}  // namespace ldy::render
