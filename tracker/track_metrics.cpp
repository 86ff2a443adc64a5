#include "tracker/track_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "tracker/yolo_decode.h"

namespace ldy::tracker {

namespace {

double mean(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

double TrackSummary::mean_center_error_px() const { return mean(center_errors_px); }
double TrackSummary::median_center_error_px() const { return median(center_errors_px); }
double TrackSummary::mean_direction_error_deg() const { return mean(direction_errors_deg); }
double TrackSummary::median_direction_error_deg() const { return median(direction_errors_deg); }

double wrapped_angle_difference_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

void accumulate(TrackSummary& s, const annotations::FrameRecord& truth,
                const std::optional<std::array<double, 2>>& center_px, const std::optional<double>& direction_deg,
                const std::optional<std::array<double, 4>>& bbox_px, double frame_ms) {
  ++s.frames;
  s.total_ms += frame_ms;
  const bool visible = truth.bbox_px.has_value() && truth.visible_fraction > 0.0;
  if (!visible) {
    if (bbox_px) ++s.false_outputs;
    return;
  }
  ++s.marker_frames;
  if (bbox_px && box_iou(*bbox_px, *truth.bbox_px) >= 0.5) ++s.found;
  if (center_px && truth.center_px)
    s.center_errors_px.push_back(
        std::hypot((*center_px)[0] - (*truth.center_px)[0], (*center_px)[1] - (*truth.center_px)[1]));
  if (center_px && truth.direction_deg) {
    ++s.direction_asked;
    if (direction_deg) s.direction_errors_deg.push_back(wrapped_angle_difference_deg(*direction_deg, *truth.direction_deg));
  }
}

}  // namespace ldy::tracker
