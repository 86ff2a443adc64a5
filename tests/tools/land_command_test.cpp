// ldy land's option and scene checks: a bad value is refused before anything
// is flown, and nothing is written.
#include "tools/land_command.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/test_files.h"

namespace ldy::tools {
namespace {

namespace fs = std::filesystem;

TEST(LandCommand, RefusesBadOptionsAndScenesAndWritesNothing) {
  auto refused = [](LandOptions o) {
    o.quiet = true;
    if (o.out_dir.empty()) o.out_dir = testing::fresh_path("land_refused").string();
    const int status = run_land(o);
    EXPECT_FALSE(fs::exists(o.out_dir) && fs::is_directory(o.out_dir) && !fs::is_empty(o.out_dir)) << o.out_dir;
    return status;
  };
  LandOptions o;
  o.runs = 0;
  EXPECT_EQ(refused(o), 2);
  o = {};
  o.start_altitude_m = 1.0;
  EXPECT_EQ(refused(o), 2);
  o = {};
  o.wind_mps = -3.0;
  EXPECT_EQ(refused(o), 2);
  o = {};
  o.latency = "wall";
  EXPECT_EQ(refused(o), 2);
  // Nothing to land on.
  const fs::path scene = testing::fresh_path("no_marker.yaml");
  std::ofstream(scene) << "marker: {enabled: false}\n";
  o = {};
  o.scene_path = scene.string();
  EXPECT_EQ(refused(o), 2);
  // A scene error names the file and the key.
  std::ofstream(scene) << "trajectory: {start_altitud_m: 8}\n";
  EXPECT_EQ(refused(o), 2);
  // An output folder that is not empty.
  const fs::path full = testing::fresh_dir("land_full");
  std::ofstream(full / "keep.txt") << "x";
  o = {};
  o.out_dir = full.string();
  o.quiet = true;
  EXPECT_EQ(run_land(o), 2);
  EXPECT_TRUE(fs::exists(full / "keep.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(full), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace ldy::tools
