// The fiducial markers users pick instead of the landing marker, as ldy
// track methods: AprilTag 36h11 (libapriltag, quad_decimate 1, the setting
// that reaches farthest) and OpenCV ArUco (DICT_4X4_50, default parameters).
// Each frame is searched on its own; the output box is the detected black
// square scaled to the whole sheet (the ground truth's box), the centre is
// the tag's centre.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace ldy::tracker {

struct FiducialDetection {
  std::array<double, 2> center_px{};
  std::array<double, 4> bbox_px{};
};

class FiducialDetector {
 public:
  virtual ~FiducialDetector() = default;
  // The tag with `id`, if found (OpenCV pixel centres).
  virtual std::optional<FiducialDetection> detect(const cv::Mat& bgr, int id) = 0;
};

// apriltag or aruco (the kFiducial methods of tracker/methods.h).
std::unique_ptr<FiducialDetector> make_fiducial_detector(const std::string& name, int threads);

}  // namespace ldy::tracker
