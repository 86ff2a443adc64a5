#include "tracker/detector.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <opencv2/core/utility.hpp>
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

namespace {

// OpenCV 4.6's ONNX importer dereferences a null pointer on some malformed
// graphs (fuzz/model_fuzzer.cpp found one): a corrupt model file would crash
// ldy. So a model is first loaded and run once in a child process, with
// OpenCV's threads off and its output silenced; a crash there becomes an
// error naming the file. Each file (path, size, time) is probed once per
// process. If the child cannot be made, or takes over a minute, the model
// is loaded as before.
void probe_in_child_process(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::tuple<std::string, uintmax_t, long long>> probed;
  std::error_code ec;
  const auto key = std::make_tuple(path, std::filesystem::file_size(path, ec),
                                   (long long)std::filesystem::last_write_time(path, ec).time_since_epoch().count());
  const std::lock_guard<std::mutex> lock(mutex);
  if (probed.count(key)) return;
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) return;
  if (child == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, STDOUT_FILENO), dup2(devnull, STDERR_FILENO);
    try {
      cv::setNumThreads(0);
      cv::dnn::Net net = cv::dnn::readNetFromONNX(path);
      if (!net.empty()) {
        const int shape[] = {1, 3, 96, 96};
        net.setInput(cv::Mat(4, shape, CV_32F, cv::Scalar(0.5)));
        net.forward();
      }
    } catch (...) {
      // An exception is reported by the load in this process.
    }
    _exit(0);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  pid_t done = 0;
  while ((done = waitpid(child, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (done == 0) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    return;
  }
  if (done < 0) return;
  if (WIFSIGNALED(status))
    throw std::runtime_error(path + ": corrupt model: OpenCV DNN crashes loading or running it (signal " +
                             std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) + ")");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)  // a sanitizer's report ends the child with an exit code
    throw std::runtime_error(path + ": corrupt model: OpenCV DNN crashes loading or running it (exit code " +
                             std::to_string(WEXITSTATUS(status)) + ")");
  probed.insert(key);
}

}  // namespace

Detector::Detector(const std::string& onnx_path, DetectorOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->path = onnx_path;
  impl_->options = options;
  if (!std::filesystem::exists(onnx_path)) throw std::runtime_error(onnx_path + ": model file not found");
  if (!std::filesystem::is_regular_file(onnx_path))  // a folder used to fail with "basic_filebuf::underflow"
    throw std::runtime_error(onnx_path + ": not a model file (an ONNX file is expected)");
  const OnnxSummary summary = read_onnx_summary(onnx_path);
  impl_->spec = NetworkSpec::from_metadata(summary.metadata, onnx_path);
  probe_in_child_process(onnx_path);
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
