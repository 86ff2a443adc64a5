// Closed-loop landings, rendered and tracked with the shipped model: a short
// calm landing, a marker covered for a second, and the same seed twice.
#include "landing/landing_run.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "landing/landing_report.h"
#include "scenes/scene_loader.h"

namespace ldy::landing {
namespace {

render::SceneDescription short_landing() {
  return scenes::load_scene_file(std::string(LDY_SOURCE_DIR) + "/tests/landing/short-landing.yaml").description;
}

tracker::Detector& shipped_detector() {
  static tracker::Detector detector(std::string(LDY_SOURCE_DIR) + "/models/lightdenseyolo.onnx");
  return detector;
}

TEST(Landing, AShortCalmLandingTouchesDownWithin10CmAndTurnedToTheWedge) {
  std::vector<Stage> stages;
  const LandingSummary s = fly_landing(short_landing(), shipped_detector(), LandingOptions{},
                                       [&](const LandingFrame& f, const cv::Mat*) {
                                         if (stages.empty() || stages.back() != f.stage) stages.push_back(f.stage);
                                       });
  ASSERT_EQ(s.outcome, Outcome::kLanded);
  // ldy land on this scene (run 0, a seed derived from 31) at d692128: 3.9 cm, heading 0.00 deg.
  EXPECT_LT(s.touchdown_error_m, 0.10);
  ASSERT_TRUE(s.heading_error_deg);
  EXPECT_LT(std::abs(*s.heading_error_deg), 3.0);  // it started 40 deg off
  EXPECT_EQ(s.lost_events, 0);
  EXPECT_LT(s.time_s, 20.0);
  EXPECT_GT(s.frames_detected, s.frames_taken / 2);
  // Every stage of a clean landing, in order (it starts 1.3 m off, inside
  // the 1.5 m cone at 8 m: no centring first).
  const std::vector<Stage> expected_order = {Stage::kAcquire, Stage::kDescend, Stage::kAlign, Stage::kFinal};
  size_t k = 0;
  for (Stage stage : stages)
    if (k < expected_order.size() && stage == expected_order[k]) ++k;
  EXPECT_EQ(k, expected_order.size());
}

TEST(Landing, AMarkerCoveredForASecondIsHeldOverAndReacquired) {
  LandingOptions options;
  options.cover = CoverEvent{};
  options.cover->at_altitude_m = 6.0;
  options.cover->duration_s = 1.0;
  bool held = false, detected_after_cover = false, covered_seen = false;
  const LandingSummary s =
      fly_landing(short_landing(), shipped_detector(), options, [&](const LandingFrame& f, const cv::Mat*) {
        if (f.covered) covered_seen = true;
        if (f.stage == Stage::kHold) held = true;
        if (covered_seen && !f.covered && f.track && f.track->state == tracker::TrackState::kDetected)
          detected_after_cover = true;
        // While the box covers it, the tracker does not claim to see the marker.
        if (f.covered && f.track) {
          EXPECT_NE(f.track->state, tracker::TrackState::kDetected) << "frame " << f.frame;
        }
      });
  EXPECT_TRUE(covered_seen);
  EXPECT_TRUE(held);
  EXPECT_TRUE(detected_after_cover);
  EXPECT_GE(s.lost_events, 1);
  ASSERT_EQ(s.outcome, Outcome::kLanded);
  EXPECT_LT(s.touchdown_error_m, 0.10);
}

TEST(Landing, TheSameSeedFliesTheSameTrajectory) {
  render::SceneDescription scene = short_landing();
  scene.wind.mean_mps = 4.0;  // gusts and sensors both drawn from the seed
  LandingOptions options;
  options.max_time_s = 2.5;  // acquisition, centring and descent: 76 frames
  auto fly = [&](const render::SceneDescription& sc) {
    std::string lines;
    const LandingSummary s = fly_landing(sc, shipped_detector(), options,
                                         [&](const LandingFrame& f, const cv::Mat*) { lines += frame_json(f).dump() + "\n"; });
    return lines + summary_json(s).dump();
  };
  const std::string first = fly(scene), second = fly(scene);
  EXPECT_EQ(first, second);
  EXPECT_GT(first.size(), 10000u);
  scene.seed += 1;
  EXPECT_NE(fly(scene), first);
}

}  // namespace
}  // namespace ldy::landing
