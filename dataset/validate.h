// `ldy validate`: any VOC-layout dataset folder checked whole, and ldy's own
// ground truth and manifest where present (docs/datasets.md).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dataset/defect.h"

namespace ldy::dataset {

struct ValidationReport {
  size_t images = 0;       // files in JPEGImages/
  size_t annotations = 0;  // .xml files in Annotations/
  std::map<std::string, int> objects_per_class;
  std::map<std::string, size_t> images_per_list;      // ImageSets/Main/<list>.txt
  std::map<std::string, int> images_per_condition;    // "<time of day>-<distance>", from groundtruth.jsonl
  std::vector<Defect> defects;                        // in the order found; empty: clean
};

// Pairs images with annotations, reads every annotation and image header,
// checks boxes, split lists, the ground truth and the manifest, and that no
// sequence is on both sides of a split. Never throws for a defect in the
// folder: each is a Defect.
ValidationReport validate(const std::string& dir);

}  // namespace ldy::dataset
