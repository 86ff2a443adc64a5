// The OpenCV baselines on a plain translation: a textured scene moving 2 px a
// frame, the target box of one size for the whole clip. What OpenCV's own
// samples show (each tracker follows such a clip) must hold here for boxes
// the size of the stress sweeps' markers and larger, or the limit is stated.
#include "tracker/baseline_trackers.h"

#include <cmath>
#include <cstdio>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotations/frame_record.h"
#include "tests/test_files.h"
#include "tools/render_command.h"

namespace ldy::tracker {
namespace {

// A 640 x 360 view of a larger random texture (blurred noise) with a bright
// disc target, shifted by (2, 1) px per frame.
std::vector<cv::Mat> translation_clip(int target_px, int frames) {
  cv::RNG rng(7);
  cv::Mat world(600, 900, CV_8UC3);
  rng.fill(world, cv::RNG::UNIFORM, 40, 200);
  cv::GaussianBlur(world, world, cv::Size(0, 0), 2.0);
  const cv::Point target(450, 300);
  cv::circle(world, target, target_px / 2, cv::Scalar(250, 250, 250), cv::FILLED, cv::LINE_AA);
  cv::circle(world, target, target_px / 4, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
  std::vector<cv::Mat> clip;
  for (int f = 0; f < frames; ++f) clip.push_back(world(cv::Rect(130 - 2 * f, 120 - f, 640, 360)).clone());
  return clip;
}

// Frames (after the first) whose output box has IoU >= 0.5 with the truth.
int tracked_frames(const std::string& method, int target_px, int frames) {
  const auto clip = translation_clip(target_px, frames);
  auto tracker = make_box_tracker(method);
  auto truth = [&](int f) {
    const double cx = 450 - (130 - 2 * f), cy = 300 - (120 - f), h = target_px / 2.0 + 1;
    return std::array<double, 4>{cx - h, cy - h, cx + h, cy + h};
  };
  tracker->start(clip[0], truth(0));
  int good = 0;
  for (int f = 1; f < frames; ++f) {
    const auto box = tracker->update(clip[f]);
    if (!box) continue;
    const auto t = truth(f);
    const double iw = std::max(0.0, std::min(t[2], (*box)[2]) - std::max(t[0], (*box)[0]));
    const double ih = std::max(0.0, std::min(t[3], (*box)[3]) - std::max(t[1], (*box)[1]));
    const double inter = iw * ih;
    const double uni = (t[2] - t[0]) * (t[3] - t[1]) + ((*box)[2] - (*box)[0]) * ((*box)[3] - (*box)[1]) - inter;
    good += inter / uni >= 0.5;
  }
  return good;
}

// Measured (2026-12-14): kcf, csrt, medianflow and atm follow all 29 frames
// at 14, 30 and 60 px; mil 21 of 29 at 14 px and all at 30 and 60; tld none
// at 14 px (it runs at half resolution, where the target is 7 px) and all at
// 30 and 60.
TEST(BaselineTrackers, FollowAPlainTranslation) {
  for (const char* method : {"kcf", "csrt", "medianflow", "atm"})
    for (int size : {14, 30, 60}) EXPECT_EQ(tracked_frames(method, size, 30), 29) << method << " " << size << " px";
  EXPECT_GE(tracked_frames("mil", 14, 30), 18);
  for (int size : {30, 60}) {
    EXPECT_EQ(tracked_frames("mil", size, 30), 29) << size;
    EXPECT_GE(tracked_frames("tld", size, 30), 27) << size;
  }
}

// Full 1280 x 720 frames of smooth concrete, as the stress sweeps render: with
// OpenCV's defaults medianflow reported the first frame and then nothing
// (recall 0.08 in every sweep); with an 11 x 11 window over 4 levels it
// follows. OpenCV's TLD, whose parameters cannot be set, still follows 0 of 6
// frames here (measured 2026-12-14): the stress tables show it as it ships.
TEST(BaselineTrackers, FollowARenderedDescentOverConcrete) {
  namespace fs = std::filesystem;
  const fs::path scene = testing::fresh_path("baseline_concrete.yaml");
  std::ofstream(scene) << "trajectory: {start_altitude_m: 10, end_altitude_m: 9.7, descent_speed_mps: 1.5,"
                          " offset_start_m: [1.5, -1], offset_end_m: [1.4, -0.9], yaw_deg: 30}\n"
                          "marker: {yaw_deg: 50}\nground: {texture: concrete}\nexposure: {mode: auto}\n";
  tools::RenderOptions render;
  render.scene_path = scene.string();
  render.out_dir = testing::fresh_path("baseline_concrete").string();
  render.quiet = true;
  ASSERT_EQ(tools::run_render(render), 0);
  const auto truth = annotations::read_records((fs::path(render.out_dir) / "groundtruth.jsonl").string());
  ASSERT_GE(truth.size(), 5u);
  for (const char* method : {"medianflow", "kcf"}) {
    auto tracker = make_box_tracker(method);
    int good = 0;
    for (size_t f = 0; f < truth.size(); ++f) {
      const cv::Mat bgr = cv::imread((fs::path(render.out_dir) / truth[f].image).string());
      if (f == 0) {
        tracker->start(bgr, *truth[0].bbox_px);
        continue;
      }
      const auto box = tracker->update(bgr);
      const auto& t = *truth[f].bbox_px;
      if (!box) continue;
      const double iw = std::max(0.0, std::min(t[2], (*box)[2]) - std::max(t[0], (*box)[0]));
      const double ih = std::max(0.0, std::min(t[3], (*box)[3]) - std::max(t[1], (*box)[1]));
      const double inter = iw * ih;
      good += inter / ((t[2] - t[0]) * (t[3] - t[1]) + ((*box)[2] - (*box)[0]) * ((*box)[3] - (*box)[1]) - inter) >= 0.5;
    }
    EXPECT_GE(good, int(truth.size()) - 2) << method << ": " << good << " of " << truth.size() - 1;
  }
}

}  // namespace
}  // namespace ldy::tracker
