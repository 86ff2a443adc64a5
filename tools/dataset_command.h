// Datasets: `ldy generate`, `ldy merge`, `ldy validate`, `ldy convert`:
// options in, a call to dataset/, messages and an exit code out. The layout
// and the conventions are in docs/datasets.md.
#pragma once

#include <string>
#include <vector>

#include "dataset/generate.h"

namespace ldy::tools {

struct GenerateOptions : dataset::GenerateOptions {
  bool quiet = false;  // no progress lines
};

// Each returns a process exit code (0 done, 1 failed, 2 refused) and prints its errors.
int run_generate(const GenerateOptions& options);
int run_merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool quiet);
// Checks any VOC-layout dataset; prints the counts and each defect; 0 if clean.
int run_validate(const std::string& dir);
// Exports a VOC dataset for YOLO readers (Ultralytics, Darknet) or COCO
// readers into out_dir (docs/datasets.md); difficult objects are dropped from
// YOLO labels unless keep_difficult.
int run_convert(const std::string& dir, const std::string& format, const std::string& out_dir, bool keep_difficult);
// Checks a folder against the rules of the readers of one format: voc, coco, yolo.
int run_validate_for_reader(const std::string& dir, const std::string& reader);

// "I/N" to (I, N); false if malformed or out of range.
bool parse_shard(const std::string& text, int& index, int& count);

}  // namespace ldy::tools
