#include "tracker/marker_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "annotations/marker_geometry.h"

namespace ldy::tracker {

namespace {

using annotations::MarkerGeometry;
using annotations::MarkerInk;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Blur of a rendered or photographed edge before any of ours (pixel
// footprint, lens, demosaicing), px.
constexpr double kImageBlurPx = 0.6;

// Part of the frame as floats, blurred, with its gradients; a level whose
// blur is wide is also shrunk (by up to the blur over 1.2 px), which keeps
// the cost of a large marker's coarse levels near a small one's.
struct Level {
  cv::Mat image, gx, gy;      // CV_32F, gradients per level pixel
  double x0 = 0.0, y0 = 0.0;  // frame position of the region's corner pixel
  double kx = 1.0, ky = 1.0;  // frame pixels per level pixel

  // Bilinear value (and gradient, per frame pixel) at frame point (x, y);
  // false off the level.
  bool sample(double x, double y, double* value, double* dx = nullptr, double* dy = nullptr) const {
    x = (x - x0 + 0.5) / kx - 0.5;
    y = (y - y0 + 0.5) / ky - 0.5;
    if (!(x >= 0.0 && y >= 0.0 && x < image.cols - 1.0 && y < image.rows - 1.0)) return false;
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    const float fx = static_cast<float>(x - ix), fy = static_cast<float>(y - iy);
    auto at = [&](const cv::Mat& m) {
      const float* r0 = m.ptr<float>(iy);
      const float* r1 = m.ptr<float>(iy + 1);
      return (r0[ix] * (1 - fx) + r0[ix + 1] * fx) * (1 - fy) + (r1[ix] * (1 - fx) + r1[ix + 1] * fx) * fy;
    };
    *value = at(image);
    if (dx) *dx = at(gx) / kx, *dy = at(gy) / ky;
    return true;
  }
};

// `roi` must lie in the frame. sigma: the blur, frame pixels.
Level make_level(const cv::Mat& gray, const cv::Rect& roi, double sigma) {
  Level level;
  level.x0 = roi.x;
  level.y0 = roi.y;
  cv::Mat region;
  gray(roi).convertTo(region, CV_32F);
  const double shrink = sigma > 2.4 ? sigma / 1.2 : 1.0;
  double level_sigma = sigma;
  if (shrink > 1.0) {
    const cv::Size size(std::max(4, static_cast<int>(std::lround(roi.width / shrink))),
                        std::max(4, static_cast<int>(std::lround(roi.height / shrink))));
    cv::resize(region, region, size, 0, 0, cv::INTER_AREA);
    level.kx = static_cast<double>(roi.width) / size.width;
    level.ky = static_cast<double>(roi.height) / size.height;
    // The area average is a box of kx pixels: a blur of about 0.29 kx.
    level_sigma = std::sqrt(std::max(0.25, sigma * sigma - std::pow(0.29 * level.kx, 2))) / level.kx;
  }
  if (level_sigma > 0.25)
    cv::GaussianBlur(region, level.image, cv::Size(0, 0), level_sigma, level_sigma, cv::BORDER_REPLICATE);
  else
    level.image = region;
  const cv::Mat kernel = (cv::Mat_<float>(1, 3) << -0.5f, 0.0f, 0.5f);
  cv::filter2D(level.image, level.gx, CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  cv::filter2D(level.image, level.gy, CV_32F, kernel.t(), cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  return level;
}

// Sheet point (u, v), units of W, to the frame: centre, scale (px per W)
// and rotation of the sheet's x axis (image angle, CCW as displayed).
struct Pose {
  double cx = 0.0, cy = 0.0, s = 0.0, theta = 0.0;  // theta in radians
};

// The pose's map, its rotation's sine and cosine taken once.
struct PoseMap {
  explicit PoseMap(const Pose& p) : cx(p.cx), cy(p.cy), a(p.s * std::cos(p.theta)), b(p.s * std::sin(p.theta)) {}
  Eigen::Vector2d at(double u, double v) const { return {cx + a * u - b * v, cy - (b * u + a * v)}; }
  double cx, cy, a, b;
};

// A point of the sheet with its inks blurred to the image's blur: the shares
// of white and of dark grey (the rest is black).
struct ModelPoint {
  double u, v, white, grey;
};

// A square grid over the sheet, `spacing` apart, `margin` inside its edges
// (the blur reaches the unknown ground beyond them), each ink averaged over a
// Gaussian of sigma (units of W) on 5 x 5 taps.
std::vector<ModelPoint> model_points(double spacing, double margin, double sigma) {
  std::vector<ModelPoint> points;
  const int n = std::max(2, static_cast<int>(std::floor((1.0 - 2.0 * margin) / spacing)) + 1);
  const double first = -0.5 * (n - 1) * spacing;
  const double tap = 0.8 * sigma;
  double weights[5], total = 0.0;
  for (int k = 0; k < 5; ++k) total += weights[k] = std::exp(-0.5 * (k - 2) * (k - 2) * 0.64);
  for (double& w : weights) w /= total;
  points.reserve(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      ModelPoint p{first + i * spacing, first + j * spacing, 0.0, 0.0};
      for (int b = 0; b < 5; ++b)
        for (int a = 0; a < 5; ++a) {
          const double x = std::clamp(p.u + (a - 2) * tap, -0.5, 0.5), y = std::clamp(p.v + (b - 2) * tap, -0.5, 0.5);
          const MarkerInk ink = annotations::marker_ink(x, y);
          const double w = weights[a] * weights[b];
          if (ink == MarkerInk::kWhite) p.white += w;
          if (ink == MarkerInk::kDarkGrey) p.grey += w;
        }
      points.push_back(p);
    }
  return points;
}

// Gray = k0 + k1 white + k2 grey, by least squares over the valid samples
// (k2 held near the ink's share when no grey corner is sampled).
Eigen::Vector3d fit_inks(const std::vector<ModelPoint>& points, const std::vector<double>& values,
                         const std::vector<char>& valid) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double count = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d x(1.0, points[i].white, points[i].grey);
    A += x * x.transpose();
    b += values[i] * x;
    count += 1.0;
  }
  // A weak prior: dark grey (0.18) sits at a sixth of the way from black
  // (0.04) to white (0.85) in reflectance.
  const double ridge = 1e-3 * std::max(1.0, count);
  A(2, 2) += ridge;
  A(2, 1) -= ridge / 6.0;
  A(1, 2) -= ridge / 6.0;
  A(1, 1) += ridge / 36.0;
  return A.ldlt().solve(b);
}

struct FitState {
  Pose pose;
  Eigen::Vector3d inks = Eigen::Vector3d::Zero();
  double robust_sigma = 0.0;
  double ssd = 0.0;
  int valid = 0;
};

// Samples the level at the pose; fits the inks; the residuals' SSD (each
// clipped at 3 robust sigmas so that a cover or a shadow cannot dominate).
FitState evaluate(const Level& level, const std::vector<ModelPoint>& points, const Pose& pose) {
  FitState state;
  state.pose = pose;
  const PoseMap map(pose);
  std::vector<double> values(points.size());
  std::vector<char> valid(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d x = map.at(points[i].u, points[i].v);
    valid[i] = level.sample(x.x(), x.y(), &values[i]);
    state.valid += valid[i];
  }
  if (state.valid < 16) return state;
  state.inks = fit_inks(points, values, valid);
  std::vector<double> residuals;
  residuals.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    if (valid[i])
      residuals.push_back(values[i] - (state.inks(0) + state.inks(1) * points[i].white + state.inks(2) * points[i].grey));
  std::vector<double> magnitudes(residuals.size());
  for (size_t i = 0; i < residuals.size(); ++i) magnitudes[i] = std::abs(residuals[i]);
  std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2, magnitudes.end());
  state.robust_sigma = std::max(0.5, 1.4826 * magnitudes[magnitudes.size() / 2]);
  for (double r : residuals) state.ssd += std::min(r * r, 9.0 * state.robust_sigma * state.robust_sigma);
  state.ssd /= residuals.size();
  return state;
}

// Gauss-Newton on centre, scale and rotation with Huber weights; the inks
// are solved linearly at every step.
FitState refine(const Level& level, const std::vector<ModelPoint>& points, Pose pose, int iterations) {
  const size_t n = points.size();
  std::vector<double> values(n), gx(n), gy(n);
  std::vector<char> valid(n);
  Eigen::Vector3d inks = Eigen::Vector3d::Zero();
  for (int it = 0; it < iterations; ++it) {
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
    const PoseMap map(pose);
    int count = 0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d x = map.at(points[i].u, points[i].v);
      valid[i] = level.sample(x.x(), x.y(), &values[i], &gx[i], &gy[i]);
      count += valid[i];
    }
    if (count < static_cast<int>(0.5 * n) || count < 16) break;
    inks = fit_inks(points, values, valid);
    std::vector<double> residuals(n, 0.0), magnitudes;
    magnitudes.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      if (!valid[i]) continue;
      residuals[i] = values[i] - (inks(0) + inks(1) * points[i].white + inks(2) * points[i].grey);
      magnitudes.push_back(std::abs(residuals[i]));
    }
    std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2, magnitudes.end());
    const double sigma = std::max(0.5, 1.4826 * magnitudes[magnitudes.size() / 2]);
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (size_t i = 0; i < n; ++i) {
      if (!valid[i]) continue;
      const double a = std::abs(residuals[i]) / (1.5 * sigma);
      const double w = a <= 1.0 ? 1.0 : 1.0 / a;  // Huber
      const double u = points[i].u, v = points[i].v;
      const double dxs = c * u - sn * v, dys = -(sn * u + c * v);
      const Eigen::Vector4d J(gx[i], gy[i], gx[i] * dxs + gy[i] * dys,
                              pose.s * (gx[i] * (-sn * u - c * v) + gy[i] * (-(c * u - sn * v))));
      H += w * J * J.transpose();
      g += w * residuals[i] * J;
    }
    H.diagonal() *= 1.0 + 1e-3;  // Levenberg-Marquardt damping
    const Eigen::Vector4d step = -H.ldlt().solve(g);
    if (!step.allFinite()) break;
    // At most a tenth of the sheet or 6 degrees per step.
    const double limit = 0.1 * pose.s;
    pose.cx += std::clamp(step(0), -limit, limit);
    pose.cy += std::clamp(step(1), -limit, limit);
    pose.s += std::clamp(step(2), -limit, limit);
    pose.theta += std::clamp(step(3), -6.0 * kDeg, 6.0 * kDeg);
    if (std::hypot(step(0), step(1)) < 0.01 && std::abs(step(2)) < 0.01 && std::abs(step(3)) < 0.01 * kDeg) break;
  }
  return evaluate(level, points, pose);
}

// The rotation-free radial profile of the pattern (angular means, the wedge
// taking an eighth of each zone): bright centre disc, dark ring, bright
// outer disc. The score is the contrast of the frame's angular means on the
// bright radii against the dark ones: off centre, or at the wrong scale,
// samples fall into the other zones and the contrast drops.
// `fine` takes 16 angles per radius, else 8 (every other one).
double radial_score(const Level& level, double cx, double cy, double s, bool fine) {
  static constexpr double kBright[] = {0.03, 0.06, 0.32, 0.36, 0.40, 0.44};
  static constexpr double kDark[] = {0.13, 0.16, 0.19, 0.22, 0.25};
  constexpr int kAngles = 16;
  static const auto directions = [] {  // between the spokes
    std::array<std::array<double, 2>, kAngles> d;
    for (int j = 0; j < kAngles; ++j) {
      const double a = (j + 0.5) * 2.0 * kPi / kAngles;
      d[j] = {std::cos(a), std::sin(a)};
    }
    return d;
  }();
  const int stride = fine ? 1 : 2;
  // Samples off the frame are left out (a near sheet leaves the frame), but
  // each circle needs most of its samples.
  auto ring_mean = [&](double radius, double* mean) {
    double sum = 0.0;
    int count = 0;
    for (int j = 0; j < kAngles; j += stride) {
      double value = 0.0;
      if (!level.sample(cx + radius * s * directions[j][0], cy - radius * s * directions[j][1], &value)) continue;
      sum += value;
      ++count;
    }
    if (2 * count * stride < kAngles) return false;
    *mean = sum / count;
    return true;
  };
  double bright = 0.0, dark = 0.0, m = 0.0;
  for (double r : kBright) {
    if (!ring_mean(r, &m)) return -1e30;
    bright += m / std::size(kBright);
  }
  for (double r : kDark) {
    if (!ring_mean(r, &m)) return -1e30;
    dark += m / std::size(kDark);
  }
  return bright - dark;
}

// Step 1 of the fit: around the box centre, the centre and sheet width whose
// radial profile has the best contrast on a 7 x 7 grid at 5 or more scales
// (widths from smallest_ratio of the box's shorter side to its longer side),
// refined on a grid a quarter as coarse where that contrast reaches
// `min_contrast`; returns the first grid's best contrast.
double search_centre_scale(const Level& search, const std::array<double, 4>& box, double min_contrast,
                           double smallest_ratio, Pose* pose) {
  const double bw = box[2] - box[0], bh = box[3] - box[1];
  const double side = 0.5 * (bw + bh);
  const double bcx = 0.5 * (box[0] + box[2]), bcy = 0.5 * (box[1] + box[3]);
  double best = -1e30;
  // Sheet widths from smallest_ratio of the box's shorter side (a square
  // sheet turned by 45 degrees fills 1.41 of its width) to its longer side:
  // the network's box can be far off in one direction (30 px tall for a
  // 14 px marker).
  const double smallest = smallest_ratio * std::min(bw, bh), largest = 1.02 * std::max(bw, bh);
  const int scales = std::max(5, static_cast<int>(std::ceil(std::log(largest / smallest) / std::log(1.1))) + 1);
  for (int k = 0; k < scales; ++k) {
    const double width = smallest * std::pow(largest / smallest, k / (scales - 1.0));
    for (int j = -3; j <= 3; ++j)
      for (int i = -3; i <= 3; ++i) {
        const double cx = bcx + 0.08 * i * side, cy = bcy + 0.08 * j * side;
        const double score = radial_score(search, cx, cy, width, false);
        if (score > best) best = score, pose->cx = cx, pose->cy = cy, pose->s = width;
      }
  }
  if (!(best >= min_contrast)) return best;
  // A finer grid around the best: a quarter of the step, and the scale.
  const Pose around = *pose;
  const double coarse_best = best;
  best = -1e30;
  for (double scale : {0.96, 1.0, 1.04})
    for (int j = -3; j <= 3; ++j)
      for (int i = -3; i <= 3; ++i) {
        const double cx = around.cx + 0.02 * i * side, cy = around.cy + 0.02 * j * side;
        const double score = radial_score(search, cx, cy, scale * around.s, true);
        if (score > best) best = score, pose->cx = cx, pose->cy = cy, pose->s = scale * around.s;
      }
  return coarse_best;
}

// The wedge: on the ring it is bright, on the outer disc dark; the profile
// ring minus disc, summed over 45 degrees, peaks at the wedge's middle.
double wedge_rotation(const Level& level, double cx, double cy, double s) {
  constexpr int kSamples = 360;
  std::vector<double> profile(kSamples, 0.0);
  std::vector<char> on_frame(kSamples, 0);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double a = i * kDeg;
    double ring = 0.0, disc = 0.0;
    if (level.sample(cx + 0.19 * s * std::cos(a), cy - 0.19 * s * std::sin(a), &ring) &&
        level.sample(cx + 0.39 * s * std::cos(a), cy - 0.39 * s * std::sin(a), &disc)) {
      profile[i] = ring - disc;
      on_frame[i] = 1;
      sum += profile[i];
      ++count;
    }
  }
  // Off the frame (a near sheet cut by its edge): the profile's mean, which
  // favours no angle.
  for (int i = 0; i < kSamples; ++i)
    if (!on_frame[i]) profile[i] = count ? sum / count : 0.0;
  double window = 0.0;
  for (int i = 0; i < 45; ++i) window += profile[i];
  double best = window;
  int best_start = 0;
  for (int i = 1; i < kSamples; ++i) {
    window += profile[(i + 44) % kSamples] - profile[i - 1];
    if (window > best) best = window, best_start = i;
  }
  return (best_start + 22.0 - MarkerGeometry::kDirectionDeg) * kDeg;
}

double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  return a < 0.0 ? a + 360.0 : a;
}

double search_sigma_px(double side) { return std::max(0.8, 0.06 * side); }

}  // namespace

cv::Rect marker_fit_region(const std::array<double, 4>& box, const cv::Size& frame) {
  // The search reaches a quarter of the box from its centre, the pattern's
  // corners 0.72 of it beyond, and the blur three sigmas further.
  const double side = 0.5 * ((box[2] - box[0]) + (box[3] - box[1]));
  const double half = 1.0 * side + 3.0 * search_sigma_px(side) + 3.0;
  const double cx = 0.5 * (box[0] + box[2]), cy = 0.5 * (box[1] + box[3]);
  if (!(std::isfinite(half) && std::isfinite(cx) && std::isfinite(cy)) || std::abs(cx) > 1e6 || std::abs(cy) > 1e6 ||
      half > 1e6)
    return {};
  return cv::Rect(static_cast<int>(std::floor(cx - half)), static_cast<int>(std::floor(cy - half)),
                  static_cast<int>(std::ceil(2 * half)) + 1, static_cast<int>(std::ceil(2 * half)) + 1) &
         cv::Rect(0, 0, frame.width, frame.height);
}

MarkerFit fit_marker(const cv::Mat& gray, const std::array<double, 4>& box, const MarkerFitOptions& options) {
  MarkerFit result;
  const double bw = box[2] - box[0], bh = box[3] - box[1];
  const double side = 0.5 * (bw + bh);
  if (gray.empty() || gray.type() != CV_8U || !(std::min(bw, bh) >= options.min_box_px)) return result;
  const double bcx = 0.5 * (box[0] + box[2]), bcy = 0.5 * (box[1] + box[3]);

  // Blur levels, px: the search's, the coarse fit's and the fine fit's.
  const double sigma_search = search_sigma_px(side);
  const cv::Rect roi = marker_fit_region(box, gray.size());
  if (roi.width < 8 || roi.height < 8) return result;
  // 1. Centre and scale: the best radial match around the box centre.
  const Level search = make_level(gray, roi, sigma_search);
  Pose pose;
  if (!(search_centre_scale(search, box, options.min_contrast / 2, 0.7, &pose) >= options.min_contrast / 2)) return result;

  // 2. Rotation from the wedge, 3. the fit, coarse then fine.
  const double sigma_coarse = std::max(0.7, 0.03 * pose.s);
  const Level coarse = make_level(gray, roi, sigma_coarse);
  pose.theta = wedge_rotation(coarse, pose.cx, pose.cy, pose.s);
  auto points_for = [&](double sigma_px, double spacing_px) {
    const double blur = std::hypot(sigma_px, kImageBlurPx) / pose.s;  // units of W
    return model_points(spacing_px / pose.s, std::max(0.01, 2.5 * blur), blur);
  };
  const double coarse_spacing = std::max(1.0, pose.s / 32.0);
  FitState fit = refine(coarse, points_for(sigma_coarse, coarse_spacing), pose, options.iterations);
  const double fine_spacing = std::max(1.0, fit.pose.s / 40.0);
  const double sigma_fine = std::max(0.6, 0.45 * fine_spacing);
  // The fine level covers the fitted sheet only: its corners (0.71 W from
  // the centre) and the blur's reach.
  const double reach = 0.75 * fit.pose.s + 3.0 * sigma_fine + 4.0;
  const cv::Rect fine_roi = cv::Rect(static_cast<int>(std::floor(fit.pose.cx - reach)),
                                     static_cast<int>(std::floor(fit.pose.cy - reach)),
                                     static_cast<int>(std::ceil(2 * reach)) + 1, static_cast<int>(std::ceil(2 * reach)) + 1) &
                            roi;
  if (fine_roi.width < 8 || fine_roi.height < 8) return result;
  const Level fine = make_level(gray, fine_roi, sigma_fine);
  std::vector<ModelPoint> points = points_for(sigma_fine, fine_spacing);
  fit = refine(fine, points, fit.pose, options.iterations);
  if (fit.valid < 16) return result;

  // 4. The pattern turned by each other multiple of 45 degrees. Should one fit
  // better, the wedge was taken at the wrong place: fit again from there.
  auto turned = [&](const FitState& f, int k) {
    Pose p = f.pose;
    p.theta += k * 45.0 * kDeg;
    return evaluate(fine, points, p);
  };
  double second = 1e300;
  int best_turn = 0;
  for (int k = 1; k < 8; ++k) {
    const FitState t = turned(fit, k);
    if (t.valid < fit.valid / 2) continue;
    if (t.ssd < fit.ssd && t.ssd < second) best_turn = k;
    second = std::min(second, t.ssd);
  }
  if (best_turn != 0) {
    Pose p = fit.pose;
    p.theta += best_turn * 45.0 * kDeg;
    fit = refine(fine, points, p, options.iterations);
    second = 1e300;
    for (int k = 1; k < 8; ++k) {
      const FitState t = turned(fit, k);
      if (t.valid >= fit.valid / 2) second = std::min(second, t.ssd);
    }
  }

  result.center_px = {fit.pose.cx, fit.pose.cy};
  result.width_px = fit.pose.s;
  result.rotation_deg = wrap_deg(fit.pose.theta / kDeg);
  result.contrast = fit.inks(1);
  result.relative_residual = std::sqrt(fit.ssd) / std::max(1e-9, std::abs(fit.inks(1)));
  result.direction_confidence = second < 1e300 ? std::clamp(1.0 - fit.ssd / second, 0.0, 1.0) : 0.0;
  const bool plausible = std::hypot(fit.pose.cx - bcx, fit.pose.cy - bcy) <= 0.4 * side &&
                         fit.pose.s >= 0.45 * std::min(bw, bh) && fit.pose.s <= 1.4 * std::max(bw, bh);
  result.found = plausible && result.contrast >= options.min_contrast &&
                 result.relative_residual <= options.max_relative_residual;
  if (result.found && result.direction_confidence >= options.min_direction_confidence)
    result.direction_deg = wrap_deg(result.rotation_deg + MarkerGeometry::kDirectionDeg);
  return result;
}

WedgeProfile wedge_profile(const cv::Mat& gray, const std::array<double, 4>& box) {
  WedgeProfile result;
  const double bw = box[2] - box[0], bh = box[3] - box[1];
  if (gray.empty() || gray.type() != CV_8U || !(std::min(bw, bh) >= 4.0)) return result;
  const cv::Rect roi = marker_fit_region(box, gray.size());
  if (roi.width < 8 || roi.height < 8) return result;
  constexpr double kMinContrast = 3.0;  // gray levels
  Pose pose;
  const Level search = make_level(gray, roi, search_sigma_px(0.5 * (bw + bh)));
  // Down to half the box: a far marker's network box is often larger than the
  // sheet turned in it.
  if (!(search_centre_scale(search, box, kMinContrast, 0.5, &pose) >= kMinContrast)) return result;
  const Level level = make_level(gray, roi, std::max(0.6, 0.04 * pose.s));
  static constexpr double kRing[] = {0.15, 0.19, 0.23};
  static constexpr double kDisc[] = {0.34, 0.39, 0.44};
  constexpr int kPerBin = 4;
  for (int b = 0; b < kWedgeBins; ++b) {
    double ring_sum = 0.0, disc_sum = 0.0;
    for (int k = 0; k < kPerBin; ++k) {
      const double a = (b + (k + 0.5) / kPerBin) * 2.0 * kPi / kWedgeBins;
      const double ca = std::cos(a), sa = std::sin(a);
      for (int r = 0; r < 3; ++r) {
        double ring = 0.0, disc = 0.0;
        if (!level.sample(pose.cx + kRing[r] * pose.s * ca, pose.cy - kRing[r] * pose.s * sa, &ring) ||
            !level.sample(pose.cx + kDisc[r] * pose.s * ca, pose.cy - kDisc[r] * pose.s * sa, &disc))
          return result;  // off the frame
        ring_sum += ring;
        disc_sum += disc;
      }
    }
    result.ring[b] = ring_sum / (3 * kPerBin);
    result.disc[b] = disc_sum / (3 * kPerBin);
  }
  auto median = [](std::array<double, kWedgeBins> v) {
    std::nth_element(v.begin(), v.begin() + kWedgeBins / 2, v.end());
    return v[kWedgeBins / 2];
  };
  result.contrast = median(result.disc) - median(result.ring);
  if (!(result.contrast >= kMinContrast)) return result;
  result.center_px = {pose.cx, pose.cy};
  result.width_px = pose.s;
  result.valid = true;
  return result;
}

WedgeStrength wedge_strength(const WedgeProfile& profile) {
  constexpr int kWindow = kWedgeBins / 8;  // 45 degrees
  constexpr int kRest = kWedgeBins - kWindow;
  WedgeStrength best;
  if (!(profile.contrast > 0.0)) return best;
  double ring_total = 0.0, disc_total = 0.0;
  for (int b = 0; b < kWedgeBins; ++b) ring_total += profile.ring[b], disc_total += profile.disc[b];
  double best_turn = -1e30;
  int best_start = 0;
  for (int start = 0; start < kWedgeBins; ++start) {
    double ring = 0.0, disc = 0.0;
    for (int k = 0; k < kWindow; ++k) ring += profile.ring[(start + k) % kWedgeBins], disc += profile.disc[(start + k) % kWedgeBins];
    const double rise = (ring / kWindow - (ring_total - ring) / kRest) / profile.contrast;
    const double fall = ((disc_total - disc) / kRest - disc / kWindow) / profile.contrast;
    if (rise + fall > best_turn) best_turn = rise + fall, best_start = start, best.ring_rise = rise, best.disc_fall = fall;
  }
  // The other sectors' scatter about their means, ring and disc apart.
  auto scatter = [&](const std::array<double, kWedgeBins>& v) {
    double sum = 0.0, squares = 0.0;
    for (int b = 0; b < kWedgeBins; ++b)
      if ((b - best_start + kWedgeBins) % kWedgeBins >= kWindow) sum += v[b], squares += v[b] * v[b];
    const double mean = sum / kRest;
    return std::sqrt(std::max(0.0, squares / kRest - mean * mean) * kRest / (kRest - 1.0)) / profile.contrast;
  };
  const double spread = std::sqrt(1.0 / kWindow + 1.0 / kRest);
  best.ring_z = best.ring_rise / std::max(1e-6, scatter(profile.ring) * spread);
  best.disc_z = best.disc_fall / std::max(1e-6, scatter(profile.disc) * spread);
  best.z = std::min(best.ring_z, best.disc_z);
  best.direction_deg = wrap_deg((best_start + 0.5 * kWindow) * 360.0 / kWedgeBins);
  return best;
}

}  // namespace ldy::tracker
