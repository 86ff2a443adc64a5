#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "render/random.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "tests/render/image_measure.h"

namespace ldy::render {
namespace {

// A scene with every feature that could depend on scheduling: relief, boxes,
// soft shadows, a procedural ground and many tiles.
SceneDescription busy_scene() {
  SceneDescription s = testing::still_scene(15.0, 40.0, {0.7, -0.3}, 15.0);
  s.camera.width = 320;
  s.camera.height = 184;  // not a multiple of the tile size
  s.render.samples_per_pixel = 4;
  s.render.tile_size_px = 16;
  s.ground.texture.family = GroundFamily::kGravel;
  s.ground.shape = GroundShape::kHeightField;
  s.ground.heightfield_extent_m = 120.0;
  s.lighting.shadows = true;
  BoxObject box;
  box.centre_m = {1.5, 1.0};
  box.size_m = {0.8, 0.5, 1.5};
  s.boxes.push_back(box);
  return s;
}

LinearImage render_with_threads(const SceneDescription& scene, int threads) {
  tbb::task_arena arena(threads);
  LinearImage image;
  arena.execute([&] {
    const RayScene ray_scene(scene);
    const FrameRenderer renderer(ray_scene);
    image = renderer.render(0);
  });
  return image;
}

TEST(Determinism, SameSceneAndSeedGiveBitIdenticalImagesAtAnyThreadCount) {
  const SceneDescription scene = busy_scene();
  const LinearImage one = render_with_threads(scene, 1);
  const LinearImage two = render_with_threads(scene, 2);
  const LinearImage again = render_with_threads(scene, 2);
  const LinearImage four = render_with_threads(scene, 4);
  ASSERT_EQ(one.rgb.size(), two.rgb.size());
  EXPECT_TRUE(one.rgb == two.rgb);
  EXPECT_TRUE(two.rgb == again.rgb);
  EXPECT_TRUE(one.rgb == four.rgb);
}

TEST(Determinism, CameraEffectsStayBitIdenticalAtAnyThreadCount) {
  SceneDescription scene = busy_scene();
  scene.trajectory.start_altitude_m = 16.0;
  scene.trajectory.end_altitude_m = 14.0;
  scene.wind.mean_mps = 7.2;
  scene.exposure.mode = ExposureMode::kAuto;
  scene.exposure.rolling_shutter_s = 0.02;
  scene.camera.distortion.k1 = -0.1;
  scene.atmosphere.fog_visibility_m = 300.0;
  scene.sensor.noise = true;
  const LinearImage one = render_with_threads(scene, 1);
  const LinearImage two = render_with_threads(scene, 2);
  EXPECT_TRUE(one.rgb == two.rgb);
  EXPECT_FALSE(one.rgb == render_with_threads(busy_scene(), 2).rgb);
}

TEST(Determinism, TheSeedChangesTheSamples) {
  SceneDescription scene = busy_scene();
  const LinearImage a = render_with_threads(scene, 2);
  scene.seed = 2;
  const LinearImage b = render_with_threads(scene, 2);
  EXPECT_FALSE(a.rgb == b.rgb);
}

// The packet draws (vectorised where the CPU allows) are Random123's Philox
// numbers: 83 lanes cover the 64-lane blocks, the 16-lane ones and the tail.
TEST(Determinism, PhiloxLanesAreTheScalarDraws) {
  // 115 = 64 + 32 + 16 + 3: every block width of the vector path, and the scalar rest.
  constexpr int kLanes = 115;
  uint32_t b[kLanes], c[kLanes], out[4][kLanes];
  for (int k = 0; k < kLanes; ++k) {
    b[k] = 0x9E3779B9u * uint32_t(k + 1);
    c[k] = uint32_t(k / 7) ^ 0xFFFF0000u;
  }
  const uint64_t seed = 0x0123456789ABCDEFull;
  for (int n : {kLanes, 32, 7}) {
    philox_words_lanes(seed, RandomStream::kPixelSample, 77, b, c, n, out[0], out[1], out[2], out[3]);
    for (int k = 0; k < n; ++k) {
      const auto w = philox_words(seed, RandomStream::kPixelSample, 77, b[k], c[k]);
      for (int i = 0; i < 4; ++i) ASSERT_EQ(out[i][k], w[i]) << n << " lanes: lane " << k << " word " << i;
    }
  }
}

}  // namespace
}  // namespace ldy::render
