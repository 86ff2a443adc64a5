#include "tracker/baseline_trackers.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>

namespace ldy::tracker {

namespace {

cv::Rect2d to_rect(const std::array<double, 4>& b) {
  // Pixel-centre box to OpenCV's pixel-edge rectangle.
  return cv::Rect2d(b[0] + 0.5, b[1] + 0.5, std::max(1.0, b[2] - b[0]), std::max(1.0, b[3] - b[1]));
}

std::array<double, 4> from_rect(const cv::Rect2d& r) {
  return {r.x - 0.5, r.y - 0.5, r.x + r.width - 0.5, r.y + r.height - 0.5};
}

class ModernTracker : public BoxTracker {
 public:
  explicit ModernTracker(std::function<cv::Ptr<cv::Tracker>()> make) : make_(std::move(make)) {}
  void start(const cv::Mat& bgr, const std::array<double, 4>& box) override {
    tracker_ = make_();  // a fresh tracker for every sequence
    tracker_->init(bgr, cv::Rect(to_rect(box)));
  }
  std::optional<std::array<double, 4>> update(const cv::Mat& bgr) override {
    cv::Rect r;
    if (!tracker_ || !tracker_->update(bgr, r) || r.area() <= 0) return std::nullopt;
    return from_rect(r);
  }

 private:
  std::function<cv::Ptr<cv::Tracker>()> make_;
  cv::Ptr<cv::Tracker> tracker_;
};

class LegacyTracker : public BoxTracker {
 public:
  explicit LegacyTracker(std::function<cv::Ptr<cv::legacy::Tracker>()> make) : make_(std::move(make)) {}
  void start(const cv::Mat& bgr, const std::array<double, 4>& box) override {
    tracker_ = make_();  // a legacy tracker cannot be re-initialised
    tracker_->init(bgr, to_rect(box));
  }
  std::optional<std::array<double, 4>> update(const cv::Mat& bgr) override {
    cv::Rect2d r;
    if (!tracker_ || !tracker_->update(bgr, r) || !(r.area() > 0)) return std::nullopt;
    return from_rect(r);
  }

 private:
  std::function<cv::Ptr<cv::legacy::Tracker>()> make_;
  cv::Ptr<cv::legacy::Tracker> tracker_;
};

class AdaptiveTemplateMatcher : public BoxTracker {
 public:
  void start(const cv::Mat& bgr, const std::array<double, 4>& box) override {
    cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
    box_ = to_rect(box) & cv::Rect2d(0, 0, bgr.cols, bgr.rows);
    gray_(cv::Rect(box_)).convertTo(template_, CV_32F);
  }
  std::optional<std::array<double, 4>> update(const cv::Mat& bgr) override {
    if (template_.empty()) return std::nullopt;
    cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
    cv::Mat image;
    gray_.convertTo(image, CV_32F);
    const cv::Rect2d frame(0, 0, bgr.cols, bgr.rows);
    double best_score = -2.0;
    cv::Rect2d best_box;
    for (double scale : {0.95, 1.0, 1.06}) {
      const cv::Size size(std::max(4, static_cast<int>(std::lround(box_.width * scale))),
                          std::max(4, static_cast<int>(std::lround(box_.height * scale))));
      const cv::Point2d centre(box_.x + box_.width / 2, box_.y + box_.height / 2);
      // Search a window of twice the box around the last position.
      const cv::Rect search = cv::Rect(cv::Rect2d(centre.x - size.width, centre.y - size.height, 2.0 * size.width,
                                                  2.0 * size.height) &
                                       frame);
      if (search.width <= size.width || search.height <= size.height) continue;
      cv::Mat templ, score;
      cv::resize(template_, templ, size, 0, 0, cv::INTER_AREA);
      cv::matchTemplate(image(search), templ, score, cv::TM_CCOEFF_NORMED);
      double max_value;
      cv::Point max_at;
      cv::minMaxLoc(score, nullptr, &max_value, nullptr, &max_at);
      if (max_value > best_score)
        best_score = max_value, best_box = cv::Rect2d(search.x + max_at.x, search.y + max_at.y, size.width, size.height);
    }
    if (best_score < kMinScore) return std::nullopt;
    box_ = best_box;
    if (best_score > kUpdateScore) {
      cv::Mat patch;
      image(cv::Rect(box_) & cv::Rect(0, 0, bgr.cols, bgr.rows)).copyTo(patch);
      if (patch.size() == cv::Rect(box_).size()) {
        cv::resize(template_, template_, patch.size(), 0, 0, cv::INTER_AREA);
        template_ = (1.0 - kLearningRate) * template_ + kLearningRate * patch;
      }
    }
    return from_rect(box_);
  }

 private:
  static constexpr double kMinScore = 0.3;      // below: lost
  static constexpr double kUpdateScore = 0.6;   // above: the template adapts
  static constexpr double kLearningRate = 0.3;
  cv::Mat gray_, template_;
  cv::Rect2d box_;
};

}  // namespace

std::unique_ptr<BoxTracker> make_box_tracker(const std::string& name) {
  if (name == "kcf") return std::make_unique<ModernTracker>([] { return cv::TrackerKCF::create(); });
  if (name == "csrt") return std::make_unique<ModernTracker>([] { return cv::TrackerCSRT::create(); });
  if (name == "mil") return std::make_unique<ModernTracker>([] { return cv::TrackerMIL::create(); });
  // TLD as OpenCV 4.6 ships it: its Params have no fields, so its median-flow
  // step keeps the defaults that fail on smooth 1280 x 720 ground (below).
  if (name == "tld") return std::make_unique<LegacyTracker>([] { return cv::legacy::TrackerTLD::create(); });
  if (name == "medianflow")
    return std::make_unique<LegacyTracker>([] {
      // OpenCV's defaults (a 3 x 3 Lucas-Kanade window over 6 pyramid levels)
      // lose every point on smooth ground in a 1280 x 720 frame on the first
      // update; an 11 x 11 window over 4 levels follows it.
      cv::legacy::TrackerMedianFlow::Params params;
      params.winSize = cv::Size(11, 11);
      params.maxLevel = 3;
      return cv::legacy::TrackerMedianFlow::create(params);
    });
  if (name == "atm") return std::make_unique<AdaptiveTemplateMatcher>();
  throw std::invalid_argument("unknown box tracker '" + name + "'");
}

}  // namespace ldy::tracker
