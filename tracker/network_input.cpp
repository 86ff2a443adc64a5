#include "tracker/network_input.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

cv::Mat resize_window(const cv::Mat& image, const cv::Rect& window, int size) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("network input: image must be 8-bit BGR");
  if (window.width <= 0 || window.height <= 0 || size <= 0)
    throw std::invalid_argument("network input: empty window or size");
  const cv::Rect inside = window & cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat crop;
  if (inside == window) {
    crop = image(window);
  } else {
    crop = cv::Mat(window.size(), CV_8UC3, cv::Scalar(128, 128, 128));
    if (inside.area() > 0) image(inside).copyTo(crop(inside - window.tl()));
  }
  if (crop.cols == size && crop.rows == size) return crop;
  cv::Mat resized;
  const bool shrinking = crop.cols >= size && crop.rows >= size;
  cv::resize(crop, resized, cv::Size(size, size), 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

void fill_network_input(const cv::Mat& image, const cv::Rect& window, int size, bool gray, float* chw) {
  const cv::Mat input = resize_window(image, window, size);
  const size_t plane = static_cast<size_t>(size) * size;
  for (int y = 0; y < size; ++y) {
    const uint8_t* row = input.ptr<uint8_t>(y);
    for (int x = 0; x < size; ++x) {
      const float b = row[3 * x], g = row[3 * x + 1], r = row[3 * x + 2];
      const size_t at = static_cast<size_t>(y) * size + x;
      if (gray) {
        const float mean = (r + g + b) * (1.0f / (3.0f * 255.0f));
        chw[at] = chw[plane + at] = chw[2 * plane + at] = mean;
      } else {
        chw[at] = r * (1.0f / 255.0f);
        chw[plane + at] = g * (1.0f / 255.0f);
        chw[2 * plane + at] = b * (1.0f / 255.0f);
      }
    }
  }
}

cv::Mat network_blob(const cv::Mat& image, const cv::Rect& window, int size, bool gray) {
  const int shape[4] = {1, 3, size, size};
  cv::Mat blob(4, shape, CV_32F);
  fill_network_input(image, window, size, gray, blob.ptr<float>());
  return blob;
}

std::array<double, 4> image_box_from_input(const std::array<double, 4>& b, const cv::Rect& window, int size) {
  const double sx = static_cast<double>(window.width) / size, sy = static_cast<double>(window.height) / size;
  return {window.x + b[0] * sx - 0.5, window.y + b[1] * sy - 0.5, window.x + b[2] * sx - 0.5,
          window.y + b[3] * sy - 0.5};
}

std::array<double, 4> input_box_from_image(const std::array<double, 4>& b, const cv::Rect& window, int size) {
  const double sx = size / static_cast<double>(window.width), sy = size / static_cast<double>(window.height);
  return {(b[0] + 0.5 - window.x) * sx, (b[1] + 0.5 - window.y) * sy, (b[2] + 0.5 - window.x) * sx,
          (b[3] + 0.5 - window.y) * sy};
}

}  // namespace ldy::tracker
