// ldy track's summary line against the ground truth.
#include "tools/track_command.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "annotations/frame_record.h"
#include "tests/test_files.h"
#include "tools/render_command.h"
#include "tracker/realtime_clock.h"

namespace ldy::tools {
namespace {

// Two frames whose marker the tracker found, 1 px and 3 px off centre; the
// truth has a direction, the output has one on the frames in `directions`.
evaluation::TrackSummary summary_of_two_frames(const std::vector<std::optional<double>>& directions = {{}, {}}) {
  evaluation::TrackSummary s;
  for (int i = 0; i < 2; ++i) {
    annotations::FrameRecord truth;
    truth.bbox_px = std::array<double, 4>{100, 100, 140, 140};
    truth.center_px = std::array<double, 2>{120, 120};
    truth.direction_deg = 30.0;
    truth.visible_fraction = 1.0;
    s.add(&truth, {std::array<double, 2>{120.0 + (i ? 3.0 : 1.0), 120}, directions[i], truth.bbox_px}, 1.0, false);
  }
  return s;
}

TEST(TrackSummaryText, SaysTheDirectionWasNotMeasuredWhenNoFrameHadOne) {
  const std::string text = truth_summary_text(summary_of_two_frames());
  EXPECT_NE(text.find("direction not measured on any frame"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_NE(text.find("recall (IoU >= 0.5) 1.000 of 2 marker frames"), std::string::npos) << text;
  EXPECT_NE(text.find("centre error mean 2.00 px"), std::string::npos) << text;
}

TEST(TrackSummaryText, GivesTheDirectionErrorWhenFramesHadOne) {
  const evaluation::TrackSummary s = summary_of_two_frames({32.0, std::nullopt});
  const std::string text = truth_summary_text(s);
  EXPECT_NE(text.find("direction error mean 2.00 deg, median 2.00 deg, known on 50 % of frames"),
            std::string::npos) << text;
  EXPECT_EQ(text.find("not measured"), std::string::npos) << text;
}

TEST(RealtimeClock, TakesTheNewestFrameWheneverTheTrackerIsFree) {
  tracker::RealtimeClock clock;
  const double dt = 1.0 / 30, inf = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(clock.takes(0 * dt, 1 * dt));
  clock.processed(0 * dt, 0.100);  // a 100 ms search: busy until 0.100 s
  EXPECT_FALSE(clock.takes(1 * dt, 2 * dt));  // frames 1 and 2 arrived meanwhile, 3 at 0.100 s exactly
  EXPECT_FALSE(clock.takes(2 * dt, 3 * dt - 1e-12));
  EXPECT_TRUE(clock.takes(3 * dt, 4 * dt));  // the newest when the tracker is free
  clock.processed(3 * dt, 0.010);
  EXPECT_TRUE(clock.takes(4 * dt, 5 * dt));  // fast again: every frame
  clock.processed(4 * dt, 0.040);             // 40 ms: frame 5 arrives meanwhile, 6 after
  EXPECT_TRUE(clock.takes(5 * dt, 6 * dt));   // so frame 5, late, is still the newest
  clock.processed(5 * dt, 0.070);             // free again at 0.243 s, after frame 7 (0.233 s)
  EXPECT_FALSE(clock.takes(6 * dt, 7 * dt));
  EXPECT_TRUE(clock.takes(7 * dt, 8 * dt));
  clock.processed(7 * dt, 1.0);
  EXPECT_TRUE(clock.takes(8 * dt, inf));      // the last frame is always taken
  clock.restart();
  EXPECT_TRUE(clock.takes(0.0, dt));
}

// 12 frames of tests/tracker/sequences/close.yaml rendered into dir/frames; the folder.
std::string render_close_frames(const std::filesystem::path& dir) {
  RenderOptions render;
  render.scene_path = std::string(LDY_SOURCE_DIR) + "/tests/tracker/sequences/close.yaml";
  render.out_dir = (dir / "frames").string();
  render.frames = 12;
  render.quiet = true;
  EXPECT_EQ(run_render(render), 0);
  return render.out_dir;
}

// A short descent tracked offline and in real time on a computer 200 times
// slower: real time skips frames, records them as skipped and counts them missed.
TEST(TrackCommand, RealtimeSkipsFramesWhenTheTrackerIsSlowerThanTheClock) {
  namespace fs = std::filesystem;
  const fs::path dir = testing::fresh_dir("track_realtime");
  TrackOptions track;
  track.input = render_close_frames(dir);
  track.quiet = true;
  evaluation::TrackSummary offline, realtime;
  track.out = (dir / "offline.jsonl").string();
  ASSERT_EQ(run_track(track, &offline), 0);
  track.out = (dir / "realtime.jsonl").string();
  track.realtime = true;
  track.slowdown = 200;
  ASSERT_EQ(run_track(track, &realtime), 0);
  EXPECT_EQ(offline.skipped, 0);
  EXPECT_EQ(offline.frames, 12);
  EXPECT_EQ(realtime.frames, 12);
  // Each frame costs over 5 ms, so over 1 s at 200x: at most the first and
  // the last of 12 frames (0.37 s of clock) are taken.
  EXPECT_GE(realtime.skipped, 10);
  EXPECT_LE(realtime.found(), realtime.frames - realtime.skipped);
  std::ifstream in(track.out);
  std::string line;
  int skipped_lines = 0, frame = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], frame++);
    if (j["state"] == "skipped") {
      ++skipped_lines;
      EXPECT_TRUE(j["center_px"].is_null());
      EXPECT_TRUE(j["bbox_px"].is_null());
    }
  }
  EXPECT_EQ(skipped_lines, realtime.skipped);
  track.slowdown = 0;
  EXPECT_EQ(run_track(track), 2);  // --slowdown must be positive: refused
  track.slowdown = 1;
  for (double fps : {0.0, -30.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    track.fps = fps;
    EXPECT_EQ(run_track(track), 2) << fps;
  }
}

TEST(TrackCommand, ModelledLatencySkipsTheSameFramesEveryRun) {
  namespace fs = std::filesystem;
  const fs::path dir = testing::fresh_dir("track_modelled");
  TrackOptions track;
  track.input = render_close_frames(dir);
  track.quiet = true;
  track.realtime = true;
  track.latency = "model";
  track.slowdown = 3;  // a tracked crop's modelled ~27 ms becomes ~80 ms: over two frames of the clock
  auto states = [&](const std::string& name) {
    track.out = (dir / name).string();
    evaluation::TrackSummary summary;
    EXPECT_EQ(run_track(track, &summary), 0);
    std::ifstream in(track.out);
    std::string line, out;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      out += j["state"].get<std::string>() + " ";
      if (j["state"] != "skipped") {
        EXPECT_GT(j["timing_ms"]["modelled"].get<double>(), 1.0);
      }
    }
    EXPECT_GT(summary.skipped, 3);
    EXPECT_LT(summary.skipped, 11);
    return out;
  };
  const std::string first = states("a.jsonl");
  EXPECT_EQ(states("b.jsonl"), first);
  EXPECT_NE(first.find("skipped"), std::string::npos);
  track.latency = "wall";
  EXPECT_EQ(run_track(track), 2);  // clock or model only
  track.latency = "model";
  track.method = "csrt";
  EXPECT_EQ(run_track(track), 2);  // the model covers the ldy methods only
}

}  // namespace
}  // namespace ldy::tools
