#include "tests/render/image_measure.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "render/ray_scene.h"

namespace ldy::testing {

render::SceneDescription still_scene(double altitude_m, double marker_yaw_deg,
                                     Eigen::Vector2d camera_offset_m, double camera_yaw_deg) {
  render::SceneDescription s;
  s.trajectory.start_altitude_m = s.trajectory.end_altitude_m = altitude_m;
  s.trajectory.offset_start_m = s.trajectory.offset_end_m = camera_offset_m;
  s.trajectory.yaw_deg = camera_yaw_deg;
  s.marker.yaw_deg = marker_yaw_deg;
  s.ground.texture.family = render::GroundFamily::kUniform;
  s.ground.texture.uniform_albedo = Eigen::Vector3d(0.5, 0.5, 0.5);
  s.lighting.shadows = false;
  s.render.samples_per_pixel = 16;
  return s;
}

render::LinearImage render_still(const render::SceneDescription& scene) {
  const render::RayScene ray_scene(scene);
  const render::FrameRenderer renderer(ray_scene);
  return renderer.render(0);
}

double sample_luma(const render::LinearImage& image, double x, double y) {
  x = std::clamp(x, 0.0, image.width - 1.001);
  y = std::clamp(y, 0.0, image.height - 1.001);
  const int x0 = int(x), y0 = int(y);
  const double fx = x - x0, fy = y - y0;
  return (1 - fx) * (1 - fy) * image.luma(x0, y0) + fx * (1 - fy) * image.luma(x0 + 1, y0) +
         (1 - fx) * fy * image.luma(x0, y0 + 1) + fx * fy * image.luma(x0 + 1, y0 + 1);
}

namespace {

// Algebraic (Kasa) circle fit: x^2 + y^2 + D x + E y + F = 0.
Circle kasa_fit(const std::vector<Eigen::Vector2d>& points) {
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    a(i, 0) = points[i].x();
    a(i, 1) = points[i].y();
    a(i, 2) = 1.0;
    b(i) = -points[i].squaredNorm();
  }
  const Eigen::Vector3d p = a.colPivHouseholderQr().solve(b);
  Circle c;
  c.centre = Eigen::Vector2d(-p[0] / 2, -p[1] / 2);
  c.radius = std::sqrt(std::max(0.0, c.centre.squaredNorm() - p[2]));
  c.edge_points = int(points.size());
  return c;
}

}  // namespace

Circle fit_edge_circle(const render::LinearImage& image, Eigen::Vector2d guess, double radius_guess) {
  Circle circle{guess, radius_guess, 0};
  for (int iteration = 0; iteration < 4; ++iteration) {
    std::vector<Eigen::Vector2d> points;
    constexpr int kRays = 180;
    for (int i = 0; i < kRays; ++i) {
      const double a = 2 * M_PI * (i + 0.5) / kRays;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      // Profile from 0.6 to 1.35 radius: the edge lies near 1.0.
      constexpr int kSteps = 120;
      std::vector<double> r(kSteps), v(kSteps);
      double lo = 1e9, hi = -1e9;
      for (int s = 0; s < kSteps; ++s) {
        r[s] = circle.radius * (0.6 + 0.75 * s / (kSteps - 1));
        const Eigen::Vector2d p = circle.centre + r[s] * dir;
        v[s] = sample_luma(image, p.x(), p.y());
        lo = std::min(lo, v[s]);
        hi = std::max(hi, v[s]);
      }
      if (hi - lo < 0.1) continue;
      const double mid = 0.5 * (lo + hi);
      // The crossing closest to the expected radius.
      double best = -1, best_gap = 1e9;
      for (int s = 0; s + 1 < kSteps; ++s)
        if ((v[s] - mid) * (v[s + 1] - mid) < 0) {
          const double t = (mid - v[s]) / (v[s + 1] - v[s]);
          const double rc = r[s] + t * (r[s + 1] - r[s]);
          if (std::abs(rc - circle.radius) < best_gap) {
            best_gap = std::abs(rc - circle.radius);
            best = rc;
          }
        }
      if (best > 0) points.push_back(circle.centre + best * dir);
    }
    if (points.size() < 20) return circle;
    Circle fit = kasa_fit(points);
    // Drop points off the circle (spoke edges), then refit.
    std::vector<Eigen::Vector2d> inliers;
    for (const auto& p : points)
      if (std::abs((p - fit.centre).norm() - fit.radius) < 0.75) inliers.push_back(p);
    if (inliers.size() >= 20) fit = kasa_fit(inliers);
    circle = fit;
  }
  return circle;
}

double measure_direction_deg(const render::LinearImage& image, const Eigen::Vector2d& centre,
                             double radius_px) {
  constexpr int kSamples = 1440;
  std::vector<double> v(kSamples);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2 * M_PI * i / kSamples;
    // Image angle CCW as displayed: y goes up the screen, so subtract.
    v[i] = sample_luma(image, centre.x() + radius_px * std::cos(a), centre.y() - radius_px * std::sin(a));
    lo = std::min(lo, v[i]);
    hi = std::max(hi, v[i]);
  }
  const double threshold = 0.5 * (lo + hi);
  int best_len = 0, best_end = 0, run = 0;
  for (int i = 0; i < 2 * kSamples; ++i) {
    if (v[i % kSamples] < threshold) {
      if (++run > best_len && run <= kSamples) {
        best_len = run;
        best_end = i;
      }
    } else {
      run = 0;
    }
  }
  const double mid = best_end - 0.5 * (best_len - 1);
  return std::fmod(mid * 360.0 / kSamples + 360.0, 360.0);
}

}  // namespace ldy::testing
