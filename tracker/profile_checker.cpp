#include "tracker/profile_checker.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

namespace {

constexpr double kPi = 3.14159265358979323846;

double bilinear(const cv::Mat& gray, double x, double y) {
  x = std::clamp(x, 0.0, gray.cols - 1.0);
  y = std::clamp(y, 0.0, gray.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), gray.cols - 2 < 0 ? 0 : gray.cols - 2);
  const int y0 = std::min(static_cast<int>(y), gray.rows - 2 < 0 ? 0 : gray.rows - 2);
  const int x1 = std::min(x0 + 1, gray.cols - 1), y1 = std::min(y0 + 1, gray.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int xx, int yy) { return static_cast<double>(gray.at<uint8_t>(yy, xx)); };
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

int odd_at_least_3(double value) {
  int v = std::max(3, static_cast<int>(std::lround(value)));
  return v % 2 ? v : v + 1;
}

// Kasa's algebraic circle fit: x^2 + y^2 + D x + E y + F = 0.
bool fit_circle(const std::vector<cv::Point2d>& points, double& cx, double& cy, double& r) {
  if (points.size() < 8) return false;
  cv::Mat A(static_cast<int>(points.size()), 3, CV_64F), b(static_cast<int>(points.size()), 1, CV_64F);
  for (int i = 0; i < A.rows; ++i) {
    A.at<double>(i, 0) = points[i].x;
    A.at<double>(i, 1) = points[i].y;
    A.at<double>(i, 2) = 1.0;
    b.at<double>(i, 0) = -(points[i].x * points[i].x + points[i].y * points[i].y);
  }
  cv::Mat solution;
  if (!cv::solve(A, b, solution, cv::DECOMP_SVD)) return false;
  cx = -solution.at<double>(0) / 2;
  cy = -solution.at<double>(1) / 2;
  const double rr = cx * cx + cy * cy - solution.at<double>(2);
  if (!(rr > 0)) return false;
  r = std::sqrt(rr);
  return true;
}

}  // namespace

ProfileArc circular_profile(const cv::Mat& gray, double cx, double cy, double radius, bool dark, int samples,
                            double min_run_deg) {
  std::vector<double> values(samples);
  double lo = 1e30, hi = -1e30;
  for (int i = 0; i < samples; ++i) {
    const double a = 2 * kPi * i / samples;
    values[i] = bilinear(gray, cx + radius * std::cos(a), cy - radius * std::sin(a));
    lo = std::min(lo, values[i]);
    hi = std::max(hi, values[i]);
  }
  ProfileArc arc;
  arc.contrast = hi - lo;
  const double threshold = 0.5 * (lo + hi);
  std::vector<bool> is_dark(samples);
  for (int i = 0; i < samples; ++i) is_dark[i] = values[i] < threshold;
  // Flip the shortest run below the minimum until none is left (or one run).
  const int min_samples = static_cast<int>(std::ceil(min_run_deg / 360.0 * samples));
  for (int guard = 0; min_samples > 1 && guard < samples; ++guard) {
    int shortest_start = -1, shortest = samples;
    for (int i = 0; i < samples; ++i) {
      if (is_dark[i] == is_dark[(i + samples - 1) % samples]) continue;  // not a run start
      int length = 1;
      while (length < samples && is_dark[(i + length) % samples] == is_dark[i]) ++length;
      if (length < shortest) shortest = length, shortest_start = i;
    }
    if (shortest_start < 0 || shortest >= min_samples) break;
    for (int k = 0; k < shortest; ++k) is_dark[(shortest_start + k) % samples] = !is_dark[(shortest_start + k) % samples];
  }
  int start = -1;
  for (int i = 0; i < samples; ++i)
    if (is_dark[i] != is_dark[(i + samples - 1) % samples]) {
      start = i;
      break;
    }
  const double step = 360.0 / samples;
  if (start < 0) {
    arc.runs = 1;
    arc.all_runs.push_back({is_dark[0], 0.0, 360.0});
    if (is_dark[0] == dark) arc.length_deg = 360.0;
    return arc;
  }
  int best_start = 0, best_length = 0;
  for (int i = 0; i < samples;) {
    const int run_start = start + i;
    const bool value = is_dark[run_start % samples];
    int length = 0;
    while (i < samples && is_dark[(start + i) % samples] == value) ++i, ++length;
    arc.all_runs.push_back({value, std::fmod(run_start * step, 360.0), length * step});
    if (value == dark && length > best_length) best_length = length, best_start = run_start;
  }
  arc.runs = static_cast<int>(arc.all_runs.size());
  arc.length_deg = best_length * step;
  arc.mid_deg = std::fmod((best_start + 0.5 * (best_length - 1)) * step + 360.0, 360.0);
  return arc;
}

ProfileResult profile_checker_v2(const cv::Mat& gray, const std::array<double, 4>& box,
                                 const ProfileCheckerV2Params& p) {
  ProfileResult result;
  const double box_w = box[2] - box[0], box_h = box[3] - box[1];
  if (!(box_w > p.min_box_px && box_h > p.min_box_px) || gray.empty()) return result;
  // The box with a margin, so the outer disc's edge is inside the crop.
  const double margin = p.crop_margin * std::max(box_w, box_h);
  const cv::Rect wanted(static_cast<int>(std::floor(box[0] - margin)), static_cast<int>(std::floor(box[1] - margin)),
                        static_cast<int>(std::ceil(box_w + 2 * margin)), static_cast<int>(std::ceil(box_h + 2 * margin)));
  const cv::Rect roi = wanted & cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.width < 8 || roi.height < 8) return result;
  const cv::Mat crop = gray(roi);

  // 1-2. Adaptive mean threshold, then opening and dilation.
  cv::Mat binary;
  cv::adaptiveThreshold(crop, binary, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY,
                        odd_at_least_3(box_w / p.threshold_block_divisor), p.threshold_offset);
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(odd_at_least_3(box_w / p.kernel_divisor),
                                                            odd_at_least_3(box_w / p.kernel_divisor)));
  cv::morphologyEx(binary, binary, cv::MORPH_OPEN, kernel);
  cv::dilate(binary, binary, kernel);

  // 3. The geometric centre: the largest white component is the outer disc
  // (joined across its dark spokes by the dilation); a robust circle fit to
  // its outer contour gives the centre and the disc radius (0.49 W).
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int i = 1; i < count; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > best_area) best_area = stats.at<int>(i, cv::CC_STAT_AREA), best = i;
  if (best < 0 || best_area < p.min_disc_area * box_w * box_h) return result;
  cv::Mat component = labels == best;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(component, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return result;
  const auto& outline = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return a.size() < b.size();
  });
  double cx = centroids.at<double>(best, 0), cy = centroids.at<double>(best, 1);
  double radius = 0.0;
  {
    std::vector<double> distances;
    for (const cv::Point& p : outline) distances.push_back(std::hypot(p.x - cx, p.y - cy));
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    radius = distances[distances.size() / 2];
  }
  // Outline points near the disc's edge; once the direction is known, not
  // those in the wedge's sector, where the edge is the white sheet corner.
  auto refit = [&](const std::optional<double>& wedge_deg) {
    for (int iteration = 0; iteration < p.refit_iterations; ++iteration) {
      std::vector<cv::Point2d> band;
      for (const cv::Point& q : outline) {
        const double d = std::hypot(q.x - cx, q.y - cy);
        if (!(d > p.edge_band_min * radius && d < p.edge_band_max * radius)) continue;
        if (wedge_deg) {
          const double angle = std::atan2(-(q.y - cy), q.x - cx) * 180.0 / kPi;
          double off = std::fmod(std::abs(angle - *wedge_deg), 360.0);
          if (std::min(off, 360.0 - off) < p.wedge_sector_deg) continue;
        }
        band.emplace_back(q.x, q.y);
      }
      double fx, fy, fr;
      if (!fit_circle(band, fx, fy, fr)) break;
      cx = fx, cy = fy, radius = fr;
    }
  };
  ProfileArc arc;
  for (int pass = 0; pass < 2; ++pass) {
    std::optional<double> wedge;
    if (pass == 1) {
      if (!(arc.length_deg > p.min_wedge_deg && arc.length_deg < p.max_wedge_deg)) break;
      wedge = arc.mid_deg;
    }
    refit(wedge);
    if (!(radius > p.min_radius_of_box * std::min(box_w, box_h) && radius < p.max_radius_of_box * std::max(box_w, box_h)))
      return result;
    result.center_px = {roi.x + cx, roi.y + cy};
    result.marker_width_px = radius / p.disc_radius_w;
    // 4-6. The direction: the black arc of the profile at 0.4 W.
    arc = circular_profile(gray, result.center_px[0], result.center_px[1], p.profile_radius_w * result.marker_width_px,
                           true);
  }
  result.found = true;
  result.sub_profiles = arc.runs;
  // The wedge spans 45 degrees; the spokes are far shorter arcs.
  if (arc.contrast > p.min_contrast && arc.length_deg > p.min_wedge_deg && arc.length_deg < p.max_wedge_deg) {
    result.direction_deg = arc.mid_deg;
    result.direction_confidence =
        std::clamp(1.0 - std::abs(arc.length_deg - p.wedge_deg) / p.confidence_span_deg, 0.0, 1.0);
  }
  return result;
}

ProfileResult profile_checker_v1(const cv::Mat& gray, const std::array<double, 4>& box,
                                 const ProfileCheckerV1Params& p) {
  ProfileResult result;
  const double box_w = box[2] - box[0], box_h = box[3] - box[1];
  if (!(box_w > p.min_box_px && box_h > p.min_box_px) || gray.empty()) return result;
  const double size = 0.5 * (box_w + box_h);
  const double radius = p.radius_of_box * size;  // inside the black ring for any yaw
  const double bx = 0.5 * (box[0] + box[2]), by = 0.5 * (box[1] + box[3]);
  // Candidates on a grid around the box centre; keep the one whose profile
  // splits into 14 sub-profiles with the most even black sub-profiles.
  const int steps = p.grid_steps;
  const double reach = p.reach_of_box * size;
  double best_score = -1e30;
  for (int j = -steps; j <= steps; ++j) {
    for (int i = -steps; i <= steps; ++i) {
      const double cx = bx + reach * i / steps, cy = by + reach * j / steps;
      const ProfileArc arc = circular_profile(gray, cx, cy, radius, false, p.samples, p.min_sub_profile_deg);
      if (arc.runs != p.sub_profiles || arc.contrast < p.min_contrast) continue;
      // 7 black sub-profiles of about 40 degrees, 6 spokes and the wedge.
      double sum = 0.0, sum2 = 0.0;
      int n = 0, spokes = 0, wedges = 0;
      for (const ProfileRun& run : arc.all_runs) {
        if (run.dark) {
          sum += run.length_deg, sum2 += run.length_deg * run.length_deg, ++n;
        } else if (run.length_deg < p.max_spoke_deg) {
          ++spokes;
        } else if (run.length_deg < p.max_wedge_deg) {
          ++wedges;
        }
      }
      const double mean = sum / n;
      const double spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
      if (spokes != p.spokes || wedges != 1 || spread > p.max_spread_deg) continue;
      const double score = -spread - p.distance_weight * std::hypot(i, j);
      if (score > best_score) {
        best_score = score;
        result.found = true;
        result.center_px = {cx, cy};
        result.sub_profiles = arc.runs;
        result.direction_deg = arc.mid_deg;
        result.direction_confidence = std::clamp(1.0 - spread / p.confidence_span_deg, 0.0, 1.0);
      }
    }
  }
  result.marker_width_px = size;
  if (!result.found) {
    result.center_px = {bx, by};
    result.sub_profiles = circular_profile(gray, bx, by, radius, false, p.samples, p.min_sub_profile_deg).runs;
  }
  return result;
}

}  // namespace ldy::tracker
