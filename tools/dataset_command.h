// Datasets: `ldy generate`, `ldy merge`, `ldy validate`, `ldy convert`.
// The layout and the conventions are in docs/datasets.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ldy::tools {

struct GenerateOptions {
  std::string scene_path;            // a scene, or a recipe of scenes
  std::optional<int> sequences;      // number of sequences (a recipe gives its own)
  std::string out_dir;
  std::optional<uint64_t> seed;      // base seed; each sequence's seed derives from it
  std::optional<int> frames;         // at most this many frames per sequence, spread evenly
  int shard_index = 0;               // --shard I/N
  int shard_count = 1;
  bool resume = false;
  int threads = 0;
  bool quiet = false;
};

// Each returns a process exit code and prints its errors.
int run_generate(const GenerateOptions& options);
int run_merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool quiet);
// Checks any VOC-layout dataset; prints each defect and the counts; 0 if clean.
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
