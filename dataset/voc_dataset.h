// A Pascal VOC dataset folder read whole and checked: the annotations, the
// images they name, the split lists and, for ldy's datasets, the ground truth.
// The exporters (convert.h) and the reader checks (reader_rules.h) start here.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "annotations/exporters.h"
#include "annotations/frame_record.h"

namespace ldy::dataset {

struct VocDataset {
  std::string dir;
  std::map<std::string, annotations::DatasetImage> images;     // by id, sorted
  std::map<std::string, annotations::FrameRecord> records;     // by id; empty for foreign sets
  std::map<std::string, std::vector<std::string>> splits;      // train, val, test: ids in list order
  std::string image_path(const std::string& id) const;         // dir/JPEGImages/<filename>
};

// An ImageSets list: the id that starts each non-blank line, with its line
// number (VOC's per-class lists add a flag after the id). Empty when the file
// cannot be read.
std::vector<std::pair<std::string, int>> read_id_list(const std::string& path);

// Reads Annotations/*.xml, groundtruth.jsonl (if present) and
// ImageSets/Main/{train,val,test}.txt. Throws std::runtime_error naming the
// file (and line) at the first defect a converter must not carry over: a box
// outside its image or with min > max, a class other than 'marker', an image
// that is missing, a list line naming no annotation.
VocDataset read_voc_dataset(const std::string& dir);

}  // namespace ldy::dataset
