// Renders frames of a sequence: Embree ray packets over image tiles with TBB,
// a filtered multi-sample pixel estimate, sun shadows and sky light, lens
// distortion, fog (Koschmieder) and sensor noise (Poisson-Gaussian).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "render/camera.h"
#include "render/ray_scene.h"
#include "render/sun_sky.h"
#include "render/wind.h"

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

// The camera's exposure for one frame.
struct FrameExposure {
  double shutter_s = 0.0;  // 0: an instant (no motion blur)
  double iso = 100.0;
  Rgb gain = Rgb::Ones();  // radiance (cd/m^2) to linear pixel value, per channel
};

// Camera poses across one exposure, interpolated per sample (motion blur,
// rolling shutter): kKnots poses, each the origin (3), then the camera x, y, z
// axes (3 each), kept by component as kSegments linear segments.
struct MotionTable {
  static constexpr int kKnots = 17;
  static constexpr int kSegments = kKnots - 1;  // 16: one SIMD register of floats
  bool active = false;
  double t0 = 0.0, span = 0.0, mid = 0.0, shutter = 0.0, readout = 0.0;
  // Component c of segment j runs from base[c][j] by delta[c][j].
  alignas(64) float base[12][kSegments] = {};
  alignas(64) float delta[12][kSegments] = {};
};

// Where the camera is at a time (seconds since frame 0). The closed-loop
// landing (landing/) renders its simulated drone's camera this way.
using CameraPath = std::function<CameraPose(double time_s)>;

class FrameRenderer {
 public:
  // The camera follows the scene's trajectory, with its wind jitter.
  explicit FrameRenderer(const RayScene& scene);
  // The camera follows `path` (which includes any wind): frame f is exposed
  // around f / trajectory.fps, as always.
  FrameRenderer(const RayScene& scene, CameraPath path);

  // Renders one frame on the calling thread's TBB arena (its concurrency is the
  // --threads setting). The result is the same for any thread count.
  LinearImage render(int frame) const;
  // The same into `image`, reusing its buffer when the size matches (no
  // allocation or page faults per frame in a sequence).
  void render(int frame, LinearImage& image) const;

  // The camera at the middle of a frame's exposure (the ground truth's instant),
  // and at any time, wind jitter included.
  PinholeCamera camera(int frame) const;
  PinholeCamera camera_at(double time_s) const;
  const SkyLight& sky() const { return sky_; }
  // Shutter, ISO and the per-channel factor from radiance to linear value.
  FrameExposure exposure(int frame) const;

 private:
  void render_tile(int frame, const PinholeCamera& camera, const FrameExposure& exposure,
                   const MotionTable& motion, int x0, int y0, int x1, int y1, LinearImage& image) const;
  void add_sensor_noise(int frame, double iso, LinearImage& image) const;

  const RayScene& scene_;
  SkyLight sky_;
  WindModel wind_;
  CameraPath path_;              // empty: the trajectory and wind_
  double horizontal_lux_ = 1.0;  // sun and sky on a horizontal plane
  Rgb balance_ = Rgb::Ones();    // white balance
  Rgb airlight_;                 // fog's airlight radiance (cd/m^2)
};

}  // namespace ldy::render
