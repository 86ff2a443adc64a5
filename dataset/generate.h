// `ldy generate`: a scene's or a recipe's sequences rendered into a VOC
// dataset folder with ldy's ground truth (docs/datasets.md), resumable
// after a kill, in shards that `merge` joins.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "dataset/refused_request.h"

namespace ldy::dataset {

struct GenerateOptions {
  std::string scene_path;            // a scene, or a recipe of scenes
  std::optional<int> sequences;      // number of sequences (a recipe gives its own)
  std::string out_dir;
  std::optional<uint64_t> seed;      // base seed (1 if unset); each sequence's seed derives from it
  std::optional<int> frames;         // at most this many frames per sequence, spread evenly
  int shard_index = 0;               // shard I of N: the sequences whose index is I modulo N
  int shard_count = 1;
  bool resume = false;               // continue an interrupted run in out_dir
  int threads = 0;                   // 0: all cores
  // Called with (frames rendered, frames this call renders) after each frame.
  std::function<void(int done, int total)> on_progress;
  // Called after each frame's files are on disk, with how many are.
  std::function<void(int written)> on_frame_written;

  // Throws RefusedRequest naming the first bad field.
  void check() const;
};

enum class GenerateOutcome {
  kGenerated,        // this call rendered the shard's remaining sequences and finalised the folder
  kAlreadyComplete,  // --resume of a folder that was already finished: nothing done
};

// Renders the shard's sequences not yet on disk, then writes the lists and
// the manifest. Throws RefusedRequest, or std::runtime_error for a failure
// while rendering or writing (the folder can then be resumed).
GenerateOutcome generate(const GenerateOptions& options);

}  // namespace ldy::dataset
