// lightDenseYOLO inference from an exported ONNX file in OpenCV DNN: the
// tracker's only runtime. No libtorch type appears here.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tracker/network_spec.h"

namespace ldy::tracker {

// A detection in image pixels (OpenCV pixel centres, like bbox_px).
struct ImageDetection {
  std::array<double, 4> bbox_px{};
  double confidence = 0.0;
};

struct DetectorOptions {
  double min_confidence = 0.05;  // boxes below are dropped before NMS
  double nms_iou = 0.45;         // YOLO v2's NMS threshold
};

class Detector {
 public:
  // Throws std::runtime_error naming the file when it is missing, corrupt,
  // not a lightDenseYOLO export, or not loadable by OpenCV DNN.
  explicit Detector(const std::string& onnx_path, DetectorOptions options = {});
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  const NetworkSpec& spec() const;
  const std::string& path() const;

  // The raw 1 x C x H x W output for a 1 x 3 x S x S blob (S a multiple of 32).
  cv::Mat forward(const cv::Mat& blob);

  // Detections in `window` of `image` (8-bit BGR), the window resized to
  // input_size x input_size; highest confidence first, after NMS. A negative
  // min_confidence uses the options'.
  std::vector<ImageDetection> detect(const cv::Mat& image, const cv::Rect& window, int input_size,
                                     double min_confidence = -1.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ldy::tracker
