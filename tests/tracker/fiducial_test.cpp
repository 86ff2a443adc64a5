// The fiducial baselines: AprilTag 36h11 and ArUco sheets rendered in place
// of the landing marker are found by their own detectors, at the sheet's
// centre; and an unknown tag id is a scene error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scenes/scene_loader.h"
#include "tests/test_files.h"
#include "tools/render_command.h"
#include "tools/track_command.h"
#include "evaluation/metrics.h"

namespace ldy::tracker {
namespace {

using evaluation::TrackSummary;

namespace fs = std::filesystem;

TrackSummary render_and_find(const std::string& type, double altitude) {
  const fs::path dir = ldy::testing::fresh_dir("tag_" + type);
  const fs::path scene = dir / "scene.yaml";
  std::ofstream(scene) << "name: tag\nseed: 5\ntrajectory: {start_altitude_m: " << altitude
                       << ", end_altitude_m: " << altitude - 0.5
                       << ", descent_speed_mps: 6, offset_start_m: [1, 0.5], offset_end_m: [1, 0.5], yaw_deg: 10}\n"
                       << "marker: {type: " << type << ", yaw_deg: 33}\nground: {texture: grass}\n";
  tools::RenderOptions render;
  render.scene_path = scene.string();
  render.out_dir = (dir / "frames").string();
  render.quiet = true;
  EXPECT_EQ(tools::run_render(render), 0);
  tools::TrackOptions track;
  track.input = render.out_dir;
  track.out = (dir / "found.jsonl").string();
  track.method = type;
  track.quiet = true;
  TrackSummary summary;
  EXPECT_EQ(tools::run_track(track, &summary), 0);
  return summary;
}

TEST(Fiducials, AprilTagIsFoundAtTheSheetCentre) {
  const TrackSummary s = render_and_find("apriltag", 20.0);
  EXPECT_EQ(s.recall(), 1.0);
  EXPECT_LT(s.mean_center_error_px(), 0.5);  // measured 0.08 px at 30 m
}

TEST(Fiducials, ArucoIsFoundAtTheSheetCentre) {
  const TrackSummary s = render_and_find("aruco", 20.0);
  EXPECT_EQ(s.recall(), 1.0);
  EXPECT_LT(s.mean_center_error_px(), 0.8);  // measured 0.39 px at 30 m
}

TEST(Fiducials, AnUnknownTagIdIsASceneError) {
  try {
    scenes::load_scene_text("marker: {type: aruco, tag_id: 70}\n", "tags.yaml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tag_id"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tags.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ldy::tracker
