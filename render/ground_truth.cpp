#include "render/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ldy::render {

double image_angle_deg(double du, double dv) {
  double a = std::atan2(-dv, du) * 180.0 / M_PI;
  if (a < 0.0) a += 360.0;
  if (a >= 360.0) a -= 360.0;
  return a;
}

namespace {

// Fraction of kVisibilityGrid^2 sheet points that are in the image and not
// hidden behind other geometry, tested with packets of 16 occlusion rays.
double visible_fraction(const RayScene& scene, const PinholeCamera& cam) {
  const SceneDescription& d = scene.description();
  const Eigen::Matrix3d world_from_marker = scene.world_from_marker_rotation();
  const Eigen::Vector3d centre = scene.marker_centre_world();
  const Eigen::Vector3d origin = cam.pose().position_world;
  const double w = d.camera.width, h = d.camera.height;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  int visible = 0;
  constexpr int kTotal = kVisibilityGrid * kVisibilityGrid;
  for (int first = 0; first < kTotal; first += 16) {
    alignas(64) RTCRay16 rays;
    alignas(64) int valid[16];
    for (int k = 0; k < 16; ++k) {
      valid[k] = 0;
      const int index = first + k;
      if (index >= kTotal) continue;
      const double sx = ((index % kVisibilityGrid) + 0.5) / kVisibilityGrid - 0.5;
      const double sy = ((index / kVisibilityGrid) + 0.5) / kVisibilityGrid - 0.5;
      const Eigen::Vector3d p = centre + world_from_marker * Eigen::Vector3d(sx, sy, 0) * d.marker.size_m;
      const auto px = cam.project(p);
      if (!px || px->x() < -0.5 || px->x() > w - 0.5 || px->y() < -0.5 || px->y() > h - 0.5)
        continue;
      const Eigen::Vector3d dir = p - origin;
      rays.org_x[k] = float(origin.x());
      rays.org_y[k] = float(origin.y());
      rays.org_z[k] = float(origin.z());
      rays.dir_x[k] = float(dir.x());
      rays.dir_y[k] = float(dir.y());
      rays.dir_z[k] = float(dir.z());
      rays.tnear[k] = 0.0f;
      rays.tfar[k] = float(1.0 - 1e-4);  // stop just short of the sheet itself
      rays.time[k] = 0.0f;
      rays.mask[k] = 0xFFFFFFFFu;
      rays.id[k] = unsigned(k);
      rays.flags[k] = 0;
      valid[k] = -1;
    }
    rtcOccluded16(valid, scene.handle(), &context, &rays);
    for (int k = 0; k < 16; ++k)
      if (valid[k] && rays.tfar[k] >= 0.0f) ++visible;
  }
  return double(visible) / kTotal;
}

}  // namespace

annotations::FrameRecord compute_ground_truth(const RayScene& scene, const FrameRenderer& renderer,
                                              int frame, const std::string& image_name) {
  const SceneDescription& d = scene.description();
  const PinholeCamera cam = renderer.camera(frame);
  annotations::FrameRecord r;
  r.image = image_name;
  r.frame = frame;
  r.time_s = d.trajectory.time_s(frame);
  r.image_width = d.camera.width;
  r.image_height = d.camera.height;
  r.altitude_m = cam.pose().position_world.z() - scene.marker_centre_world().z();

  const Eigen::Matrix3d rot = cam.pose().cam_from_world_rotation();
  const Eigen::Vector3d trans = cam.pose().cam_from_world_translation();
  std::array<double, 12> m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i * 4 + j] = rot(i, j);
    m[i * 4 + 3] = trans[i];
  }
  r.cam_from_world = m;
  r.intrinsics = std::array<double, 4>{cam.focal_px(), cam.focal_px(), d.camera.cx(), d.camera.cy()};
  r.sun_elevation_deg = renderer.sky().sun_elevation_deg;
  r.sun_azimuth_deg = renderer.sky().sun_azimuth_deg;
  if (!d.marker.enabled) return r;

  const Eigen::Matrix3d world_from_marker = scene.world_from_marker_rotation();
  const Eigen::Vector3d centre = scene.marker_centre_world();
  const double size = d.marker.size_m;
  auto sheet_point = [&](double x, double y) {
    return Eigen::Vector3d(centre + world_from_marker * Eigen::Vector3d(x, y, 0.0) * size);
  };
  // A rolling shutter reads row v at mid + readout (v / (H - 1) - 0.5): a
  // point is where the camera saw it when its row was read (fixed point).
  const double readout = d.exposure.rolling_shutter_s;
  const double mid = d.trajectory.time_s(frame);
  auto project = [&](const Eigen::Vector3d& p) -> std::optional<Eigen::Vector2d> {
    auto px = cam.project(p);
    for (int i = 0; px && readout > 0.0 && i < 6; ++i)
      px = renderer.camera_at(mid + readout * (px->y() / (d.camera.height - 1) - 0.5)).project(p);
    return px;
  };

  const auto c = project(centre);
  if (c) {
    r.center_px = std::array<double, 2>{c->x(), c->y()};
    // Direction: the image of an infinitesimal step along the wedge bisector.
    const double a = MarkerGeometry::kDirectionDeg * M_PI / 180.0;
    constexpr double kStep = 1e-4;
    if (const auto tip = project(sheet_point(kStep * std::cos(a), kStep * std::sin(a))))
      r.direction_deg = image_angle_deg(tip->x() - c->x(), tip->y() - c->y());
    const auto left = project(sheet_point(-0.5, 0.0)), right = project(sheet_point(0.5, 0.0));
    if (left && right) r.marker_width_px = (*right - *left).norm();
  }

  // Tight box: the projected outline, sampled densely so that it stays exact
  // when a later camera model bends straight edges.
  constexpr int kEdgeSamples = 64;
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  bool all_in_front = true;
  for (int edge = 0; edge < 4; ++edge)
    for (int i = 0; i < kEdgeSamples; ++i) {
      const double s = double(i) / kEdgeSamples - 0.5;
      const double corners[4][2] = {{s, -0.5}, {0.5, s}, {-s, 0.5}, {-0.5, -s}};
      const auto p = project(sheet_point(corners[edge][0], corners[edge][1]));
      if (!p) {
        all_in_front = false;
        continue;
      }
      xmin = std::min(xmin, p->x());
      xmax = std::max(xmax, p->x());
      ymin = std::min(ymin, p->y());
      ymax = std::max(ymax, p->y());
    }
  if (all_in_front) {
    r.bbox_unclipped_px = std::array<double, 4>{xmin, ymin, xmax, ymax};
    const double lo_x = -0.5, lo_y = -0.5, hi_x = d.camera.width - 0.5, hi_y = d.camera.height - 0.5;
    const double cx0 = std::max(xmin, lo_x), cy0 = std::max(ymin, lo_y);
    const double cx1 = std::min(xmax, hi_x), cy1 = std::min(ymax, hi_y);
    if (cx0 < cx1 && cy0 < cy1) r.bbox_px = std::array<double, 4>{cx0, cy0, cx1, cy1};
  }
  r.visible_fraction = visible_fraction(scene, cam);
  // Nothing of the sheet is seen (out of view or hidden): a negative frame with
  // no box. center_px and direction_deg still say where the marker is.
  if (r.visible_fraction == 0.0) r.bbox_px.reset();
  return r;
}

}  // namespace ldy::render
