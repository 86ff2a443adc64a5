// Renders frames of a sequence: Embree ray packets over image tiles with TBB,
// a filtered multi-sample pixel estimate, sun shadows and sky light, lens
// distortion, fog (Koschmieder) and sensor noise (Poisson-Gaussian).
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "render/ray_scene.h"
#include "render/sun_sky.h"

namespace ldy::render {

// Exposed, white-balanced linear RGB, row-major, 3 floats per pixel.
struct LinearImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
  float& at(int x, int y, int c) { return rgb[(size_t(y) * width + x) * 3 + c]; }
  float at(int x, int y, int c) const { return rgb[(size_t(y) * width + x) * 3 + c]; }
  // Rec. 709 luminance of a pixel.
  float luma(int x, int y) const {
    return 0.2126f * at(x, y, 0) + 0.7152f * at(x, y, 1) + 0.0722f * at(x, y, 2);
  }
};

class FrameRenderer {
 public:
  explicit FrameRenderer(const RayScene& scene);

  // Renders one frame on the calling thread's TBB arena (its concurrency is the
  // --threads setting). The result is the same for any thread count.
  LinearImage render(int frame) const;
  // The same into `image`, reusing its buffer when the size matches (no
  // allocation or page faults per frame in a sequence).
  void render(int frame, LinearImage& image) const;

  PinholeCamera camera(int frame) const;
  const SkyLight& sky() const { return sky_; }
  // Per-channel factor from radiance (cd/m^2) to the linear image value.
  const Rgb& exposure_gain() const { return gain_; }

 private:
  void render_tile(int frame, const PinholeCamera& camera, int x0, int y0, int x1, int y1,
                   LinearImage& image) const;
  void add_sensor_noise(int frame, LinearImage& image) const;

  const RayScene& scene_;
  SkyLight sky_;
  Rgb gain_;
  Rgb airlight_;  // fog's airlight, already multiplied by gain_
};

}  // namespace ldy::render
