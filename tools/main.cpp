// ldy: synthetic drone-landing data and the lightDenseYOLO marker tracker.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "tools/cli_checks.h"
#include "tools/dataset_command.h"
#include "tools/eval_command.h"
#include "tools/land_command.h"
#include "tools/render_command.h"
#include "tools/stress_command.h"
#include "tools/track_command.h"
#include "tools/training_commands.h"
#include "tracker/methods.h"

namespace {

// The training commands link libtorch, whose loading and static set-up take
// half a second before main() runs. They live in a second program, ldy-train,
// beside this one, and ldy hands it the whole command line; every other
// command starts in milliseconds.
int run_training_program(char** argv) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string program = ((error ? std::filesystem::path(argv[0]) : self).parent_path() / "ldy-train").string();
  ::execv(program.c_str(), argv);
  std::fprintf(stderr, "ldy %s: cannot run %s: %s\n", argv[1], program.c_str(), std::strerror(errno));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && ldy::tools::is_training_command(argv[1])) return run_training_program(argv);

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
                         ->check(ldy::tools::whole_number(1, 10000000));
  render_cmd->add_option("--first", render.first_frame, "Index of the first frame to render")
      ->check(ldy::tools::whole_number(0, 10000000));
  render_cmd->add_option("--stride", render.stride, "Render every K-th frame")
      ->check(ldy::tools::whole_number(1, 10000000));
  auto* seed_opt = render_cmd->add_option("--seed", seed, "Override the scene's seed")
                       ->check(ldy::tools::whole_number(0, UINT64_MAX));
  render_cmd->add_option("--threads", render.threads, "Worker threads (0: all cores)")
      ->check(ldy::tools::whole_number(0, ldy::tools::kMaxThreads));
  render_cmd->add_flag("--overwrite", render.overwrite, "Render into a non-empty folder");
  render_cmd->add_option("--video", render.video_path, "Also write the frames as an MP4 video (OpenCV)");
  render_cmd->add_flag("--quiet", render.quiet, "No progress lines");

  ldy::tools::GenerateOptions generate;
  int generate_sequences = 0, generate_frames = 0;
  uint64_t generate_seed = 1;
  std::string shard = "0/1";
  CLI::App* generate_cmd = app.add_subcommand(
      "generate", "Render many randomised sequences into a Pascal VOC dataset (docs/datasets.md)");
  generate_cmd->add_option("--scene", generate.scene_path, "Scene YAML, or a recipe of scenes")
      ->required()
      ->check(CLI::ExistingFile);
  auto* sequences_opt = generate_cmd->add_option("--sequences", generate_sequences,
                                                 "Number of sequences (a recipe sets its own)")
                            ->check(ldy::tools::whole_number(1, 1000000));
  generate_cmd->add_option("--out", generate.out_dir, "Dataset folder (empty, or --resume)")->required();
  auto* generate_seed_opt =
      generate_cmd->add_option("--seed", generate_seed, "Base seed; sequence seeds derive from it (default 1)")
          ->check(ldy::tools::whole_number(0, UINT64_MAX));
  auto* generate_frames_opt = generate_cmd->add_option(
      "--frames", generate_frames, "At most F frames per sequence, spread evenly over the descent")
                                  ->check(ldy::tools::whole_number(1, 10000000));
  generate_cmd->add_option("--shard", shard, "Render only share I of N (I/N, I from 0)")->capture_default_str();
  generate_cmd->add_flag("--resume", generate.resume, "Continue an interrupted run in --out");
  generate_cmd->add_option("--threads", generate.threads, "Worker threads (0: all cores)")
      ->check(ldy::tools::whole_number(0, ldy::tools::kMaxThreads));
  generate_cmd->add_flag("--quiet", generate.quiet, "No progress output");

  std::string merge_out;
  std::vector<std::string> merge_shards;
  bool merge_quiet = false;
  CLI::App* merge_cmd = app.add_subcommand("merge", "Combine the shard folders of one ldy generate run");
  merge_cmd->add_option("--out", merge_out, "Merged dataset folder (empty or absent)")->required();
  merge_cmd->add_option("shards", merge_shards, "Shard folders")->required()->check(CLI::ExistingDirectory);
  merge_cmd->add_flag("--quiet", merge_quiet, "No summary line");

  std::string validate_dir, validate_reader;
  CLI::App* validate_cmd = app.add_subcommand(
      "validate", "Check a Pascal VOC dataset (ours or another's); exits non-zero on any defect");
  validate_cmd->add_option("dir", validate_dir, "Dataset folder")->required()->check(CLI::ExistingDirectory);
  validate_cmd->add_option("--for", validate_reader,
                           "Check against the readers of a format instead: voc (a VOC folder), coco or yolo "
                           "(an ldy convert output)")
      ->check(CLI::IsMember({"voc", "coco", "yolo"}));

  std::string convert_dir, convert_format, convert_out;
  CLI::App* convert_cmd = app.add_subcommand("convert", "Export a VOC dataset as YOLO txt or COCO JSON");
  convert_cmd->add_option("dir", convert_dir, "VOC dataset folder")->required()->check(CLI::ExistingDirectory);
  convert_cmd->add_option("--to", convert_format, "yolo or coco")
      ->required()
      ->check(CLI::IsMember({"yolo", "coco"}));
  convert_cmd->add_option("--out", convert_out, "Output folder (empty or absent)")->required();
  bool convert_keep_difficult = false;
  convert_cmd->add_flag("--keep-difficult", convert_keep_difficult,
                        "YOLO: keep objects marked difficult (Darknet's and Ultralytics' VOC converters drop them)");

  // Training runs in ldy-train (see run_training_program); listed here for --help.
  for (const auto& command : ldy::tools::kTrainingCommands) app.add_subcommand(command.name, command.description);

  ldy::tools::TrackOptions track;
  CLI::App* track_cmd = app.add_subcommand(
      "track", "Track the marker: lightDenseYOLO + Profile Checker + Kalman filter, JSON lines out");
  track_cmd->add_option("--model", track.model, "lightDenseYOLO ONNX file (default: models/lightdenseyolo.onnx)");
  track_cmd->add_option("--input", track.input, "MP4/AVI video, image folder, or folder with groundtruth.jsonl")
      ->required();
  track_cmd->add_option("--out", track.out, "JSON-lines results")->capture_default_str();
  track_cmd->add_option("--overlay", track.overlay, "Overlay video (.mp4, .avi) or image folder");
  std::string method_help;
  std::vector<std::string> method_names;
  for (const auto& m : ldy::tracker::methods()) {
    method_help += std::string(method_help.empty() ? "" : "; ") + m.name + ": " + m.summary;
    method_names.push_back(m.name);
  }
  track_cmd->add_option("--method", track.method,
                        method_help + " (the box trackers start from the first frame's true box)")
      ->capture_default_str()
      ->check(CLI::IsMember(method_names));
  track_cmd->add_option("--tag-id", track.tag_id, "apriltag / aruco: the tag id to find")->capture_default_str();
  track_cmd->add_flag("--full-frame", track.full_frame,
                      "Run the full 320x320 network on every frame (no crops around the prediction)");
  track_cmd->add_option("--fps", track.fps, "Frame rate of an image folder")->capture_default_str();
  track_cmd->add_option("--threads", track.threads, "OpenCV DNN threads")
      ->check(ldy::tools::whole_number(1, ldy::tools::kMaxThreads))
      ->capture_default_str();
  track_cmd->add_flag("--realtime", track.realtime,
                      "Frames arrive on their time stamps; the tracker takes the newest when free and records the "
                      "others as skipped (each a miss)");
  track_cmd->add_option("--slowdown", track.slowdown,
                        "--realtime: multiply the tracker's measured time per frame (a slower computer)")
      ->capture_default_str();
  track_cmd->add_option("--latency", track.latency,
                        "--realtime: a frame's cost is the measured time (clock) or the cost model's (model: "
                        "tracker/cost_model.h, deterministic)")
      ->capture_default_str()
      ->check(CLI::IsMember({"clock", "model"}));
  track_cmd->add_flag("--quiet", track.quiet, "No summary");

  ldy::tools::EvalOptions eval;
  CLI::App* eval_cmd = app.add_subcommand(
      "eval", "Score prediction files against ground truth: P/R over IoU, CLE, PDE, speed; tables and plots");
  eval_cmd->add_option("--data", eval.data_dir, "Folder with groundtruth.jsonl (ldy render / ldy generate)")
      ->required()
      ->check(CLI::ExistingDirectory);
  eval_cmd->add_option("--pred", eval.predictions, "JSON-lines predictions (ldy track's output); repeatable")
      ->required()
      ->check(CLI::ExistingFile);
  eval_cmd->add_option("--name", eval.names, "A name per --pred (default: its method field or file name)");
  eval_cmd->add_option("--out", eval.out_dir, "Report folder: metrics.json, report.md, PNG plots")->required();
  eval_cmd->add_flag("--missing-as-miss", eval.missing_as_miss,
                     "Count ground-truth frames without a prediction line as misses (default: an error)");
  eval_cmd->add_flag("--quiet", eval.quiet, "Do not print the tables");

  ldy::tools::StressOptions stress;
  CLI::App* stress_cmd = app.add_subcommand(
      "stress", "Render sweeps (altitude 10-120 m, fog, wind, sun, shutter, distractors) and run every method");
  stress_cmd->add_option("--model", stress.model, "lightDenseYOLO ONNX (default: the shipped model)");
  stress_cmd->add_option("--out", stress.out_dir, "Report folder: stress.md, stress.json, plots, the frames")
      ->required();
  std::string stress_defaults;
  for (const auto& name : ldy::tracker::stress_default_methods()) stress_defaults += (stress_defaults.empty() ? "" : ",") + name;
  stress_cmd->add_option("--methods", stress.methods, "Methods of ldy track (default: " + stress_defaults + ")")
      ->delimiter(',')
      ->check(CLI::IsMember(method_names));
  stress_cmd->add_option("--sweeps", stress.sweeps, "altitude, fog, wind, sun, shutter, distractors (default: all)")
      ->delimiter(',');
  stress_cmd->add_option("--frames", stress.frames, "Frames per point")->capture_default_str();
  stress_cmd->add_option("--seed", stress.seed, "Seed of every scene")
      ->check(ldy::tools::whole_number(0, UINT32_MAX))
      ->capture_default_str();
  stress_cmd->add_option("--ground", stress.ground, "Ground texture of every scene (docs/scenes.md)")
      ->capture_default_str();
  stress_cmd->add_flag("--quick", stress.quick, "Only the two ends of each sweep");
  stress_cmd->add_flag("--realtime", stress.realtime,
                       "Also track each point in real time (ldy track --realtime), reported as <method>-rt");
  stress_cmd->add_flag("--quiet", stress.quiet, "No progress or tables");

  ldy::tools::LandOptions land;
  uint64_t land_seed = 0;
  double land_altitude = 0, land_wind = 0, land_offset = 0, land_cover = 0;
  CLI::App* land_cmd = app.add_subcommand(
      "land", "Fly closed-loop landings: render at the simulated drone's pose, track, steer on the tracker's output");
  land_cmd->add_option("--scene", land.scene_path, "Scene YAML: start, wind, light (default: the built-in descent)")
      ->check(CLI::ExistingFile);
  land_cmd->add_option("--out", land.out_dir, "Output folder (must be empty or absent)")->required();
  land_cmd->add_option("--model", land.model, "lightDenseYOLO ONNX (default: the shipped model)");
  land_cmd->add_option("--runs", land.runs, "Landings, each a member of the scene's family with its own seed")
      ->check(ldy::tools::whole_number(1, 100000))
      ->capture_default_str();
  auto* land_seed_opt = land_cmd->add_option("--seed", land_seed, "Base seed of the runs (default: the scene's)")
                            ->check(ldy::tools::whole_number(0, UINT64_MAX));
  land_cmd->add_flag("--video", land.video, "Write each run's overlay video (run_NNN/overlay.mp4)");
  auto* land_altitude_opt =
      land_cmd->add_option("--start-altitude-m", land_altitude, "Start height, overriding the scene's (2-500)");
  auto* land_wind_opt = land_cmd->add_option("--wind-mps", land_wind, "Mean wind, overriding the scene's (0-20)");
  auto* land_offset_opt = land_cmd->add_option(
      "--start-offset-m", land_offset, "Start anywhere in a disc of this radius around the marker (drawn per run)");
  auto* land_cover_opt = land_cmd->add_option(
      "--cover-at-m", land_cover, "A box covers the marker for --cover-s seconds once the drone is below this height");
  land_cmd->add_option("--cover-s", land.cover_s, "How long the cover stays")->capture_default_str();
  land_cmd->add_option("--latency", land.latency,
                       "The tracker's latency: model (tracker/cost_model.h, deterministic) or clock (measured)")
      ->capture_default_str()
      ->check(CLI::IsMember({"model", "clock"}));
  land_cmd->add_option("--max-time-s", land.max_time_s, "Simulated seconds before a run ends as timed out")
      ->capture_default_str();
  land_cmd->add_option("--threads", land.threads, "Render and detector threads")
      ->check(ldy::tools::whole_number(1, ldy::tools::kMaxThreads))
      ->capture_default_str();
  land_cmd->add_flag("--quiet", land.quiet, "No progress lines");

  // CLI11 would only say that a subcommand is required.
  const std::string first = argc > 1 ? argv[1] : "";
  if (!first.empty() && first[0] != '-' &&
      app.get_subcommands([&](CLI::App* command) { return command->check_name(first); }).empty()) {
    std::fprintf(stderr, "ldy: unknown command '%s' (ldy --help lists them)\n", argv[1]);
    return 2;
  }
  CLI11_PARSE(app, argc, argv);

  if (render_cmd->parsed()) {
    if (*frames_opt) render.frames = frames;
    if (*seed_opt) render.seed = seed;
    return ldy::tools::run_render(render);
  }
  if (generate_cmd->parsed()) {
    if (*sequences_opt) generate.sequences = generate_sequences;
    if (*generate_frames_opt) generate.frames = generate_frames;
    if (*generate_seed_opt) generate.seed = generate_seed;
    if (!ldy::tools::parse_shard(shard, generate.shard_index, generate.shard_count)) {
      std::fprintf(stderr, "ldy generate: --shard must be I/N with 0 <= I < N, got '%s'\n", shard.c_str());
      return 2;
    }
    return ldy::tools::run_generate(generate);
  }
  if (merge_cmd->parsed()) return ldy::tools::run_merge(merge_out, merge_shards, merge_quiet);
  if (validate_cmd->parsed())
    return validate_reader.empty() ? ldy::tools::run_validate(validate_dir)
                                   : ldy::tools::run_validate_for_reader(validate_dir, validate_reader);
  if (convert_cmd->parsed())
    return ldy::tools::run_convert(convert_dir, convert_format, convert_out, convert_keep_difficult);
  if (stress_cmd->parsed()) return ldy::tools::run_stress(stress);
  if (eval_cmd->parsed()) return ldy::tools::run_eval(eval);
  if (track_cmd->parsed()) return ldy::tools::run_track(track);
  if (land_cmd->parsed()) {
    if (*land_seed_opt) land.seed = land_seed;
    if (*land_altitude_opt) land.start_altitude_m = land_altitude;
    if (*land_wind_opt) land.wind_mps = land_wind;
    if (*land_offset_opt) land.start_offset_m = land_offset;
    if (*land_cover_opt) land.cover_at_m = land_cover;
    land.command_line = "ldy";
    for (int i = 1; i < argc; ++i) land.command_line += std::string(" ") + argv[i];
    return ldy::tools::run_land(land);
  }
  return 0;
}
