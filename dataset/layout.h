// An ldy dataset folder as written by `ldy generate` and `ldy merge`
// (docs/datasets.md): the finished sequences under sequences/, and what is
// made from them alone, so that the same sequences always give the same
// bytes however many shards rendered them: the splits, groundtruth.jsonl,
// ImageSets/Main/*.txt and manifest.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "annotations/frame_record.h"

namespace ldy::dataset {

inline constexpr const char* kRunFile = ".ldy-run.json";      // present while a run is unfinished
inline constexpr const char* kMergeFile = ".ldy-merge.json";  // present while a merge is unfinished

// A finished sequence: sequences/<id>.json (its parameters) and
// sequences/<id>.jsonl (its records, written last: they mark it finished).
struct SequenceOnDisk {
  nlohmann::json params;
  std::vector<annotations::FrameRecord> records;
};

// Every finished sequence under dir/sequences, by id; throws naming a
// broken file.
std::map<std::string, SequenceOnDisk> read_sequences(const std::filesystem::path& dir);

// Splits are made per scene, by sequence, never by frame: each scene's
// sequences are ordered by a Philox draw of (base seed, index) and dealt out
// 70/15/15 to train/val/test, and halved into the paper's two folds.
struct SplitAssignment {
  std::string split;  // train, val or test
  int fold = 1;       // 1: the first half (fold1_train, fold2_test); 2: the second
};
std::map<std::string, SplitAssignment> assign_splits(const std::map<std::string, SequenceOnDisk>& sequences,
                                                     uint64_t base_seed);

// Writes groundtruth.jsonl, ImageSets/Main/*.txt and manifest.json from the
// sequences on disk.
void finalize(const std::filesystem::path& dir);

// Removes the temporary files (".name.tmp.*") a killed writer left.
void remove_stale_temporaries(const std::filesystem::path& dir);

// The JSON of a marker file (kRunFile, kMergeFile): nullopt when absent,
// null when unreadable or broken (it then matches no run).
std::optional<nlohmann::json> read_marker_file(const std::filesystem::path& path);

// An image's id, the name VOC's lists use: "seq0001_00042" for
// "JPEGImages/seq0001_00042.jpg".
std::string image_id(const std::string& image_path);

// True for a folder that exists and holds something.
bool has_entries(const std::filesystem::path& dir);

}  // namespace ldy::dataset
