// `ldy validate --for voc|coco|yolo`: a folder checked against the rules of
// the readers of each format (torchvision's VOCDetection, the COCO API and
// torchvision's CocoDetection, Ultralytics and Darknet), not only ldy's own.
#pragma once

#include <string>
#include <vector>

#include "dataset/defect.h"

namespace ldy::dataset {

enum class Reader { kVoc, kCoco, kYolo };

// voc: a VOC dataset folder; coco: an `ldy convert --to coco` folder (or any
// folder with annotations/instances_*.json and images/); yolo: a folder with
// data.yaml and the list files it names.
// Each defect is of kind kReaderRule.
std::vector<Defect> check_for_reader(const std::string& dir, Reader reader);

}  // namespace ldy::dataset
