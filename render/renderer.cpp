#include "render/intrinsics.h"  // first: Eigen's vectorised sin and cos use them
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <xmmintrin.h>

#include <Eigen/Core>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "render/random.h"

namespace ldy::render {

namespace {

constexpr int kPacket = 16;  // 4 x 4 pixels per rtcIntersect16 packet
using LaneArray = Eigen::Array<float, kPacket, 1>;
using LaneMap = Eigen::Map<LaneArray>;
using ConstLaneMap = Eigen::Map<const LaneArray>;

// Vectorised maths over one packet's lanes with Eigen's exp, log, sin, cos.
inline void exp_negated_lanes(const float* x, float* out) { LaneMap{out} = (-ConstLaneMap{x}).exp(); }

// Box-Muller: three standard normal numbers per lane from four uniforms in (0, 1).
inline void gaussians_lanes(const float (&u)[4][kPacket], float (&gauss)[3][kPacket]) {
  constexpr float kTwoPi = float(2.0 * M_PI);
  const LaneArray radius0 = (-2.0f * ConstLaneMap{u[0]}.log()).sqrt();
  const LaneArray angle0 = kTwoPi * ConstLaneMap{u[1]};
  const LaneArray radius1 = (-2.0f * ConstLaneMap{u[2]}.log()).sqrt();
  const LaneArray angle1 = kTwoPi * ConstLaneMap{u[3]};
  LaneMap{gauss[0]} = radius0 * angle0.cos();
  LaneMap{gauss[1]} = radius0 * angle0.sin();
  LaneMap{gauss[2]} = radius1 * angle1.cos();
}

// Camera pose per lane (origin, then the x, y, z axes) at segment j, fraction
// f, of the motion table. With AVX-512 a component's 16 segments fill one
// register and a permute looks them up, instead of gathers.
inline void interpolate_pose(const MotionTable& motion, const int* j, const float* f, float (&pose)[12][kPacket]) {
  static_assert(MotionTable::kSegments == kPacket, "one segment per register lane");
#if defined(__AVX512F__)
  const __m512i index = _mm512_loadu_si512(j);
  const __m512 fraction = _mm512_loadu_ps(f);
  for (int c = 0; c < 12; ++c) {
    const __m512 base = _mm512_permutexvar_ps(index, _mm512_load_ps(motion.base[c]));
    const __m512 delta = _mm512_permutexvar_ps(index, _mm512_load_ps(motion.delta[c]));
    _mm512_storeu_ps(pose[c], _mm512_add_ps(base, _mm512_mul_ps(fraction, delta)));
  }
#else
  for (int c = 0; c < 12; ++c)
    for (int k = 0; k < kPacket; ++k) pose[c][k] = motion.base[c][j[k]] + f[k] * motion.delta[c][j[k]];
#endif
}

// The slab test of one ray (from t = 0 on, origin o, reciprocal direction
// inv) against a box: the ray meets it where near <= far. A ray parallel to a
// slab gives an infinite or NaN bound there, which the min/max pass over (NaN
// compares false).
inline void slab_interval(const float (&o)[3], const float (&inv)[3], const float* lo, const float* hi, float& near,
                          float& far) {
  near = 0.0f;
  far = std::numeric_limits<float>::infinity();
  for (int c = 0; c < 3; ++c) {
    const float a = (lo[c] - o[c]) * inv[c], b = (hi[c] - o[c]) * inv[c];
    near = std::max(near, std::min(a, b));
    far = std::min(far, std::max(a, b));
  }
}

// Whether any valid lane's ray may meet the box, branch-free; conservative: a
// NaN interval counts as a hit.
inline bool rays_may_hit_box(const int* valid, const float* ox, const float* oy, const float* oz,
                             const float (&inv_dir)[3][kPacket], const float* lo, const float* hi) {
  int any = 0;
#pragma GCC ivdep
  for (int k = 0; k < kPacket; ++k) {
    const float o[3] = {ox[k], oy[k], oz[k]}, inv[3] = {inv_dir[0][k], inv_dir[1][k], inv_dir[2][k]};
    float near, far;
    slab_interval(o, inv, lo, hi, near, far);
    any |= (valid[k] != 0) & !(near > far);
  }
  return any != 0;
}

// Through the lens at 16 pixel positions: the undistorted normalised
// coordinates (x, y), and their derivatives per pixel (xu = dx/du, ...).
struct LensLanes {
  float x[kPacket], y[kPacket], xu[kPacket], xv[kPacket], yu[kPacket], yv[kPacket];
};

// Brown-Conrady inverted by Newton's method in float lanes: from the distorted
// point itself, six steps reach float precision for the lenses the scene
// format allows where the model is invertible. A lane whose residual stays
// above 1e-6 (about 1e-3 px) takes LensDistortion::undistort in double. The
// derivatives are the inverse of the distortion's Jacobian at the result.
inline void undistort_lanes(const LensDistortion& lens, float cx, float cy, float inv_f, const float* u,
                            const float* v, LensLanes& out) {
  const float k1 = float(lens.k1), k2 = float(lens.k2), p1 = float(lens.p1), p2 = float(lens.p2);
  float target_x[kPacket], target_y[kPacket], a[kPacket], b[kPacket], d[kPacket], residual[kPacket];
  for (int k = 0; k < kPacket; ++k) {
    out.x[k] = target_x[k] = (u[k] - cx) * inv_f;
    out.y[k] = target_y[k] = (v[k] - cy) * inv_f;
  }
  for (int step = 0; step <= 6; ++step) {
    const bool update = step < 6;  // the last pass only measures
#pragma GCC ivdep
    for (int k = 0; k < kPacket; ++k) {
      const float x = out.x[k], y = out.y[k];
      const BrownConradyAt<float> at = brown_conrady(k1, k2, p1, p2, x, y);
      const float fx = at.x - target_x[k], fy = at.y - target_y[k];
      a[k] = at.a;
      b[k] = at.b;
      d[k] = at.d;
      residual[k] = std::max(std::abs(fx), std::abs(fy));
      const float inv_det = 1.0f / (a[k] * d[k] - b[k] * b[k]);
      out.x[k] = update ? x - (d[k] * fx - b[k] * fy) * inv_det : x;
      out.y[k] = update ? y - (a[k] * fy - b[k] * fx) * inv_det : y;
    }
  }
  for (int k = 0; k < kPacket; ++k) {
    if (!(residual[k] <= 1e-6f)) {  // NaN too
      const Eigen::Vector2d n = lens.undistort(Eigen::Vector2d(target_x[k], target_y[k]));
      const Eigen::Matrix2d j = lens.jacobian(n);
      out.x[k] = float(n.x());
      out.y[k] = float(n.y());
      a[k] = float(j(0, 0));
      b[k] = float(j(0, 1));
      d[k] = float(j(1, 1));
    }
    const float scale = inv_f / (a[k] * d[k] - b[k] * b[k]);
    out.xu[k] = d[k] * scale;
    out.xv[k] = -b[k] * scale;
    out.yu[k] = -b[k] * scale;
    out.yv[k] = a[k] * scale;
  }
}

// Maps a uniform number to the tent filter on [-1, 1] (inverse CDF).
inline float tent_offset(float u) {
  const bool low = u < 0.5f;
  const float root = std::sqrt(low ? 2.0f * u : 2.0f - 2.0f * u);  // one root per lane, not two
  return low ? root - 1.0f : 1.0f - root;
}

// A uniform number in (0, 1) from one 16-bit half of a Philox word.
inline float unit16(uint32_t word, int half) {
  return (float((word >> (16 * half)) & 0xFFFFu) + 0.5f) * (1.0f / 65536.0f);
}

// Flush-to-zero and denormals-are-zero for the calling thread while in scope,
// as Embree advises (denormal arithmetic is slow wherever it occurs). Only
// values below 1e-38 change, the same way on every thread.
class DenormalsAreZero {
 public:
  DenormalsAreZero() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~DenormalsAreZero() { _mm_setcsr(saved_); }
  DenormalsAreZero(const DenormalsAreZero&) = delete;
  DenormalsAreZero& operator=(const DenormalsAreZero&) = delete;

 private:
  unsigned saved_;
};

// Orthonormal basis around a unit vector (Frisvad / Duff et al.).
inline void basis(const Eigen::Vector3d& n, Eigen::Vector3d& t, Eigen::Vector3d& b) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double c = n.x() * n.y() * a;
  t = Eigen::Vector3d(1.0 + sign * n.x() * n.x() * a, sign * c, -sign * n.x());
  b = Eigen::Vector3d(c, sign + n.y() * n.y() * a, -n.y());
}

// Illuminant on a horizontal, sunlit surface for a reference noon sky.
Rgb daylight_reference() {
  SolarPosition noon;
  noon.elevation_deg = 60.0;
  noon.azimuth_deg = 180.0;
  const SkyLight ref = make_sky_light(noon, 3.0, 0.0);
  return ref.sun_normal_lux * ref.sun_direction_world.z() + ref.sky_horizontal_lux;
}

}  // namespace

FrameRenderer::FrameRenderer(const RayScene& scene)
    : scene_(scene), sky_(scene.description().sky_light()),
      wind_(scene.description().wind, scene.description().seed, scene.description().trajectory.duration_s(),
            0.5 * (scene.description().trajectory.start_altitude_m + scene.description().trajectory.end_altitude_m)) {
  const RenderSettings& r = scene.description().render;
  const Rgb horizontal = sky_.sun_normal_lux * std::max(sky_.sun_direction_world.z(), 0.0) +
                         sky_.sky_horizontal_lux;
  horizontal_lux_ = std::max(luminance(horizontal), 1e-3);
  balance_ = Rgb::Ones();
  const Rgb reference = r.white_balance == WhiteBalance::kAuto ? horizontal : daylight_reference();
  if (luminance(reference) > 0.0) balance_ = luminance(reference) / reference.max(1e-9);
  // Airlight: the horizon sky's mean radiance (one degree up, eight azimuths).
  airlight_ = Rgb::Zero();
  for (int i = 0; i < 8; ++i) {
    const double az = i * M_PI / 4.0, el = M_PI / 180.0;
    airlight_ += sky_.sky_radiance(Eigen::Vector3d(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el),
                                                   std::sin(el)));
  }
  airlight_ /= 8.0;
}

FrameExposure FrameRenderer::exposure(int frame) const {
  const SceneDescription& d = scene_.description();
  const ExposureSpec& e = d.exposure;
  FrameExposure out;
  double scale = 0.0;
  if (e.mode == ExposureMode::kKey) {
    // A white Lambertian surface under the full horizontal illuminance maps to
    // exposure_key: radiance E/pi times the gain is the key.
    scale = d.render.exposure_key * M_PI / horizontal_lux_;
    out.shutter_s = e.shutter_s;
    out.iso = d.sensor.iso;
  } else {
    const double n2 = e.aperture_f * e.aperture_f;
    if (e.mode == ExposureMode::kManual) {
      out.shutter_s = e.shutter_s;
      out.iso = e.iso;
    } else {
      // Reflected-light metering (K = 12.5) of a grey-world scene, 18 % of the
      // horizontal illuminance, seen through the fog at the frame's altitude,
      // settling from an initial error with a lag.
      double metered = 0.18 * horizontal_lux_ / M_PI;
      if (d.atmosphere.fog_visibility_m > 0.0) {
        const double altitude = camera(frame).pose().position_world.z();
        const double through = std::exp(-3.912 * altitude / d.atmosphere.fog_visibility_m);
        metered = metered * through + luminance(airlight_) * (1.0 - through);
      }
      const double target = std::log2(12.5 * n2 / metered);
      const double now = target + e.ae_initial_error_ev * std::exp(-d.trajectory.time_s(frame) / e.ae_time_constant_s);
      const double product = std::exp2(now);  // shutter seconds x ISO
      // Program: ISO 100 and the shutter it needs; past the longest shutter
      // raise the ISO (to 3200); the shutter stays within 1/8000 .. 8 s.
      out.iso = 100.0;
      out.shutter_s = product / out.iso;
      if (out.shutter_s > e.max_shutter_s) {
        out.shutter_s = e.max_shutter_s;
        out.iso = std::min(3200.0, product / out.shutter_s);
        out.shutter_s = std::min(8.0, product / out.iso);
      }
      out.shutter_s = std::max(out.shutter_s, 1.0 / 8000.0);
    }
    // H = (pi/4) q L t / N^2 lux s (q = 0.65); saturation at H = 78 / S.
    scale = (M_PI / 4.0) * 0.65 * out.shutter_s * out.iso / (78.0 * n2);
  }
  out.gain = scale * std::exp2(d.render.exposure_ev) * balance_;
  return out;
}

FrameRenderer::FrameRenderer(const RayScene& scene, CameraPath path) : FrameRenderer(scene) {
  path_ = std::move(path);
}

PinholeCamera FrameRenderer::camera_at(double time_s) const {
  const SceneDescription& d = scene_.description();
  if (path_) return PinholeCamera(d.camera, path_(time_s));
  CameraPose pose = d.camera_pose_at(time_s);
  if (wind_.active()) {
    const CameraJitter j = wind_.at(time_s);
    pose.position_world += Eigen::Vector3d(j.dx_m, j.dy_m, 0.0);
    pose.world_from_cam = nadir_world_from_cam(d.trajectory.yaw_deg + j.yaw_deg, d.trajectory.gimbal_pitch_deg + j.pitch_deg,
                                               d.trajectory.gimbal_roll_deg + j.roll_deg);
  }
  return PinholeCamera(d.camera, pose);
}

PinholeCamera FrameRenderer::camera(int frame) const {
  return camera_at(scene_.description().trajectory.time_s(frame));
}

LinearImage FrameRenderer::render(int frame) const {
  LinearImage image;
  render(frame, image);
  return image;
}

void FrameRenderer::render(int frame, LinearImage& image) const {
  const SceneDescription& d = scene_.description();
  image.width = d.camera.width;
  image.height = d.camera.height;
  // Every pixel is written below: a buffer of the right size is reused as it is.
  image.rgb.resize(size_t(image.width) * image.height * 3);
  const PinholeCamera cam = camera(frame);
  const FrameExposure exposure_now = exposure(frame);
  // Motion during the exposure: camera poses at knots across the shutter (and
  // the rolling readout), interpolated per sample.
  MotionTable motion;
  const double readout = d.exposure.rolling_shutter_s;
  if (exposure_now.shutter_s > 0.0 || readout > 0.0) {
    const double mid = d.trajectory.time_s(frame);
    const double half = 0.5 * (exposure_now.shutter_s + readout);
    motion.t0 = mid - half;
    motion.span = 2.0 * half;
    motion.shutter = exposure_now.shutter_s;
    motion.readout = readout;
    motion.mid = mid;
    float knots[MotionTable::kKnots][12];  // origin, then camera x, y, z axes
    for (int i = 0; i < MotionTable::kKnots; ++i) {
      const PinholeCamera c = camera_at(motion.t0 + motion.span * i / (MotionTable::kKnots - 1));
      const Eigen::Vector3d& o = c.pose().position_world;
      const Eigen::Matrix3d& rot = c.pose().world_from_cam;
      float* k = knots[i];
      for (int r = 0; r < 3; ++r) {
        k[r] = float(o[r]);
        for (int col = 0; col < 3; ++col) k[3 + 3 * col + r] = float(rot(r, col));
      }
    }
    for (int j = 0; j < MotionTable::kSegments; ++j)
      for (int c = 0; c < 12; ++c) {
        motion.base[c][j] = knots[j][c];
        motion.delta[c][j] = knots[j + 1][c] - knots[j][c];
      }
    motion.active = true;
  }
  const int tile = std::max(4, d.render.tile_size_px / 4 * 4);
  const int tiles_x = (image.width + tile - 1) / tile, tiles_y = (image.height + tile - 1) / tile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1),
                    [&](const tbb::blocked_range2d<int>& range) {
                      for (int ty = range.rows().begin(); ty != range.rows().end(); ++ty)
                        for (int tx = range.cols().begin(); tx != range.cols().end(); ++tx)
                          render_tile(frame, cam, exposure_now, motion, tx * tile, ty * tile,
                                      std::min(image.width, (tx + 1) * tile),
                                      std::min(image.height, (ty + 1) * tile), image);
                    });
  if (d.exposure.vignetting > 0.0) {
    // Natural vignetting: the image plane receives cos^4 of the field angle.
    const double f2 = cam.focal_px() * cam.focal_px(), strength = d.exposure.vignetting;
    tbb::parallel_for(0, image.height, [&](int y) {
      for (int x = 0; x < image.width; ++x) {
        const double r2 = (std::pow(x - d.camera.cx(), 2) + std::pow(y - d.camera.cy(), 2)) / f2;
        const float factor = float(1.0 - strength * (1.0 - 1.0 / ((1.0 + r2) * (1.0 + r2))));
        for (int c = 0; c < 3; ++c) image.at(x, y, c) *= factor;
      }
    });
  }
  if (d.sensor.noise) add_sensor_noise(frame, exposure_now.iso, image);
}

namespace {

// Knuth's Poisson draw (product of uniforms) for a small mean, with uniforms
// from Philox counters (frame, pixel, channel, draw).
int knuth_poisson(double mean, uint64_t seed, uint32_t frame, uint32_t pixel, uint32_t channel) {
  const double limit = std::exp(-mean);
  double product = 1.0;
  int count = -1;
  for (uint32_t draw = 1; product > limit; ++draw) {
    const auto u = philox_uniform4(seed, RandomStream::kSensorNoise, frame, pixel, channel | (draw << 8));
    for (int i = 0; i < 4 && product > limit; ++i) {
      product *= 1.0 - u[i];
      ++count;
    }
  }
  return count;
}

}  // namespace

void FrameRenderer::add_sensor_noise(int frame, double iso, LinearImage& image) const {
  const SensorSpec& sensor = scene_.description().sensor;
  const double per_unit = sensor.electrons_per_unit(iso);
  const uint64_t seed = scene_.description().seed;
  const float per_unit_f = float(per_unit), inv_per_unit = float(1.0 / per_unit);
  const float read_variance = float(sensor.read_noise_e * sensor.read_noise_e);
  const float read_noise = float(sensor.read_noise_e);
  const int width = image.width;
  // Per pixel one Philox draw gives three Gaussians (Box-Muller, in float with
  // Eigen's vectorised log, sin and cos over 16 pixels), one per channel. From
  // 30 electrons up, shot plus read noise is the Gaussian N(n, n + read^2)
  // (the Poisson's normal limit, variance error under 1 %); below, Knuth's
  // exact Poisson draw plus the Gaussian read noise.
  constexpr int kChunk = 4 * kPacket;  // pixels per Philox call
  tbb::parallel_for(0, image.height, [&](int y) {
    const DenormalsAreZero denormals_are_zero;
    uint32_t counter[kChunk], zero[kChunk] = {}, words[4][kChunk];
    for (int x0 = 0; x0 < width; x0 += kPacket) {
      const int count = std::min(kPacket, width - x0);
      const uint32_t first = uint32_t(y) * uint32_t(width) + uint32_t(x0);
      const int lane0 = x0 % kChunk;  // this packet's place in the chunk
      if (lane0 == 0) {
        // Lanes past the row's end are drawn and never used.
        for (int k = 0; k < kChunk; ++k) counter[k] = first + uint32_t(k);
        philox_words_lanes(seed, RandomStream::kSensorNoise, uint32_t(frame), counter, zero, kChunk, words[0],
                           words[1], words[2], words[3]);
      }
      float u[4][kPacket];
#pragma GCC ivdep
      for (int k = 0; k < kPacket; ++k)
        // 24 bits, centred in their interval: never 0, so the log is finite.
        for (int i = 0; i < 4; ++i) u[i][k] = (float(words[i][lane0 + k] >> 8) + 0.5f) * (1.0f / 16777216.0f);
      float gauss[3][kPacket];
      gaussians_lanes(u, gauss);
      float* pixels = &image.rgb[size_t(first) * 3];
      int dim[3][kPacket];  // below 30 electrons: left for the exact draw
      int any_dim = 0;
      for (int c = 0; c < 3; ++c) {
#pragma GCC ivdep
        for (int k = 0; k < count; ++k) {
          float& value = pixels[3 * k + c];
          const float n = std::min(std::max(value, 0.0f), 1.0f) * per_unit_f;
          dim[c][k] = n < 30.0f ? 1 : 0;
          any_dim |= dim[c][k];
          value = dim[c][k] ? value : (n + std::sqrt(n + read_variance) * gauss[c][k]) * inv_per_unit;
        }
      }
      if (!any_dim) continue;
      for (int k = 0; k < count; ++k)
        for (int c = 0; c < 3; ++c) {
          if (!dim[c][k]) continue;
          float& value = pixels[3 * k + c];
          const double n = std::clamp(double(value), 0.0, 1.0) * per_unit;
          value = float((knuth_poisson(n, seed, uint32_t(frame), first + uint32_t(k), uint32_t(c + 1)) +
                         read_noise * gauss[c][k]) * double(inv_per_unit));
        }
    }
  });
}

namespace {

// Unit circle at 1024 angles: the sun-disc sample's azimuth is quantised to
// 0.35 deg, far below anything a shadow edge can show, and needs no sincos.
struct CircleTable {
  static constexpr int kSize = 1024;
  float cos_[kSize], sin_[kSize];
  CircleTable() {
    for (int i = 0; i < kSize; ++i) {
      cos_[i] = float(std::cos(2.0 * M_PI * (i + 0.5) / kSize));
      sin_[i] = float(std::sin(2.0 * M_PI * (i + 0.5) / kSize));
    }
  }
};

inline float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

void FrameRenderer::render_tile(int frame, const PinholeCamera& cam, const FrameExposure& exposure,
                                const MotionTable& motion, int x0, int y0, int x1, int y1,
                                LinearImage& image) const {
  const Rgb& gain_ = exposure.gain;
  static const CircleTable circle;
  const SceneDescription& d = scene_.description();
  const int spp = std::max(1, d.render.samples_per_pixel);
  const int strata = int(std::lround(std::sqrt(double(spp))));
  const bool stratified = strata * strata == spp;
  const float inv_strata = 1.0f / float(strata);
  const float radius = float(d.render.filter_radius_px);
  // A sample's texture footprint is the pixel's over sqrt(spp).
  const float sample_spacing = float(1.0 / std::sqrt(double(spp)));
  const int width = image.width, height = image.height;

  // Per-frame constants in float: the per-sample work runs in float lanes.
  const Eigen::Vector3d origin_d = cam.pose().position_world;
  const float origin[3] = {float(origin_d.x()), float(origin_d.y()), float(origin_d.z())};
  const Eigen::Matrix3d& rot = cam.pose().world_from_cam;
  float axis[3][3];  // camera x, y, z axes in world
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) axis[c][r] = float(rot(r, c));
  const float inv_f = float(1.0 / cam.focal_px());
  const float cx = float(d.camera.cx()), cy = float(d.camera.cy());
  const float ddu[3] = {axis[0][0] * inv_f, axis[0][1] * inv_f, axis[0][2] * inv_f};
  const float ddv[3] = {axis[1][0] * inv_f, axis[1][1] * inv_f, axis[1][2] * inv_f};

  const Eigen::Vector3d sun_d = sky_.sun_direction_world;
  Eigen::Vector3d sun_t_d, sun_b_d;
  basis(sun_d, sun_t_d, sun_b_d);
  const float sun[3] = {float(sun_d.x()), float(sun_d.y()), float(sun_d.z())};
  const float sun_t[3] = {float(sun_t_d.x()), float(sun_t_d.y()), float(sun_t_d.z())};
  const float sun_b[3] = {float(sun_b_d.x()), float(sun_b_d.y()), float(sun_b_d.z())};
  const float one_minus_cos_sun_radius = float(1.0 - std::cos(sky_.sun_angular_radius_deg * M_PI / 180.0));
  const bool sun_up = sky_.sun_elevation_deg > 0.0 && luminance(sky_.sun_normal_lux) > 0.0;
  const bool shadows = d.lighting.shadows && sun_up;
  // Lambertian: radiance = albedo/pi * E; the exposure gain folds in here.
  float sun_light[3], sky_light[3];
  for (int c = 0; c < 3; ++c) {
    sun_light[c] = sun_up ? float(sky_.sun_normal_lux[c] * gain_[c] / M_PI) : 0.0f;
    sky_light[c] = float(sky_.sky_horizontal_lux[c] * gain_[c] / M_PI);
  }

  const Eigen::Matrix3d marker_from_world_d = scene_.world_from_marker_rotation().transpose();
  const Eigen::Vector3d marker_centre = scene_.marker_centre_world();
  const float marker_scale = float(1.0 / d.marker.size_m);
  const float mcos = float(marker_from_world_d(0, 0)), msin = float(marker_from_world_d(0, 1));
  const float mx = float(marker_centre.x()), my = float(marker_centre.y());
  // Sheet coordinates in units of W (the sheet lies flat at z = 0).
  auto sheet_x = [&](float wx, float wy) { return (mcos * wx + msin * wy) * marker_scale; };
  auto sheet_y = [&](float wx, float wy) { return (-msin * wx + mcos * wy) * marker_scale; };
  const unsigned marker_geom = scene_.marker_geometry(), boxes_geom = scene_.boxes_geometry();
  const unsigned decals_geom = scene_.decals_geometry(), ground_geom = scene_.ground_geometry();
  const float inf = std::numeric_limits<float>::infinity();
  const bool distorted = d.camera.distortion.enabled();
  // The exposure's timing relative to the first knot, in float for the lanes.
  const float time_offset = float(motion.mid - motion.t0), shutter = float(motion.shutter);
  const float readout_s = float(motion.readout), inv_span = float(1.0 / std::max(motion.span, 1e-12));
  const float inv_rows = height > 1 ? 1.0f / float(height - 1) : 0.0f;
  const bool drone_shadow = shadows && d.drone_shadow;
  float drone_min[3], drone_max[3];
  for (int c = 0; c < 3; ++c) {
    // Centred above the camera, its bottom 5 cm over the lens.
    const double centre = origin_d[c] + (c == 2 ? 0.05 + 0.5 * d.drone_size_m.z() : 0.0);
    drone_min[c] = float(centre - 0.5 * d.drone_size_m[c]);
    drone_max[c] = float(centre + 0.5 * d.drone_size_m[c]);
  }
  // Koschmieder: extinction 3.912 / V per metre of the ray's length.
  const bool fog = d.atmosphere.fog_visibility_m > 0.0;
  const float extinction = fog ? float(3.912 / d.atmosphere.fog_visibility_m) : 0.0f;
  const float airlight[3] = {float(airlight_[0] * gain_[0]), float(airlight_[1] * gain_[1]),
                             float(airlight_[2] * gain_[2])};

  RTCIntersectContext primary_context;
  rtcInitIntersectContext(&primary_context);
  primary_context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCIntersectContext shadow_context;
  rtcInitIntersectContext(&shadow_context);
  shadow_context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  alignas(64) RTCRayHit16 primary;
  alignas(64) RTCRay16 shadow;
  alignas(64) int valid[kPacket];
  alignas(64) int shadow_valid[kPacket];
  float disc_u[kPacket], disc_v[kPacket], sample_u[kPacket], sample_v[kPacket];
  float albedo[3][kPacket] = {}, cos_sun[kPacket], sky_rgb[3][kPacket] = {};
  float ray_dir[3][kPacket], ray_org[3][kPacket], hit_point[3][kPacket], dpdu[3][kPacket], dpdv[3][kPacket];
  float shadow_inv_dir[3][kPacket];
  int missed[kPacket];  // int, not bool: 32-bit masks keep the lane loops in one vector width
  GroundLookup lookup;
  int lookup_lane[kPacket];
  // Whether a lane's pixel has its ground reflectance (int, not bool, like
  // the other lane masks); cleared per packet.
  int have_ground[kPacket];
  // Lane k's hit as the texture's lookup i, over the whole pixel's footprint.
  const float footprint_scale = 1.0f / sample_spacing;
  auto queue_ground_lookup = [&](int i, int k) {
    lookup.x[i] = hit_point[0][k];
    lookup.y[i] = hit_point[1][k];
    lookup.dxx[i] = dpdu[0][k] * footprint_scale;
    lookup.dxy[i] = dpdu[1][k] * footprint_scale;
    lookup.dyx[i] = dpdv[0][k] * footprint_scale;
    lookup.dyy[i] = dpdv[1][k] * footprint_scale;
    lookup_lane[i] = k;
    have_ground[k] = 1;
  };
  // Lane k's hit and footprint in sheet coordinates (units of W).
  auto to_sheet = [&](int k, float& x, float& y, float& ux, float& uy, float& vx, float& vy) {
    const float ox = hit_point[0][k] - mx, oy = hit_point[1][k] - my;
    x = sheet_x(ox, oy);
    y = sheet_y(ox, oy);
    ux = sheet_x(dpdu[0][k], dpdu[1][k]);
    uy = sheet_y(dpdu[0][k], dpdu[1][k]);
    vx = sheet_x(dpdv[0][k], dpdv[1][k]);
    vy = sheet_y(dpdv[0][k], dpdv[1][k]);
  };

  const DenormalsAreZero denormals_are_zero;
  const RTCScene shadow_scene = scene_.shadow_handle();
  // A packet whose shadow rays all miss the casters' box skips Embree.
  const Eigen::AlignedBox3f& casters = scene_.shadow_casters_box();
  const float casters_min[3] = {casters.min().x(), casters.min().y(), casters.min().z()};
  const float casters_max[3] = {casters.max().x(), casters.max().y(), casters.max().z()};
  // Philox counters and words for one packet's samples (see below).
  const int sample_calls = (spp + 1) / 2, time_calls = (spp + 7) / 8;
  // Lane (call, k): the counter's pixel, set per packet, and its draw index.
  std::vector<uint32_t> draw_pixel(size_t(sample_calls) * kPacket), draw_index(size_t(sample_calls) * kPacket);
  for (size_t i = 0; i < draw_index.size(); ++i) draw_index[i] = uint32_t(i / kPacket);
  std::vector<uint32_t> word_storage(size_t(sample_calls + time_calls) * kPacket * 4);
  uint32_t* sample_words[4];
  uint32_t* time_words[4];
  for (int i = 0; i < 4; ++i) {
    sample_words[i] = word_storage.data() + size_t(i) * sample_calls * kPacket;
    time_words[i] = word_storage.data() + size_t(4 * sample_calls + i * time_calls) * kPacket;
  }
  // Ray fields Embree only reads: set once per tile.
  for (int k = 0; k < kPacket; ++k) {
    primary.ray.tnear[k] = shadow.tnear[k] = 0.0f;
    primary.ray.time[k] = shadow.time[k] = 0.0f;
    primary.ray.mask[k] = shadow.mask[k] = 0xFFFFFFFFu;
    primary.ray.id[k] = shadow.id[k] = unsigned(k);
    primary.ray.flags[k] = shadow.flags[k] = 0;
    // The camera's origin; with motion, each sample sets its own.
    ray_org[0][k] = primary.ray.org_x[k] = origin[0];
    ray_org[1][k] = primary.ray.org_y[k] = origin[1];
    ray_org[2][k] = primary.ray.org_z[k] = origin[2];
  }
  for (int py = y0; py < y1; py += 4)
    for (int px = x0; px < x1; px += 4) {
      // The packet's pixels are written at its end: fetch their cache lines
      // now, so that the stores do not wait on memory (the image is larger
      // than the caches).
      for (int row = py; row < std::min(py + 4, y1); ++row) {
        __builtin_prefetch(&image.at(px, row, 0), 1);
        __builtin_prefetch(&image.at(std::min(px + 3, x1 - 1), row, 2), 1);
      }
      float sum[3][kPacket] = {};
      // Ground reflectance is filtered over the whole pixel footprint, so it is
      // looked up once per pixel, at its first sample that lands on the ground.
      float ground[3][kPacket] = {};
      std::fill(std::begin(have_ground), std::end(have_ground), 0);
      uint32_t pixel[kPacket];
      for (int k = 0; k < kPacket; ++k) {
        const int x = px + (k & 3), y = py + (k >> 2);
        valid[k] = (x < x1) & (y < y1) ? -1 : 0;
        pixel[k] = uint32_t(y) * uint32_t(width) + uint32_t(x);
      }
      // The lens at each lane's pixel centre: where its ray points (undistorted
      // normalised coordinates) and how that moves per pixel of offset, for
      // the samples around the centre.
      LensLanes lens;
      if (distorted) {
        float centre_x[kPacket], centre_y[kPacket];
        for (int k = 0; k < kPacket; ++k) {
          centre_x[k] = float(px + (k & 3));
          centre_y[k] = float(py + (k >> 2));
        }
        undistort_lanes(d.camera.distortion, cx, cy, inv_f, centre_x, centre_y, lens);
      }
      // One Philox draw per lane gives two samples' pixel jitter and sun-disc
      // numbers (16 bits each: 1/65536 of a stratum); one more gives eight
      // samples' times in the exposure. All of the packet's draws at once.
      for (int call = 0; call < sample_calls; ++call)
        for (int k = 0; k < kPacket; ++k) draw_pixel[call * kPacket + k] = pixel[k];
      philox_words_lanes(d.seed, RandomStream::kPixelSample, uint32_t(frame), draw_pixel.data(), draw_index.data(),
                         sample_calls * kPacket, sample_words[0], sample_words[1], sample_words[2], sample_words[3]);
      if (motion.active)
        philox_words_lanes(d.seed, RandomStream::kShutterTime, uint32_t(frame), draw_pixel.data(), draw_index.data(),
                           time_calls * kPacket, time_words[0], time_words[1], time_words[2], time_words[3]);
      for (int s = 0; s < spp; ++s) {
        const float stratum_x = float(s % strata), stratum_y = float(s / strata);
        const int half = s & 1;
        const uint32_t* const words[4] = {sample_words[0] + (s / 2) * kPacket, sample_words[1] + (s / 2) * kPacket,
                                          sample_words[2] + (s / 2) * kPacket, sample_words[3] + (s / 2) * kPacket};
        // Loop A: camera rays, every lane (invalid lanes are masked off).
#pragma GCC ivdep
        for (int k = 0; k < kPacket; ++k) {
          const int x = px + (k & 3), y = py + (k >> 2);
          const float r0 = unit16(words[0][k], half), r1 = unit16(words[1][k], half);
          const float jx = stratified ? (stratum_x + r0) * inv_strata : r0;
          const float jy = stratified ? (stratum_y + r1) * inv_strata : r1;
          const float u = float(x) + radius * tent_offset(jx);
          const float v = float(y) + radius * tent_offset(jy);
          sample_u[k] = u;
          sample_v[k] = v;
          const float dcx = (u - cx) * inv_f, dcy = (v - cy) * inv_f;
          ray_dir[0][k] = primary.ray.dir_x[k] = axis[0][0] * dcx + axis[1][0] * dcy + axis[2][0];
          ray_dir[1][k] = primary.ray.dir_y[k] = axis[0][1] * dcx + axis[1][1] * dcy + axis[2][1];
          ray_dir[2][k] = primary.ray.dir_z[k] = axis[0][2] * dcx + axis[1][2] * dcy + axis[2][2];
          primary.ray.tfar[k] = inf;
          primary.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          disc_u[k] = unit16(words[2][k], half);
          disc_v[k] = unit16(words[3][k], half);
        }
        float nx[kPacket], ny[kPacket];
        if (distorted) {
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            const float du = sample_u[k] - float(px + (k & 3)), dv = sample_v[k] - float(py + (k >> 2));
            nx[k] = lens.x[k] + lens.xu[k] * du + lens.xv[k] * dv;
            ny[k] = lens.y[k] + lens.yu[k] * du + lens.yv[k] * dv;
          }
        }
        if (motion.active) {
          // Each sample at its own time in the exposure (and, with a rolling
          // shutter, its row's readout time): its own camera pose, from the
          // knots. Written as lane loops so that they vectorise.
          float knot_f[kPacket];
          int knot_j[kPacket];
          if (!distorted) {
            for (int k = 0; k < kPacket; ++k) {
              nx[k] = (sample_u[k] - cx) * inv_f;
              ny[k] = (sample_v[k] - cy) * inv_f;
            }
          }
          const uint32_t* time_word = time_words[(s % 8) / 2] + (s / 8) * kPacket;
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            const float tau = unit16(time_word[k], half);
            const float row = sample_v[k] * inv_rows - 0.5f;
            const float a = std::min(std::max((time_offset + shutter * (tau - 0.5f) + readout_s * row) * inv_span, 0.0f), 1.0f) *
                            float(MotionTable::kKnots - 1);
            knot_j[k] = std::min(int(a), MotionTable::kKnots - 2);
            knot_f[k] = a - float(knot_j[k]);
          }
          float pose[12][kPacket];
          interpolate_pose(motion, knot_j, knot_f, pose);
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            for (int c = 0; c < 3; ++c) {
              ray_org[c][k] = pose[c][k];
              ray_dir[c][k] = pose[3 + c][k] * nx[k] + pose[6 + c][k] * ny[k] + pose[9 + c][k];
            }
          }
          for (int k = 0; k < kPacket; ++k) {
            primary.ray.org_x[k] = ray_org[0][k];
            primary.ray.org_y[k] = ray_org[1][k];
            primary.ray.org_z[k] = ray_org[2][k];
            primary.ray.dir_x[k] = ray_dir[0][k];
            primary.ray.dir_y[k] = ray_dir[1][k];
            primary.ray.dir_z[k] = ray_dir[2][k];
          }
        } else if (distorted) {
          // Through the lens: undo the distortion of each sample position.
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            for (int c = 0; c < 3; ++c) ray_dir[c][k] = axis[0][c] * nx[k] + axis[1][c] * ny[k] + axis[2][c];
            primary.ray.dir_x[k] = ray_dir[0][k];
            primary.ray.dir_y[k] = ray_dir[1][k];
            primary.ray.dir_z[k] = ray_dir[2][k];
          }
        }
        rtcIntersect16(valid, scene_.handle(), &primary_context, &primary);

        // The common case: every lane on ground already looked up (a pixel's
        // later samples). Such a packet needs no footprints and no material
        // lookups.
        int known_ground = 1;
        for (int k = 0; k < kPacket; ++k)
          known_ground &= (valid[k] == 0) | ((primary.hit.geomID[k] == ground_geom) & have_ground[k]);

        // Loop B: hit geometry, footprints and shadow rays, branch-free over
        // all lanes; lanes that missed compute garbage that is masked off.
        // Split into short loops, each simple enough for the compiler's SIMD.
        float t[kPacket], n[3][kPacket];
#pragma GCC ivdep
        for (int k = 0; k < kPacket; ++k) {
          // Bitwise, not &&: a short circuit is a branch, and branches stop SIMD.
          const bool hit = (valid[k] != 0) & (primary.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID);
          missed[k] = hit ? 0 : 1;
          t[k] = hit ? primary.ray.tfar[k] : 1.0f;
          for (int c = 0; c < 3; ++c) hit_point[c][k] = ray_org[c][k] + t[k] * ray_dir[c][k];
          const float nx = primary.hit.Ng_x[k], ny = primary.hit.Ng_y[k];
          const float nz = hit ? primary.hit.Ng_z[k] : 1.0f;
          const float dx = ray_dir[0][k], dy = ray_dir[1][k], dz = ray_dir[2][k];
          const float inv_len = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
          const float flip = (nx * dx + ny * dy + nz * dz) > 0.0f ? -inv_len : inv_len;
          n[0][k] = nx * flip;
          n[1][k] = ny * flip;
          n[2][k] = nz * flip;
          const float cs = n[0][k] * sun[0] + n[1][k] * sun[1] + n[2][k] * sun[2];
          cos_sun[k] = hit ? std::max(cs, 0.0f) : 0.0f;
        }
#pragma GCC ivdep
        for (int k = 0; k < kPacket; ++k) {
          // A direction inside the sun's disc (uniform over the cone).
          const float cos_a = 1.0f - disc_u[k] * one_minus_cos_sun_radius;
          const float sin_a = std::sqrt(std::max(0.0f, 1.0f - cos_a * cos_a));
          const int j = std::min(int(disc_v[k] * float(CircleTable::kSize)), CircleTable::kSize - 1);
          const float cp = circle.cos_[j] * sin_a, sp = circle.sin_[j] * sin_a;
          const float eps = 1e-4f * std::max(1.0f, t[k]);
          shadow.org_x[k] = hit_point[0][k] + eps * n[0][k];
          shadow.org_y[k] = hit_point[1][k] + eps * n[1][k];
          shadow.org_z[k] = hit_point[2][k] + eps * n[2][k];
          shadow.dir_x[k] = cos_a * sun[0] + cp * sun_t[0] + sp * sun_b[0];
          shadow.dir_y[k] = cos_a * sun[1] + cp * sun_t[1] + sp * sun_b[1];
          shadow.dir_z[k] = cos_a * sun[2] + cp * sun_t[2] + sp * sun_b[2];
          // For the slab tests against the casters' box and the drone.
          shadow_inv_dir[0][k] = 1.0f / shadow.dir_x[k];
          shadow_inv_dir[1][k] = 1.0f / shadow.dir_y[k];
          shadow_inv_dir[2][k] = 1.0f / shadow.dir_z[k];
          shadow.tfar[k] = inf;
          shadow_valid[k] = (shadows & (cos_sun[k] > 0.0f)) ? -1 : 0;
        }

        // Ray differentials, for the texture and the marker: not needed on
        // known ground. After the shadow loop, not before it: GCC 12 copies a
        // loop that follows a branch onto both paths, and vectorised only
        // one copy of it.
        if (!known_ground) {
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            const float dx = ray_dir[0][k], dy = ray_dir[1][k], dz = ray_dir[2][k];
            const float n_dot_d = n[0][k] * dx + n[1][k] * dy + n[2][k] * dz;
            const float inv_n_dot_d = 1.0f / (n_dot_d != 0.0f ? n_dot_d : -1.0f);
            const float ku = (n[0][k] * ddu[0] + n[1][k] * ddu[1] + n[2][k] * ddu[2]) * inv_n_dot_d;
            const float kv = (n[0][k] * ddv[0] + n[1][k] * ddv[1] + n[2][k] * ddv[2]) * inv_n_dot_d;
            const float ts = t[k] * sample_spacing;
            // Ray differentials on the hit's tangent plane, per sample spacing.
            dpdu[0][k] = ts * (ddu[0] - ku * dx);
            dpdu[1][k] = ts * (ddu[1] - ku * dy);
            dpdu[2][k] = ts * (ddu[2] - ku * dz);
            dpdv[0][k] = ts * (ddv[0] - kv * dx);
            dpdv[1][k] = ts * (ddv[1] - kv * dy);
            dpdv[2][k] = ts * (ddv[2] - kv * dz);
          }
        }

        // Loop C: reflectance by material (the sky for rays that missed). A
        // decal's square outside its painted shape shows the ground.
        lookup.count = 0;
        double decal_value = -1.0;
        // The next most common case: a pixel's first samples, all on ground
        // not looked up yet: the whole packet goes to the texture in order.
        int new_ground = !known_ground, on_marker = !known_ground;
        for (int k = 0; k < kPacket; ++k) {
          new_ground &= (valid[k] != 0) & (primary.hit.geomID[k] == ground_geom) & !have_ground[k];
          on_marker &= (valid[k] != 0) & (primary.hit.geomID[k] == marker_geom);
        }
        if (known_ground) {
          for (int c = 0; c < 3; ++c)
            for (int k = 0; k < kPacket; ++k) albedo[c][k] = ground[c][k];
        } else if (new_ground) {
          for (int k = 0; k < kPacket; ++k) queue_ground_lookup(k, k);
          lookup.count = kPacket;
        } else if (on_marker) {
          // A packet on the sheet (close range): the pattern in lanes.
          float x[kPacket], y[kPacket], ux[kPacket], uy[kPacket], vx[kPacket], vy[kPacket], a[kPacket];
          for (int k = 0; k < kPacket; ++k) to_sheet(k, x[k], y[k], ux[k], uy[k], vx[k], vy[k]);
          scene_.marker_pattern().filtered_albedo_lanes(x, y, ux, uy, vx, vy, a);
          for (int c = 0; c < 3; ++c)
            for (int k = 0; k < kPacket; ++k) albedo[c][k] = a[k];
        }
        for (int k = 0; k < kPacket && !known_ground && !new_ground && !on_marker; ++k) {
          if (!valid[k]) continue;
          const unsigned geom = primary.hit.geomID[k];
          if (missed[k]) {
            const Eigen::Vector3d dir(primary.ray.dir_x[k], primary.ray.dir_y[k], primary.ray.dir_z[k]);
            const Rgb sky = sky_.sky_radiance(dir) * gain_;
            for (int c = 0; c < 3; ++c) sky_rgb[c][k] = float(sky[c]);
          } else if (geom == marker_geom) {
            float x, y, ux, uy, vx, vy;
            to_sheet(k, x, y, ux, uy, vx, vy);
            const float a = float(scene_.marker_pattern().filtered_albedo(x, y, ux, uy, vx, vy));
            albedo[0][k] = albedo[1][k] = albedo[2][k] = a;
          } else if (geom == boxes_geom) {
            const Eigen::Vector3d& a = d.boxes[primary.hit.primID[k] / 6].albedo;
            for (int c = 0; c < 3; ++c) albedo[c][k] = float(a[c]);
          } else if (geom == decals_geom &&
                     (decal_value = scene_.decal_albedo(primary.hit.primID[k], hit_point[0][k], hit_point[1][k])) >= 0.0) {
            albedo[0][k] = albedo[1][k] = albedo[2][k] = float(decal_value);
          } else if (have_ground[k]) {
            for (int c = 0; c < 3; ++c) albedo[c][k] = ground[c][k];
          } else {
            queue_ground_lookup(lookup.count++, k);
          }
        }
        if (lookup.count > 0) {
          float gr[kMaxGroundLanes], gg[kMaxGroundLanes], gb[kMaxGroundLanes];
          scene_.ground_texture().albedo(lookup, gr, gg, gb);
          for (int i = 0; i < lookup.count; ++i) {
            const int k = lookup_lane[i];
            albedo[0][k] = ground[0][k] = gr[i];
            albedo[1][k] = ground[1][k] = gg[i];
            albedo[2][k] = ground[2][k] = gb[i];
          }
        }
        if (shadows && shadow_scene &&
            rays_may_hit_box(shadow_valid, shadow.org_x, shadow.org_y, shadow.org_z, shadow_inv_dir, casters_min,
                             casters_max))
          rtcOccluded16(shadow_valid, shadow_scene, &shadow_context, &shadow);
        if (drone_shadow) {
          // The drone's body, a box just above the camera, by the slab test,
          // branch-free over the lanes.
#pragma GCC ivdep
          for (int k = 0; k < kPacket; ++k) {
            const float o[3] = {shadow.org_x[k], shadow.org_y[k], shadow.org_z[k]};
            const float inv[3] = {shadow_inv_dir[0][k], shadow_inv_dir[1][k], shadow_inv_dir[2][k]};
            float near, far;
            slab_interval(o, inv, drone_min, drone_max, near, far);
            shadow.tfar[k] = (shadow_valid[k] != 0) & (near <= far) ? -inf : shadow.tfar[k];
          }
        }

        // Loop D: accumulate.
        float direct[kPacket];
        if (shadows) {
          for (int k = 0; k < kPacket; ++k)
            direct[k] = (shadow_valid[k] != 0) & (shadow.tfar[k] >= 0.0f) ? cos_sun[k] : 0.0f;
        } else {
          for (int k = 0; k < kPacket; ++k) direct[k] = cos_sun[k];
        }
        float transmittance[kPacket];
        if (fog) {
          // Eigen's vectorised exp over the packet, instead of one libm call per lane.
          float optical_depth[kPacket];
          for (int k = 0; k < kPacket; ++k) {
            const float length = std::sqrt(ray_dir[0][k] * ray_dir[0][k] + ray_dir[1][k] * ray_dir[1][k] +
                                           ray_dir[2][k] * ray_dir[2][k]);
            optical_depth[k] = extinction * t[k] * length;
          }
          exp_negated_lanes(optical_depth, transmittance);
          for (int k = 0; k < kPacket; ++k) transmittance[k] = missed[k] ? 0.0f : transmittance[k];
        } else {
          for (float& value : transmittance) value = 1.0f;
        }
#pragma GCC ivdep
        for (int k = 0; k < kPacket; ++k) {
          const float r = albedo[0][k] * (sky_light[0] + direct[k] * sun_light[0]);
          const float g = albedo[1][k] * (sky_light[1] + direct[k] * sun_light[1]);
          const float b = albedo[2][k] * (sky_light[2] + direct[k] * sun_light[2]);
          const bool keep = valid[k] != 0;
          const bool sky = missed[k] != 0;
          const float tr = transmittance[k], scattered = 1.0f - tr;
          sum[0][k] += keep ? (sky && !fog ? sky_rgb[0][k] : r * tr + airlight[0] * scattered) : 0.0f;
          sum[1][k] += keep ? (sky && !fog ? sky_rgb[1][k] : g * tr + airlight[1] * scattered) : 0.0f;
          sum[2][k] += keep ? (sky && !fog ? sky_rgb[2][k] : b * tr + airlight[2] * scattered) : 0.0f;
        }
      }
      const float inv_spp = 1.0f / float(spp);
      const int columns = std::min(4, x1 - px);
      for (int row = 0; row < std::min(4, y1 - py); ++row) {
        float* out = &image.at(px, py + row, 0);
        for (int i = 0; i < columns; ++i)
          for (int c = 0; c < 3; ++c) out[3 * i + c] = sum[c][4 * row + i] * inv_spp;
      }
    }
}

}  // namespace ldy::render
