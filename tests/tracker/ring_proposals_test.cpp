// The native-resolution proposal stage finds the far marker among its first
// few proposals on every ground, where the full frame squashed to 320 x 320
// leaves it a few pixels.
#include "tracker/ring_proposals.h"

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

namespace fs = std::filesystem;

struct Rendered {
  cv::Mat gray;
  annotations::FrameRecord truth;
};

Rendered render_at(double altitude_m, const std::string& ground, uint64_t seed, const std::string& extra = "") {
  const std::string name = "proposals_" + ground + "_" + std::to_string(int(altitude_m)) + "_" + std::to_string(seed);
  const fs::path scene = testing::fresh_path(name + ".yaml");
  std::ofstream(scene) << "seed: " << seed << "\ntrajectory: {start_altitude_m: " << altitude_m
                       << ", end_altitude_m: " << altitude_m - 1
                       << ", descent_speed_mps: 6, offset_start_m: [{uniform: [-12, 12]}, {uniform: [-7, 7]}],"
                          " yaw_deg: {uniform: [0, 360]}}\n"
                          "marker: {yaw_deg: {uniform: [0, 360]}}\nground: {texture: " << ground << "}\n"
                       << "lighting: {time_of_day: afternoon, date: \"2017-07-14\"}\nexposure: {mode: auto}\n"
                       << "sensor: {noise: true}\n" << extra;
  tools::RenderOptions o;
  o.scene_path = scene.string();
  o.out_dir = testing::fresh_path(name).string();
  o.frames = 1;
  o.quiet = true;
  EXPECT_EQ(tools::run_render(o), 0);
  Rendered r;
  const cv::Mat bgr = cv::imread((fs::path(o.out_dir) / "frame_00000.jpg").string());
  cv::transform(bgr, r.gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  r.truth = annotations::read_records((fs::path(o.out_dir) / "groundtruth.jsonl").string()).at(0);
  return r;
}

// The rank of the first proposal within a third of the marker's width of its
// true centre; -1 if none.
int rank_of_marker(const Rendered& r, std::vector<RingProposal>* out = nullptr) {
  const auto proposals = RingProposer().find(r.gray);
  if (out) *out = proposals;
  const auto& c = *r.truth.center_px;
  for (size_t i = 0; i < proposals.size(); ++i)
    if (std::hypot(proposals[i].center_px[0] - c[0], proposals[i].center_px[1] - c[1]) <
        std::max(2.0, *r.truth.marker_width_px / 3))
      return int(i);
  return -1;
}

// Three realisations (marker and drone yaw, offset) per ground and altitude.
std::vector<int> ranks_at(const std::string& ground, int altitude) {
  std::vector<int> ranks;
  for (uint64_t seed : {1, 2, 3}) {
    const Rendered r = render_at(altitude, ground, seed);
    EXPECT_TRUE(r.truth.center_px && r.truth.visible_fraction > 0.99) << "the scene should show the whole marker";
    std::vector<RingProposal> proposals;
    ranks.push_back(rank_of_marker(r, &proposals));
    if (ranks.back() >= 0) {
      EXPECT_LE(proposals[ranks.back()].width_px, 1.3 * *r.truth.marker_width_px) << ground << " " << altitude;
    }
  }
  return ranks;
}

class FarMarker : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

// Measured (2026-12-14): rank 0 or 1 on every ground and seed at 20, 50 and
// 70 m (the rank-0 proposal at 50 m is often a texture blob the network then
// rejects).
TEST_P(FarMarker, IsAmongTheFirstTwoProposalsTo70m) {
  const auto& [ground, altitude] = GetParam();
  for (int rank : ranks_at(ground, altitude)) {
    EXPECT_GE(rank, 0) << ground << " " << altitude << " m";
    EXPECT_LE(rank, 2) << ground << " " << altitude << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(Grounds, FarMarker,
                         ::testing::Combine(::testing::Values("concrete", "grass", "asphalt"),
                                            ::testing::Values(20, 50, 70)));

// At 100 m (6.8 px) the ring is two pixels across: measured, rank 0 on
// concrete for every seed, and 5 of the 9 realisations found in the first 4.
TEST(FarMarkerAt100m, IsFoundOnConcreteAndOnMostOtherGrounds) {
  for (int rank : ranks_at("concrete", 100)) EXPECT_EQ(rank, 0);
  int found = 0;
  for (const char* ground : {"concrete", "grass", "asphalt"})
    for (int rank : ranks_at(ground, 100)) found += rank >= 0 && rank < 4;
  EXPECT_GE(found, 5);
}

}  // namespace
}  // namespace ldy::tracker
