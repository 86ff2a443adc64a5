#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "render/random.h"

namespace ldy::render {

namespace {

constexpr int kPacket = 16;  // 4 x 4 pixels per rtcIntersect16 packet

// Maps a uniform number to the tent filter on [-1, 1] (inverse CDF).
inline double tent_offset(double u) {
  return u < 0.5 ? std::sqrt(2.0 * u) - 1.0 : 1.0 - std::sqrt(2.0 - 2.0 * u);
}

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
    : scene_(scene), sky_(scene.description().sky_light()) {
  const RenderSettings& r = scene.description().render;
  const Rgb horizontal = sky_.sun_normal_lux * std::max(sky_.sun_direction_world.z(), 0.0) +
                         sky_.sky_horizontal_lux;
  const double lux = std::max(luminance(horizontal), 1e-3);
  // A white Lambertian surface under the full horizontal illuminance maps to
  // exposure_key: radiance E/pi times gain = key.
  const double scale = r.exposure_key * std::exp2(r.exposure_ev) * M_PI / lux;
  Rgb balance = Rgb::Ones();
  const Rgb reference = r.white_balance == WhiteBalance::kAuto ? horizontal : daylight_reference();
  if (luminance(reference) > 0.0) balance = luminance(reference) / reference.max(1e-9);
  gain_ = scale * balance;
}

PinholeCamera FrameRenderer::camera(int frame) const {
  return PinholeCamera(scene_.description().camera, scene_.description().camera_pose(frame));
}

LinearImage FrameRenderer::render(int frame) const {
  const SceneDescription& d = scene_.description();
  LinearImage image;
  image.width = d.camera.width;
  image.height = d.camera.height;
  image.rgb.assign(size_t(image.width) * image.height * 3, 0.0f);
  const PinholeCamera cam = camera(frame);
  const int tile = std::max(4, d.render.tile_size_px / 4 * 4);
  const int tiles_x = (image.width + tile - 1) / tile, tiles_y = (image.height + tile - 1) / tile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1),
                    [&](const tbb::blocked_range2d<int>& range) {
                      for (int ty = range.rows().begin(); ty != range.rows().end(); ++ty)
                        for (int tx = range.cols().begin(); tx != range.cols().end(); ++tx)
                          render_tile(frame, cam, tx * tile, ty * tile,
                                      std::min(image.width, (tx + 1) * tile),
                                      std::min(image.height, (ty + 1) * tile), image);
                    });
  return image;
}

void FrameRenderer::render_tile(int frame, const PinholeCamera& cam, int x0, int y0, int x1, int y1,
                                LinearImage& image) const {
  const SceneDescription& d = scene_.description();
  const int spp = std::max(1, d.render.samples_per_pixel);
  const int strata = int(std::lround(std::sqrt(double(spp))));
  const bool stratified = strata * strata == spp;
  const double radius = d.render.filter_radius_px;
  // Texture footprint of one sample: the pixel footprint over sqrt(spp).
  const double sample_spacing = 1.0 / std::sqrt(double(spp));
  const double pixel_from_sample = 1.0 / sample_spacing;
  const int width = image.width;

  const Eigen::Vector3d origin = cam.pose().position_world;
  const Eigen::Vector3d ddu = cam.ray_direction_du(), ddv = cam.ray_direction_dv();
  const Eigen::Vector3d sun = sky_.sun_direction_world;
  Eigen::Vector3d sun_t, sun_b;
  basis(sun, sun_t, sun_b);
  const double cos_sun_radius = std::cos(sky_.sun_angular_radius_deg * M_PI / 180.0);
  const bool sun_up = sky_.sun_elevation_deg > 0.0 && luminance(sky_.sun_normal_lux) > 0.0;
  const bool shadows = d.lighting.shadows && sun_up;

  const Eigen::Matrix3d marker_from_world = scene_.world_from_marker_rotation().transpose();
  const Eigen::Vector3d marker_centre = scene_.marker_centre_world();
  const double inv_marker_size = 1.0 / d.marker.size_m;
  const float inf = std::numeric_limits<float>::infinity();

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
  Eigen::Vector3d direction[kPacket];
  Rgb direct_weight[kPacket];  // albedo/pi * cos(sun): multiplied by visibility
  Rgb ambient[kPacket];        // sky-lit part, or the sky itself on a miss

  for (int py = y0; py < y1; py += 4)
    for (int px = x0; px < x1; px += 4) {
      Rgb sum[kPacket];
      for (auto& s : sum) s = Rgb::Zero();
      // Ground reflectance is filtered over the whole pixel footprint, so it is
      // looked up once per pixel, at its first sample that lands on the ground.
      Rgb ground_albedo[kPacket];
      bool have_ground_albedo[kPacket] = {};
      for (int s = 0; s < spp; ++s) {
        for (int k = 0; k < kPacket; ++k) {
          const int x = px + (k & 3), y = py + (k >> 2);
          valid[k] = (x < x1 && y < y1) ? -1 : 0;
          shadow_valid[k] = 0;
          primary.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          if (!valid[k]) continue;
          const uint32_t pixel = uint32_t(y) * uint32_t(width) + uint32_t(x);
          const auto r = philox_uniform4(d.seed, RandomStream::kPixelSample, uint32_t(frame), pixel,
                                         uint32_t(s));
          const double jx = stratified ? ((s % strata) + r[0]) / strata : r[0];
          const double jy = stratified ? ((s / strata) + r[1]) / strata : r[1];
          const double u = x + radius * tent_offset(jx), v = y + radius * tent_offset(jy);
          direction[k] = cam.ray_direction(u, v);
          primary.ray.org_x[k] = float(origin.x());
          primary.ray.org_y[k] = float(origin.y());
          primary.ray.org_z[k] = float(origin.z());
          primary.ray.dir_x[k] = float(direction[k].x());
          primary.ray.dir_y[k] = float(direction[k].y());
          primary.ray.dir_z[k] = float(direction[k].z());
          primary.ray.tnear[k] = 0.0f;
          primary.ray.tfar[k] = inf;
          primary.ray.time[k] = 0.0f;
          primary.ray.mask[k] = 0xFFFFFFFFu;
          primary.ray.id[k] = unsigned(k);
          primary.ray.flags[k] = 0;
          // The sun-disc sample for this pixel sample, kept for the shading pass.
          shadow.dir_x[k] = float(r[2]);
          shadow.dir_y[k] = float(r[3]);
        }
        rtcIntersect16(valid, scene_.handle(), &primary_context, &primary);

        for (int k = 0; k < kPacket; ++k) {
          if (!valid[k]) continue;
          const unsigned geom = primary.hit.geomID[k];
          if (geom == RTC_INVALID_GEOMETRY_ID) {
            direct_weight[k] = Rgb::Zero();
            ambient[k] = sky_.sky_radiance(direction[k]);
            continue;
          }
          const double t = primary.ray.tfar[k];
          const Eigen::Vector3d& dir = direction[k];
          const Eigen::Vector3d p = origin + t * dir;
          Eigen::Vector3d n(primary.hit.Ng_x[k], primary.hit.Ng_y[k], primary.hit.Ng_z[k]);
          n.normalize();
          if (n.dot(dir) > 0.0) n = -n;
          // Ray differentials on the hit's tangent plane.
          const double n_dot_d = n.dot(dir);
          const Eigen::Vector3d dpdu = t * (ddu - (n.dot(ddu) / n_dot_d) * dir) * sample_spacing;
          const Eigen::Vector3d dpdv = t * (ddv - (n.dot(ddv) / n_dot_d) * dir) * sample_spacing;

          Rgb albedo;
          if (geom == scene_.marker_geometry()) {
            const Eigen::Vector3d local = marker_from_world * (p - marker_centre) * inv_marker_size;
            const Eigen::Vector3d fu = marker_from_world * dpdu * inv_marker_size;
            const Eigen::Vector3d fv = marker_from_world * dpdv * inv_marker_size;
            albedo = Rgb::Constant(scene_.marker_pattern().filtered_albedo(
                local.x(), local.y(), fu.x(), fu.y(), fv.x(), fv.y()));
          } else if (geom == scene_.boxes_geometry()) {
            albedo = d.boxes[primary.hit.primID[k] / 6].albedo.array();
          } else {
            if (!have_ground_albedo[k]) {
              Footprint fp;
              fp.dx = dpdu.head<2>() * pixel_from_sample;
              fp.dy = dpdv.head<2>() * pixel_from_sample;
              ground_albedo[k] = scene_.ground_texture().albedo(p.x(), p.y(), fp).cast<double>();
              have_ground_albedo[k] = true;
            }
            albedo = ground_albedo[k];
          }
          const Rgb diffuse = albedo * (1.0 / M_PI);
          ambient[k] = diffuse * sky_.sky_horizontal_lux;
          const double cos_sun = n.dot(sun);
          if (!sun_up || cos_sun <= 0.0) {
            direct_weight[k] = Rgb::Zero();
            continue;
          }
          direct_weight[k] = diffuse * sky_.sun_normal_lux * cos_sun;
          if (!shadows) continue;
          // A direction inside the sun's disc (uniform over the cone).
          const double cos_a = 1.0 - double(shadow.dir_x[k]) * (1.0 - cos_sun_radius);
          const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
          float sin_phi, cos_phi;
          ::sincosf(float(2.0 * M_PI) * shadow.dir_y[k], &sin_phi, &cos_phi);
          const Eigen::Vector3d l = cos_a * sun + sin_a * (cos_phi * sun_t + sin_phi * sun_b);
          const double eps = 1e-4 * std::max(1.0, t);
          const Eigen::Vector3d o = p + eps * n;
          shadow.org_x[k] = float(o.x());
          shadow.org_y[k] = float(o.y());
          shadow.org_z[k] = float(o.z());
          shadow.dir_x[k] = float(l.x());
          shadow.dir_y[k] = float(l.y());
          shadow.dir_z[k] = float(l.z());
          shadow.tnear[k] = 0.0f;
          shadow.tfar[k] = inf;
          shadow.time[k] = 0.0f;
          shadow.mask[k] = 0xFFFFFFFFu;
          shadow.id[k] = unsigned(k);
          shadow.flags[k] = 0;
          shadow_valid[k] = -1;
        }
        if (shadows) rtcOccluded16(shadow_valid, scene_.handle(), &shadow_context, &shadow);

        for (int k = 0; k < kPacket; ++k) {
          if (!valid[k]) continue;
          const bool lit = !shadow_valid[k] || shadow.tfar[k] >= 0.0f;
          sum[k] += ambient[k] + (lit ? direct_weight[k] : Rgb(Rgb::Zero()));
        }
      }
      for (int k = 0; k < kPacket; ++k) {
        if (!valid[k]) continue;
        const int x = px + (k & 3), y = py + (k >> 2);
        const Rgb value = sum[k] * gain_ / double(spp);
        for (int c = 0; c < 3; ++c) image.at(x, y, c) = float(value[c]);
      }
    }
}

}  // namespace ldy::render
