#include "tools/land_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "annotations/atomic_file.h"
#include "landing/landing_report.h"
#include "landing/landing_run.h"
#include "render/random.h"
#include "scenes/scene_loader.h"
#include "tools/limits.h"
#include "tools/overlay_writer.h"
#include "tools/render_command.h"
#include "tools/track_command.h"
#include "tracker/detector.h"
#include "tracker/overlay.h"

namespace ldy::tools {

namespace fs = std::filesystem;

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

void LandOptions::check() const {
  require(runs >= 1 && runs <= 100000, "--runs must be from 1 to 100000");
  require(threads >= 1 && threads <= kMaxThreads,
        "--threads must be from 1 to " + std::to_string(kMaxThreads));
  require(!start_altitude_m || (*start_altitude_m >= 2.0 && *start_altitude_m <= 500.0),
        "--start-altitude-m must be from 2 to 500");
  require(!wind_mps || (*wind_mps >= 0.0 && *wind_mps <= 20.0), "--wind-mps must be from 0 to 20");
  require(!start_offset_m || (*start_offset_m >= 0.0 && *start_offset_m <= 100.0),
        "--start-offset-m must be from 0 to 100");
  require(!cover_at_m || (*cover_at_m > 0.0 && *cover_at_m <= 500.0),
        "--cover-at-m must be above 0 and at most 500");
  require(cover_s > 0.0 && cover_s <= 60.0, "--cover-s must be above 0 and at most 60");
  require(max_time_s > 0.0 && max_time_s <= 3600.0, "--max-time-s must be above 0 and at most 3600");
  require(latency == "model" || latency == "clock",
        "--latency must be model or clock, not '" + latency + "'");
}

int run_land(const LandOptions& options) {
  landing::LandingOptions flight;
  std::vector<scenes::LoadedScene> scenes_per_run;
  try {
    options.check();
    require(!options.out_dir.empty(), "--out is required");
    std::error_code ec;
    require(!(fs::exists(options.out_dir, ec) && (!fs::is_directory(options.out_dir, ec) || !fs::is_empty(options.out_dir, ec))),
          options.out_dir + ": the output folder must be empty or absent");
    // Every run's scene first: a bad file fails before anything is flown.
    auto load_scene = [&](const scenes::LoadOptions& load) {
      return options.scene_path.empty()
                 ? scenes::load_scene_text(builtin_default_scene(), "<built-in default scene>", load)
                 : scenes::load_scene_file(options.scene_path, load);
    };
    const uint64_t base_seed = options.seed.value_or(load_scene({}).description.seed);
    for (int i = 0; i < options.runs; ++i) {
      scenes::LoadOptions load;
      load.seed = render::sequence_seed(base_seed, i);
      scenes::LoadedScene s = load_scene(load);
      render::SceneDescription& d = s.description;
      require(d.marker.enabled, s.source_path + ": marker.enabled is false: there is nothing to land on");
      if (options.start_altitude_m) d.trajectory.start_altitude_m = *options.start_altitude_m;
      if (options.wind_mps) d.wind.mean_mps = *options.wind_mps;
      if (options.start_offset_m) {
        // Uniform over the disc (the square root spreads the radius by area).
        const auto u = render::philox_uniform4(d.seed, render::RandomStream::kLandingStart, 0, 0, 0);
        const double r = *options.start_offset_m * std::sqrt(u[0]), a = 2.0 * M_PI * u[1];
        d.trajectory.offset_start_m = {r * std::cos(a), r * std::sin(a)};
      }
      scenes_per_run.push_back(std::move(s));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy land: %s\n", e.what());
    return 2;
  }
  try {
    if (options.cover_at_m) {
      flight.cover = landing::CoverEvent{};
      flight.cover->at_altitude_m = *options.cover_at_m;
      flight.cover->duration_s = options.cover_s;
    }
    flight.wall_clock_latency = options.latency == "clock";
    flight.max_time_s = options.max_time_s;
    flight.render_skipped = options.video;
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(options.threads));
    tbb::task_arena arena(options.threads);
    cv::setNumThreads(options.threads);
    tracker::Detector detector(options.model.empty() ? default_model_path() : options.model);
    fs::create_directories(options.out_dir);
    std::vector<landing::RunRecord> records;
    bool all_landed = true;
    for (int i = 0; i < options.runs; ++i) {
      const render::SceneDescription& scene = scenes_per_run[i].description;
      char name[32];
      std::snprintf(name, sizeof name, "run_%03d", i);
      const fs::path dir = fs::path(options.out_dir) / name;
      fs::create_directories(dir);
      std::unique_ptr<OverlayWriter> video;
      if (options.video) video = std::make_unique<OverlayWriter>((dir / "overlay.mp4").string(), scene.trajectory.fps);
      landing::RunRecord record;
      record.name = name;
      record.seed = scene.seed;
      record.marker_yaw_deg = scene.marker.yaw_deg;
      std::string lines;
      cv::Mat drawn;
      std::optional<tracker::TrackResult> last_track;
      auto on_frame = [&](const landing::LandingFrame& f, const cv::Mat* bgr) {
        lines += landing::frame_json(f).dump() + "\n";
        if (f.taken) record.altitude_profile.emplace_back(f.time_s, f.truth.position_m.z());
        if (f.track) last_track = f.track;
        if (video && bgr) {
          bgr->copyTo(drawn);
          if (last_track) tracker::draw_overlay(drawn, *last_track);
          video->write(drawn, name);
        }
      };
      arena.execute([&] { record.summary = landing::fly_landing(scene, detector, flight, on_frame); });
      if (video) video->finish();
      annotations::write_text_atomically((dir / "trajectory.jsonl").string(), lines);
      annotations::write_text_atomically((dir / "summary.json").string(),
                                         landing::summary_json(record.summary).dump(2) + "\n");
      annotations::write_text_atomically((dir / "timing.json").string(),
                                         nlohmann::json{{"wall_s", record.summary.wall_s}}.dump() + "\n");
      const landing::LandingSummary& s = record.summary;
      all_landed = all_landed && s.outcome == landing::Outcome::kLanded;
      if (!options.quiet)
        std::printf("ldy land: %s %s after %.1f s, touchdown error %.1f cm, heading %s deg, %d lost, %d/%d frames "
                    "skipped, %.1f s wall\n",
                    name, landing::to_string(s.outcome), s.time_s, 100 * s.touchdown_error_m,
                    s.heading_error_deg ? std::to_string(*s.heading_error_deg).c_str() : "-", s.lost_events,
                    s.frames_skipped, s.frames, s.wall_s);
      records.push_back(std::move(record));
    }
    const double sheet = scenes_per_run.front().description.marker.size_m;
    landing::write_campaign_report(records, sheet, options.out_dir, "ldy land: " + scenes_per_run.front().description.name,
                                   options.command_line);
    if (!options.quiet) {
      const landing::CampaignStats st = landing::campaign_stats(records, sheet);
      std::printf("ldy land: %d of %d landed (%d on the sheet); touchdown error median %.1f cm, p95 %.1f cm; heading "
                  "error median %.2f deg; report in %s\n",
                  st.landed, st.runs, st.on_sheet, 100 * st.error_median_m, 100 * st.error_p95_m,
                  st.heading_median_deg, (fs::path(options.out_dir) / "landing.md").string().c_str());
    }
    return all_landed ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy land: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ldy::tools
