// What a generation run renders, decided before anything is written: one
// plan entry per sequence, with its scene loaded, its seed and its frames.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenes/scene_loader.h"

namespace ldy::dataset {

struct SequencePlan {
  int index = 0;
  std::string id;          // "seq0007"
  std::string scene_path;  // the scene file this sequence is drawn from
  uint64_t seed = 0;
  int image_budget = 0;    // 0: every frame of the descent
  scenes::LoadedScene scene;
  std::vector<int> frames;
};

// "seq0007" for 7.
std::string sequence_id(int index);

// `count` frames spread evenly over the descent's `total`, first and last
// included; every frame when count is 0 or at least total.
std::vector<int> spread_frames(int total, int count);

// Every sequence of a scene (`sequences` of it, `frames` images each at
// most) or of a recipe (its own counts; `frames` must be unset and
// `sequences` unset or equal to the recipe's total), every scene loaded:
// a bad scene or recipe throws before anything is written.
std::vector<SequencePlan> make_plan(const std::string& scene_or_recipe, std::optional<int> sequences,
                                    std::optional<int> frames, uint64_t base_seed);

// What the plan renders, independent of how its scene files were named: a
// 64-bit FNV-1a over each sequence's id, seed, frames and resolved scene, in
// 16 hex digits. A scene file edited between two runs into one folder
// changes it.
std::string plan_fingerprint(const std::vector<SequencePlan>& plan);

// The image file name of a frame: "seq0007_00042.jpg".
std::string image_name(const SequencePlan& sequence, int frame);

}  // namespace ldy::dataset
