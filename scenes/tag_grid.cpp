#include "scenes/tag_grid.h"

#include <stdexcept>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/aruco.hpp>

namespace ldy::scenes {

render::TagGrid make_tag_grid(const std::string& type, int id) {
  render::TagGrid grid;
  if (type == "apriltag") {
    apriltag_family_t* family = tag36h11_create();
    if (id < 0 || id >= static_cast<int>(family->ncodes)) {
      const int n = static_cast<int>(family->ncodes);
      tag36h11_destroy(family);
      throw std::invalid_argument("tag36h11 has ids 0.." + std::to_string(n - 1));
    }
    image_u8_t* image = apriltag_to_image(family, id);
    grid.cells = image->width;
    for (int y = 0; y < image->height; ++y)
      for (int x = 0; x < image->width; ++x) grid.white.push_back(image->buf[y * image->stride + x] > 127 ? 1 : 0);
    image_u8_destroy(image);
    tag36h11_destroy(family);
    return grid;
  }
  if (type == "aruco") {
    const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    if (id < 0 || id >= dictionary->bytesList.rows) throw std::invalid_argument("DICT_4X4_50 has ids 0..49");
    cv::Mat bits;
    dictionary->drawMarker(id, 6, bits, 1);  // 4 x 4 bits and a black border, one pixel per cell
    grid.cells = 8;
    grid.white.assign(64, 1);                // the white quiet zone
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) grid.white[(y + 1) * 8 + x + 1] = bits.at<uint8_t>(y, x) > 127 ? 1 : 0;
    return grid;
  }
  throw std::invalid_argument("unknown tag type '" + type + "'");
}

double tag_black_share(const std::string& type) {
  if (type == "apriltag") return 0.8;
  if (type == "aruco") return 0.75;
  return 1.0;
}

}  // namespace ldy::scenes
