// `ldy render`: renders a scene's descent into a folder of frames plus
// groundtruth.jsonl and scene_resolved.yaml.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ldy::tools {

struct RenderOptions {
  std::string scene_path;           // empty: the built-in default scene
  std::string out_dir = "out";
  std::optional<int> frames;        // render at most this many frames
  int first_frame = 0;              // start here
  int stride = 1;                   // every stride-th frame
  std::optional<uint64_t> seed;     // overrides the scene's seed
  int threads = 0;                  // 0: all cores
  bool overwrite = false;           // allow a non-empty output folder
  std::string video_path;           // also write the frames as an MP4 (OpenCV VideoWriter)
  bool quiet = false;

  // Throws std::invalid_argument naming the first bad option.
  void check() const;
};

// Returns a process exit code; on error prints it and leaves no output behind.
int run_render(const RenderOptions& options);

// The built-in default scene (scenes/default.yaml, compiled in).
const char* builtin_default_scene();

}  // namespace ldy::tools
