// The baselines the paper compares against, behind one interface, so that
// ldy track writes the same JSON lines for all of them:
//  - OpenCV 4.6 contrib trackers (Figure 19): kcf, csrt, mil, and the legacy
//    tld and medianflow;
//  - atm: adaptive template matching, the 2017 paper's method, as we read it:
//    normalised cross-correlation of the marker template over a window around
//    the last position at three scales (the marker grows as the drone
//    descends); the template follows the marker (blended with the matched
//    patch when the match is good), so it adapts to scale and light.
// Each starts from a given box (the first frame's ground truth) and reports
// boxes only: centre = box centre, direction unknown.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace ldy::tracker {

class BoxTracker {
 public:
  virtual ~BoxTracker() = default;
  virtual void start(const cv::Mat& bgr, const std::array<double, 4>& bbox_px) = 0;
  // The new box, or none when the method reports a failure.
  virtual std::optional<std::array<double, 4>> update(const cv::Mat& bgr) = 0;
};

// Names: kcf, csrt, mil, tld, medianflow, atm (the kBoxTracker methods of
// tracker/methods.h). Throws std::invalid_argument for another name.
std::unique_ptr<BoxTracker> make_box_tracker(const std::string& name);

}  // namespace ldy::tracker
