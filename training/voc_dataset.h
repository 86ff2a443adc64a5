// A Pascal VOC-layout dataset as training reads it: ours from `ldy generate`,
// or anyone's whose class is `marker` (other classes are ignored).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace ldy::training {

struct LabeledImage {
  std::string id;
  std::string image_path;
  int width = 0, height = 0;
  // Marker boxes in image pixels, OpenCV pixel centres (as bbox_px), from the
  // VOC indices: x0 = xmin - 1.5, x1 = xmax - 0.5.
  std::vector<std::array<double, 4>> boxes;
  // Look-alikes that are not a marker: centre x, y and width, px (filled by
  // find_hard_negatives, training/sampler.h).
  std::vector<std::array<double, 3>> hard_negatives;
};

// Reads ImageSets/Main/<split>.txt and each image's annotation. Throws
// std::runtime_error naming the file (and line) for a missing or empty
// split, a missing image or annotation, a broken annotation, or a dataset
// whose annotations hold no `marker` object at all.
std::vector<LabeledImage> load_voc_split(const std::string& dataset_dir, const std::string& split);

}  // namespace ldy::training
