// Dataset recipes: a YAML file that mixes several scenes, each with a number
// of sequences and of images, e.g. scenes/ddronec-db2.yaml.
//
//   recipe:
//     - {scene: morning-far.yaml, sequences: 16, images: 3088}
//
// Scene paths are relative to the recipe file.
#pragma once

#include <string>
#include <vector>

namespace ldy::scenes {

struct RecipeEntry {
  std::string scene_path;
  int sequences = 1;
  int images = 0;  // spread evenly over the sequences
};

// True if the YAML file has a top-level `recipe` key.
bool is_recipe_file(const std::string& path);

// Throws SceneError naming file:line and the key.
std::vector<RecipeEntry> load_recipe(const std::string& path);

}  // namespace ldy::scenes
