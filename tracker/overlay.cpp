#include "tracker/overlay.h"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

void draw_overlay(cv::Mat& bgr, const TrackResult& result) {
  const cv::Scalar colour = result.state == TrackState::kDetected ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 200, 255);
  char text[96];
  if (result.bbox_px && result.center_px) {
    const auto& b = *result.bbox_px;
    const auto& c = *result.center_px;
    cv::rectangle(bgr, cv::Point2d(b[0], b[1]), cv::Point2d(b[2], b[3]), colour, 2);
    cv::circle(bgr, cv::Point2d(c[0], c[1]), 4, cv::Scalar(0, 0, 255), cv::FILLED);
    if (result.direction_deg) {
      const double length = std::max(30.0, 0.6 * (b[2] - b[0]));
      const double a = *result.direction_deg * M_PI / 180.0;
      cv::arrowedLine(bgr, cv::Point2d(c[0], c[1]), cv::Point2d(c[0] + length * std::cos(a), c[1] - length * std::sin(a)),
                      cv::Scalar(255, 0, 255), 2, cv::LINE_AA, 0, 0.2);
    }
    std::snprintf(text, sizeof text, "%s %.2f", to_string(result.state), result.confidence);
    cv::putText(bgr, text, cv::Point2d(b[0], std::max(12.0, b[1] - 6)), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                cv::LINE_AA);
  }
  std::snprintf(text, sizeof text, "%s  %.1f ms", to_string(result.state), result.times.total_ms);
  cv::putText(bgr, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
}

}  // namespace ldy::tracker
