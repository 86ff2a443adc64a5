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
  // COCO ids, fixed over the whole dataset so that every split file gives an
  // image the same id (assign_coco_ids).
  int coco_image_id = 0;
  int coco_first_annotation_id = 0;  // its objects take consecutive ids
};

// Numbers the images 1, 2, ... in the order given (the dataset's sorted ids)
// and their objects likewise, across the whole dataset.
void assign_coco_ids(std::vector<DatasetImage*>& images);

// YOLO: "class cx cy w h" normalised, computed from the VOC box exactly as
// Darknet's voc_label.py and Ultralytics' VOC converter do:
//   cx = ((xmin + xmax) / 2 - 1) / W,  w = (xmax - xmin) / W.
struct YoloBox {
  int class_id = 0;
  double cx = 0, cy = 0, w = 0, h = 0;
};
YoloBox yolo_from_voc(const VocBox& box, int width, int height);
VocBox voc_from_yolo(const YoloBox& box, int width, int height);
// The label file's text. Objects marked difficult are left out unless
// keep_difficult, as Darknet's voc_label.py and Ultralytics' VOC converter do.
std::string yolo_label_text(const VocAnnotation& voc, bool keep_difficult);
std::vector<YoloBox> parse_yolo_label(const std::string& text, const std::string& where);

// COCO bbox [x, y, w, h] from VOC (1-based inclusive pixels), as Detectron's
// VOC converter: x = xmin - 1, w = xmax - xmin + 1. Used for foreign datasets,
// which have no exact box.
std::array<double, 4> coco_bbox_from_voc(const VocBox& box);

// COCO bbox from our exact, continuous box (OpenCV pixel centres: the image
// spans [-0.5, W - 0.5]); COCO measures from the image's top-left corner, so
// x = xmin + 0.5, w = xmax - xmin. No rounding.
std::array<double, 4> coco_bbox_from_continuous(const std::array<double, 4>& bbox_px);

// A COCO "instances" document for the images, category 1 = marker. Boxes come
// from the exact ground truth where there is one, `segmentation` is the box as
// a polygon and `area` its area. Our extra fields go under "ldy" keys, which
// standard readers ignore.
nlohmann::json coco_document(const std::vector<const DatasetImage*>& images);

}  // namespace ldy::annotations
