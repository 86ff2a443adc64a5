// Exporters from Pascal VOC (plus our ground truth where present) to the
// formats other detectors read: YOLO txt (Darknet, Ultralytics) and COCO JSON
// (torchvision, TF object detection, Detectron). docs/datasets.md gives the
// conventions.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "annotations/frame_record.h"
#include "annotations/voc.h"

namespace ldy::annotations {

// One image of a dataset: its VOC annotation and, for our datasets, its record.
struct DatasetImage {
  std::string id;  // file stem, as in ImageSets/Main lists
  VocAnnotation voc;
  const FrameRecord* record = nullptr;  // null for foreign datasets
};

// YOLO: "class cx cy w h" normalised, computed from the VOC box exactly as
// Darknet's voc_label.py and Ultralytics' VOC converter do:
//   cx = ((xmin + xmax) / 2 - 1) / W,  w = (xmax - xmin) / W.
struct YoloBox {
  int class_id = 0;
  double cx = 0, cy = 0, w = 0, h = 0;
};
YoloBox yolo_from_voc(const VocBox& box, int width, int height);
VocBox voc_from_yolo(const YoloBox& box, int width, int height);
std::string yolo_label_text(const VocAnnotation& voc);
std::vector<YoloBox> parse_yolo_label(const std::string& text, const std::string& where);

// COCO bbox [x, y, w, h] from VOC (1-based inclusive pixels), as Detectron's
// VOC converter: x = xmin - 1, w = xmax - xmin + 1.
std::array<double, 4> coco_bbox_from_voc(const VocBox& box);

// A COCO "instances" document for the images, category 1 = marker. Our extra
// fields go under "ldy" keys, which standard readers ignore.
nlohmann::json coco_document(const std::vector<const DatasetImage*>& images);

}  // namespace ldy::annotations
