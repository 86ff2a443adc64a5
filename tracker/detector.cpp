#include "tracker/detector.h"

#include <filesystem>
#include <stdexcept>

#include <opencv2/dnn.hpp>

#include "tracker/network_input.h"
#include "tracker/onnx_metadata.h"
#include "tracker/yolo_decode.h"

namespace ldy::tracker {

struct Detector::Impl {
  std::string path;
  NetworkSpec spec;
  DetectorOptions options;
  cv::dnn::Net net;
};

Detector::Detector(const std::string& onnx_path, DetectorOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->path = onnx_path;
  impl_->options = options;
  if (!std::filesystem::exists(onnx_path)) throw std::runtime_error(onnx_path + ": model file not found");
  if (!std::filesystem::is_regular_file(onnx_path))  // a folder used to fail with "basic_filebuf::underflow"
    throw std::runtime_error(onnx_path + ": not a model file (an ONNX file is expected)");
  const OnnxSummary summary = read_onnx_summary(onnx_path);
  impl_->spec = NetworkSpec::from_metadata(summary.metadata, onnx_path);
  try {
    impl_->net = cv::dnn::readNetFromONNX(onnx_path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(onnx_path + ": OpenCV DNN cannot load the model: " + e.what());
  }
  if (impl_->net.empty()) throw std::runtime_error(onnx_path + ": OpenCV DNN loaded an empty network");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

const NetworkSpec& Detector::spec() const { return impl_->spec; }
const std::string& Detector::path() const { return impl_->path; }

cv::Mat Detector::forward(const cv::Mat& blob) {
  if (blob.dims != 4 || blob.size[0] != 1 || blob.size[1] != 3 || blob.size[2] % 32 || blob.size[3] % 32)
    throw std::invalid_argument("detector: input must be 1 x 3 x S x S with S a multiple of 32");
  cv::Mat output;
  try {
    impl_->net.setInput(blob);
    output = impl_->net.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(impl_->path + ": inference failed: " + e.what());
  }
  const int grid_h = blob.size[2] / NetworkSpec::kStride, grid_w = blob.size[3] / NetworkSpec::kStride;
  if (output.dims != 4 || output.size[1] != impl_->spec.output_channels() || output.size[2] != grid_h ||
      output.size[3] != grid_w)
    throw std::runtime_error(impl_->path + ": output shape does not match a lightDenseYOLO network of " +
                             std::to_string(impl_->spec.output_channels()) + " channels");
  return output;
}

std::vector<ImageDetection> Detector::detect(const cv::Mat& image, const cv::Rect& window, int input_size,
                                             double min_confidence) {
  const cv::Mat output = forward(network_blob(image, window, input_size, impl_->spec.gray_input));
  const int grid = input_size / NetworkSpec::kStride;
  const auto sorted = decode_yolo(output.ptr<float>(), grid, grid, impl_->spec,
                                  min_confidence >= 0.0 ? min_confidence : impl_->options.min_confidence);
  std::vector<ImageDetection> detections;
  for (const Detection& d : non_max_suppression(sorted, impl_->options.nms_iou))
    detections.push_back({image_box_from_input(d.box, window, input_size), d.confidence});
  return detections;
}

}  // namespace ldy::tracker
