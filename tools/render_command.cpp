#include "tools/render_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>
#include <set>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "annotations/atomic_file.h"
#include "annotations/frame_record.h"
#include "dataset/sequence_renderer.h"
#include "render/image_io.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "scenes/scene_loader.h"
#include "tools/default_scene.h"
#include "tools/limits.h"

namespace ldy::tools {

namespace fs = std::filesystem;

const char* builtin_default_scene() { return kDefaultSceneYaml; }

namespace {

bool folder_has_entries(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir, ec) && fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
}

}  // namespace

void RenderOptions::check() const {
  if (stride < 1 || first_frame < 0 || (frames && *frames < 1))
    throw std::invalid_argument("--frames and --stride must be >= 1, --first >= 0");
  if (threads < 0 || threads > kMaxThreads)
    throw std::invalid_argument("--threads must be from 0 (all cores) to " + std::to_string(kMaxThreads));
}

int run_render(const RenderOptions& options) {
  try {
    options.check();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ldy render: %s\n", e.what());
    return 2;
  }
  scenes::LoadOptions load_options;
  load_options.seed = options.seed;
  scenes::LoadedScene loaded;
  try {
    loaded = options.scene_path.empty()
                 ? scenes::load_scene_text(builtin_default_scene(), "<built-in default scene>", load_options)
                 : scenes::load_scene_file(options.scene_path, load_options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy render: %s\n", e.what());
    return 2;
  }
  const render::SceneDescription& scene = loaded.description;
  const int total = scene.trajectory.frame_count();
  std::vector<int> frames;
  for (int f = options.first_frame; f < total; f += options.stride) {
    if (options.frames && int(frames.size()) >= *options.frames) break;
    frames.push_back(f);
  }
  if (frames.empty()) {
    std::fprintf(stderr, "ldy render: --first %d is past the sequence's %d frames\n",
                 options.first_frame, total);
    return 2;
  }

  const fs::path out(options.out_dir);
  if (folder_has_entries(out) && !options.overwrite) {
    std::fprintf(stderr, "ldy render: %s is not empty (use --overwrite to render into it)\n",
                 out.c_str());
    return 2;
  }
  const bool created = !fs::exists(out);

  const int threads = options.threads > 0 ? options.threads : int(tbb::info::default_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));

  std::string video_tmp;  // removed on failure, like the output folder
  try {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw std::runtime_error(out.string() + ": cannot create folder: " + ec.message());
    annotations::write_text_atomically((out / "scene_resolved.yaml").string(), loaded.resolved_yaml);

    const render::RayScene ray_scene(scene);
    const render::FrameRenderer renderer(ray_scene);
    std::vector<annotations::FrameRecord> records;
    records.reserve(frames.size());
    // The video goes to a temporary name and is renamed when complete.
    std::unique_ptr<cv::VideoWriter> video;
    if (!options.video_path.empty()) {
      const fs::path target(options.video_path);
      video_tmp = (target.parent_path() / ("." + target.filename().string() + ".tmp.mp4")).string();
      video = std::make_unique<cv::VideoWriter>(video_tmp, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                                scene.trajectory.fps / options.stride,
                                                cv::Size(scene.camera.width, scene.camera.height));
      if (!video->isOpened()) throw std::runtime_error(options.video_path + ": cannot open an MP4 writer");
    }
    const auto start = std::chrono::steady_clock::now();
    std::set<std::string> written;  // this run's frame files
    dataset::SequenceCallbacks callbacks;
    callbacks.image_name = [&](int frame) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05d%s", frame, render::image_extension(scene.output.format));
      return std::string(name);
    };
    callbacks.prepare_write = [&](dataset::RenderedFrame& f) -> dataset::PipelinedFrameWriter::Write {
      written.insert(f.record.image);
      records.push_back(f.record);
      const std::string path = (out / f.record.image).string();
      const int width = f.width, height = f.height, quality = scene.output.jpeg_quality;
      cv::VideoWriter* video_writer = video.get();
      return [path, width, height, quality, video_writer](const std::vector<uint8_t>& rgb8) {
        render::write_image_rgb8(path, width, height, rgb8, quality);
        if (video_writer) {
          cv::Mat rgb(height, width, CV_8UC3, const_cast<uint8_t*>(rgb8.data())), bgr;
          cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
          video_writer->write(bgr);
        }
      };
    };
    callbacks.on_rendered = [&](size_t i) {
      if (!options.quiet && (i + 1 == frames.size() || (i + 1) % 30 == 0)) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        spdlog::info("rendered {}/{} frames, {:.1f} frames/s", i + 1, frames.size(), (i + 1) / elapsed);
      }
    };
    dataset::render_frames(ray_scene, renderer, frames, threads, callbacks);
    annotations::write_records((out / "groundtruth.jsonl").string(), records);
    // --overwrite: frames of an earlier, longer run (or in the other format)
    // would sit beside this one's with no ground-truth line; ldy's own frame
    // names only are removed, nothing else in the folder.
    static const std::regex kFrameName(R"(frame_[0-9]{5,}\.(png|jpg))");
    for (const auto& entry : fs::directory_iterator(out)) {
      const std::string file = entry.path().filename().string();
      if (entry.is_regular_file() && std::regex_match(file, kFrameName) && !written.count(file)) fs::remove(entry.path());
    }
    if (video) {
      video->release();
      fs::rename(video_tmp, options.video_path);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy render: %s\n", dataset::rendering_error_text(e, scene.camera.width, scene.camera.height).c_str());
    std::error_code ignored;
    if (created) fs::remove_all(out, ignored);
    if (!video_tmp.empty()) fs::remove(video_tmp, ignored);
    return 1;
  }
  return 0;
}

}  // namespace ldy::tools
