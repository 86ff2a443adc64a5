// ldy: synthetic drone-landing data and the lightDenseYOLO marker tracker.
#include <CLI/CLI.hpp>

#include "tools/render_command.h"

int main(int argc, char** argv) {
  CLI::App app{"ldy: synthetic drone-landing data and the lightDenseYOLO marker tracker"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ldy ") + LDY_VERSION);

  ldy::tools::RenderOptions render;
  int frames = 0;
  uint64_t seed = 0;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Render a scene's descent: frames, groundtruth.jsonl and scene_resolved.yaml");
  render_cmd->add_option("--scene", render.scene_path,
                         "Scene YAML file (default: the built-in afternoon descent from 50 m)")
      ->check(CLI::ExistingFile);
  render_cmd->add_option("--out", render.out_dir, "Output folder (must be empty or absent)")
      ->capture_default_str();
  auto* frames_opt = render_cmd->add_option("--frames", frames, "Render at most N frames")
                         ->check(CLI::PositiveNumber);
  render_cmd->add_option("--first", render.first_frame, "Index of the first frame to render")
      ->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--stride", render.stride, "Render every K-th frame")
      ->check(CLI::PositiveNumber);
  auto* seed_opt = render_cmd->add_option("--seed", seed, "Override the scene's seed");
  render_cmd->add_option("--threads", render.threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  render_cmd->add_flag("--overwrite", render.overwrite, "Render into a non-empty folder");
  render_cmd->add_flag("--quiet", render.quiet, "No progress lines");

  CLI11_PARSE(app, argc, argv);

  if (render_cmd->parsed()) {
    if (*frames_opt) render.frames = frames;
    if (*seed_opt) render.seed = seed;
    return ldy::tools::run_render(render);
  }
  return 0;
}
