// Pascal VOC annotation files (VOC2007/2012 conventions), written and read
// with pugixml, and the conversion from the renderer's ground truth.
#pragma once

#include <string>
#include <vector>

#include "annotations/frame_record.h"

namespace ldy::annotations {

// VOC boxes are 1-based integer pixel indices, inclusive: the box covers the
// pixels xmin..xmax, 1 <= xmin <= xmax <= width.
struct VocBox {
  int xmin = 1, ymin = 1, xmax = 1, ymax = 1;
};

struct VocObject {
  std::string name = "marker";
  std::string pose = "Unspecified";
  bool truncated = false;
  bool difficult = false;
  VocBox box;
};

struct VocAnnotation {
  std::string folder = "ldy";
  std::string filename;
  std::string database = "ldy synthetic landing marker";
  std::string annotation = "ldy ground truth";
  std::string image_source = "ldy render";
  int width = 0, height = 0, depth = 3;
  bool segmented = false;
  std::vector<VocObject> objects;
};

// Writes atomically; throws std::runtime_error naming the file.
void write_voc(const std::string& path, const VocAnnotation& annotation);

// Throws std::runtime_error naming the file, the line and the field.
VocAnnotation read_voc(const std::string& path);

// The rule for `difficult` (docs/datasets.md): fewer than this many pixels
// across the visible box, or less than this share of the sheet visible.
constexpr double kDifficultMinBoxPx = 8.0;
constexpr double kDifficultMinVisibleFraction = 0.5;

// VOC annotation of a ground-truth frame: no object when the marker is not
// visible (a negative); truncated when the sheet runs past the image border.
VocAnnotation voc_from_record(const FrameRecord& record, const std::string& folder);

// Continuous box (OpenCV pixel centres, [-0.5, W - 0.5]) to VOC pixels.
VocBox voc_box_from_continuous(const std::array<double, 4>& bbox_px, int width, int height);

}  // namespace ldy::annotations
