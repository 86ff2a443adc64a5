// ldy convert: a VOC dataset exported for the readers of other formats, laid
// out so that each reader takes it unchanged (docs/datasets.md, "Exporters").
#pragma once

#include <string>

namespace ldy::dataset {

enum class ExportFormat { kYolo, kCoco };

struct ConvertOptions {
  std::string dataset_dir;      // a VOC dataset (ours or another's)
  ExportFormat format = ExportFormat::kYolo;
  std::string out_dir;          // must be empty or absent
  bool keep_difficult = false;  // YOLO: keep objects marked difficult (the readers' converters drop them)
};

// Writes the export into a temporary folder beside out_dir and renames it into
// place when complete. Images are hard links to the dataset's (copies where
// the file system has no hard links). Throws RefusedRequest
// (dataset/refused_request.h) for an output folder that is not empty, and
// std::runtime_error naming the file for any other problem.
void convert(const ConvertOptions& options);

// Where each reader looks for the label of an image (the path as listed):
// Ultralytics swaps the last "/images/" for "/labels/"; Darknet (pjreddie)
// replaces the first "images", then "JPEGImages", by "labels"; AlexeyAB's
// Darknet replaces "/JPEGImages/" by "/labels/" and otherwise looks beside
// the image. Each then swaps the image extension for ".txt".
std::string ultralytics_label_path(const std::string& image_path);
std::string darknet_label_path(const std::string& image_path);
std::string alexeyab_darknet_label_path(const std::string& image_path);

}  // namespace ldy::dataset
