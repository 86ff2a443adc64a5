// Everything needed to render one sequence, fully resolved (no distributions):
// the scenes/ library builds it from a YAML file. Every field has a default.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/camera.h"
#include "render/ground_texture.h"
#include "render/marker_pattern.h"
#include "render/sun_sky.h"

namespace ldy::render {

struct Trajectory {
  double start_altitude_m = 50.0;   // camera height above the marker at frame 0
  double end_altitude_m = 1.0;      // the sequence ends when this height is reached
  double descent_speed_mps = 6.0;   // vertical speed (Table 5: 4-7 m/s)
  double fps = 30.0;                // frame rate
  // Horizontal position of the camera relative to the marker, at the start and
  // at the end of the descent, interpolated linearly in altitude.
  Eigen::Vector2d offset_start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d offset_end_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // steady sideways flight (x, y)
  double yaw_deg = 0.0;             // drone heading, CCW from above; 0: image up is +y
  double gimbal_pitch_deg = 0.0;    // residual tilt toward the image top
  double gimbal_roll_deg = 0.0;     // residual tilt toward the image right

  int frame_count() const;
  double time_s(int frame) const { return frame / fps; }
  double duration_s() const { return (frame_count() - 1) / fps; }
  double altitude_m(int frame) const { return altitude_at(time_s(frame)); }
  double altitude_at(double time_s) const;
};

// Turbulence after the Dryden model (MIL-F-8785C, low altitude) driven by the
// mean wind, and the drone's and gimbal's response to it (render/wind.h).
struct WindSpec {
  double mean_mps = 0.0;         // mean wind speed, 0..10
  double direction_deg = 0.0;    // direction the wind blows toward, CCW from +x
  double gust_mps = -1.0;        // turbulence RMS; negative: 0.15 x mean + 0.1 when windy
  double gimbal_stabilization = 0.95;  // share of the drone's attitude the gimbal removes
};

enum class ExposureMode { kKey, kAuto, kManual };

// How radiance becomes a linear pixel value. kKey: a white sunlit surface maps
// to render.exposure_key (no shutter, no ISO; shutter_s still blurs if set).
// kAuto/kManual: a real camera at f/aperture; H = (pi/4) q L t / N^2 and a
// linear value of 1 is the ISO 12232 saturation exposure 78 / S lux s.
struct ExposureSpec {
  ExposureMode mode = ExposureMode::kKey;
  double aperture_f = 2.8;          // fixed on the Phantom 4
  double shutter_s = 0.0;           // manual (and key) shutter; 0: an instant
  double iso = 100.0;               // manual ISO
  double rolling_shutter_s = 0.0;   // time to read all rows; 0: global shutter
  double max_shutter_s = 1.0 / 30;  // auto: the longest shutter before raising ISO (video: 1/fps)
  double ae_time_constant_s = 0.3;  // auto: metering lag
  double ae_initial_error_ev = 0.7; // auto: how far off the metering starts
  double vignetting = 0.0;          // share of the natural cos^4 falloff applied (0: none, 1: full)
};

enum class MarkerType {
  kLanding,   // the landing marker (marker.md)
  kAprilTag,  // AprilTag 36h11
  kAruco,     // ArUco 4x4_50
};

struct MarkerPlacement {
  bool enabled = true;      // false renders the ground alone (for tests and negatives)
  double x_m = 0.0;         // sheet centre, world metres
  double y_m = 0.0;
  double yaw_deg = 0.0;     // sheet x axis, CCW from world +x
  double size_m = 1.0;      // sheet width W
  MarkerInks inks;
  MarkerType type = MarkerType::kLanding;
  int tag_id = 0;                // for apriltag and aruco
  TagGrid tag;                   // the printed grid of a tag type (scenes/ fills it)
};

enum class GroundShape { kPlane, kHeightField };

struct GroundSpec {
  GroundShape shape = GroundShape::kPlane;
  double extent_m = 4000.0;             // side of the ground square, centred on the marker
  GroundTextureSpec texture;
  // Height field (shape == kHeightField): a fractal relief on a grid of quads.
  double heightfield_extent_m = 400.0;  // side of the relief square; flat beyond
  double heightfield_cell_m = 1.0;      // grid spacing
  double heightfield_amplitude_m = 0.4; // standard relief height
  double heightfield_wavelength_m = 25.0;  // largest relief feature
  double flat_radius_m = 1.5;           // flat pad around the marker
};

// A solid box standing on the ground: casts shadows, can cover the marker.
struct BoxObject {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  Eigen::Vector3d size_m{1.0, 1.0, 1.0};
  double yaw_deg = 0.0;
  Eigen::Vector3d albedo{0.5, 0.5, 0.5};
};

// A flat target painted on the ground: the circular distractors of the
// paper's section 4.2.3. Outside its shape the ground shows through.
enum class DecalKind { kDisc, kRing, kDecoy };

struct Decal {
  DecalKind kind = DecalKind::kDisc;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.5;      // disc and ring: outer radius; decoy: half its sheet
  double inner_ratio = 0.6;   // ring: inner radius / outer radius
  double yaw_deg = 0.0;
  double albedo = 0.85;       // disc and ring paint
};

struct LightingSpec {
  double latitude_deg = 37.5585;    // Dongguk University, Seoul (the paper's site)
  double longitude_deg = 126.9986;
  CivilTime time;                   // date, local clock time, UTC offset
  double turbidity = 3.0;           // Preetham turbidity: 2 very clear, 10 hazy
  double cloud_cover = 0.0;         // 0 clear .. 1 overcast
  bool shadows = true;              // trace shadow rays toward the sun's disc
};

// Fog and haze by Koschmieder's law: a surface at distance d keeps a share
// exp(-3.912 d / V) of its radiance and the rest turns into airlight (the
// horizon sky's radiance); V is the meteorological visibility.
struct AtmosphereSpec {
  double fog_visibility_m = 0.0;  // 0: clear air
};

// Photon shot noise (Poisson in electrons) plus Gaussian read noise. A linear
// value of 1 is a full well at ISO 100; at ISO s the well is effectively
// 100/s as deep, so the same image holds fewer electrons and more noise.
struct SensorSpec {
  bool noise = false;
  double iso = 100.0;           // 100 .. 3200 on the Phantom 4
  double full_well_e = 4500.0;  // electrons at saturation, ISO 100 (1.55 um pixels)
  double read_noise_e = 3.0;    // electrons, RMS
  // Electrons that fill a linear value of 1 at an ISO.
  double electrons_per_unit(double at_iso) const { return full_well_e * 100.0 / at_iso; }
};

enum class WhiteBalance { kAuto, kDaylight };

struct RenderSettings {
  int samples_per_pixel = 4;        // stratified when a perfect square
  double filter_radius_px = 1.0;    // tent (triangle) pixel filter radius
  int tile_size_px = 32;            // multiple of 4 (the 4x4 ray packet)
  double exposure_key = 0.85;       // linear value of a white (albedo 1) sunlit surface
  double exposure_ev = 0.0;         // extra exposure in stops
  WhiteBalance white_balance = WhiteBalance::kAuto;
};

enum class ImageFormat { kPng, kJpeg };

struct OutputSpec {
  ImageFormat format = ImageFormat::kJpeg;
  int jpeg_quality = 95;
};

struct SceneDescription {
  std::string name = "default";
  uint64_t seed = 1;
  CameraIntrinsics camera;
  Trajectory trajectory;
  MarkerPlacement marker;
  GroundSpec ground;
  std::vector<BoxObject> boxes;
  std::vector<Decal> decals;
  // The drone's body (a box above the camera) casts its shadow on the ground.
  bool drone_shadow = true;
  Eigen::Vector3d drone_size_m{0.29, 0.29, 0.2};
  LightingSpec lighting;
  WindSpec wind;
  ExposureSpec exposure;
  AtmosphereSpec atmosphere;
  SensorSpec sensor;
  RenderSettings render;
  OutputSpec output;

  // Pose of the camera at a time (seconds since frame 0), from the trajectory
  // and the marker position; without wind (FrameRenderer adds it).
  CameraPose camera_pose_at(double time_s) const;
  SkyLight sky_light() const;
};

}  // namespace ldy::render
