// The one preprocessing of network inputs, shared by training and tracking:
// an integer window of the image (it may reach past the border, which is
// padded with mid-grey), resized with area averaging to size x size, as RGB
// in [0, 1] or as the mean of R, G and B replicated to three channels
// (the paper's gray input, section 4.1).
#pragma once

#include <array>

#include <opencv2/core.hpp>

namespace ldy::tracker {

// The window of `image` (8-bit BGR), padded and resized to size x size.
cv::Mat resize_window(const cv::Mat& image, const cv::Rect& window, int size);

// Writes 3 x size x size floats (CHW) to `chw`. `image` is 8-bit BGR.
void fill_network_input(const cv::Mat& image, const cv::Rect& window, int size, bool gray, float* chw);

// The same as a 1 x 3 x size x size blob for cv::dnn.
cv::Mat network_blob(const cv::Mat& image, const cv::Rect& window, int size, bool gray);

// Boxes between network-input pixels (edge convention, [0, size]) and image
// pixels (OpenCV pixel centres, as the ground truth's bbox_px).
std::array<double, 4> image_box_from_input(const std::array<double, 4>& input_box, const cv::Rect& window, int size);
std::array<double, 4> input_box_from_image(const std::array<double, 4>& image_box, const cv::Rect& window, int size);

}  // namespace ldy::tracker
