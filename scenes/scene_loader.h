// Scene files: YAML in, a fully resolved render::SceneDescription out.
//
// Every field has a default (docs/scenes.md). Any numeric field, and any
// enumerated string, may instead be a distribution
//   {uniform: [lo, hi]}, {normal: [mean, sd]} or {choice: [a, b, ...]},
// drawn with Philox from (seed, sequence, field path), so one file describes a
// family of sequences. An unknown key, a wrong type or an out-of-range value
// throws SceneError naming file:line:column and the key.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "render/scene_description.h"

namespace ldy::scenes {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadOptions {
  std::optional<uint64_t> seed;  // overrides the file's seed
  uint32_t sequence = 0;         // which member of the family to draw
};

struct LoadedScene {
  render::SceneDescription description;
  std::string source_path;
  std::string resolved_yaml;  // every field with the value actually used
};

LoadedScene load_scene_file(const std::string& path, const LoadOptions& options = {});
// For tests and built-in scenes: `source_name` stands in for the file name in errors.
LoadedScene load_scene_text(const std::string& yaml, const std::string& source_name,
                            const LoadOptions& options = {});

}  // namespace ldy::scenes
