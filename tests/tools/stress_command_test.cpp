// ldy stress end to end on the ends of two sweeps: the files appear, and the
// AprilTag sheet is found at 10 m and lost at 120 m (11 px at 62 m is its
// limit: measurements.md).
#include "tools/stress_command.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/test_files.h"

namespace ldy::tools {
namespace {

namespace fs = std::filesystem;

TEST(Stress, QuickSweepsWriteTablesPlotsAndBreakingPoints) {
  StressOptions o;
  o.out_dir = ldy::testing::fresh_path("stress").string();
  o.methods = {"ldy-nopc", "kcf", "apriltag"};
  o.sweeps = {"altitude", "wind"};
  o.frames = 4;
  o.quick = true;
  o.quiet = true;
  ASSERT_EQ(run_stress(o), 0);
  const fs::path out(o.out_dir);
  for (const char* f : {"stress.md", "stress.json", "altitude_recall.png", "altitude_cle.png", "wind_recall.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto report = nlohmann::json::parse(ldy::testing::slurp(out / "stress.json"));
  const auto& apriltag = report["sweeps"]["altitude"]["apriltag"];
  ASSERT_EQ(apriltag.size(), 2u);
  EXPECT_EQ(apriltag[0]["value"], 10.0);
  EXPECT_EQ(apriltag[0]["recall"], 1.0);
  EXPECT_EQ(apriltag[1]["value"], 120.0);
  EXPECT_EQ(apriltag[1]["recall"], 0.0);
  EXPECT_EQ(report["breaking_points"]["apriltag"]["recall_below_0.5"], "120 m");
  EXPECT_NE(ldy::testing::slurp(out / "stress.md").find("Breaking points"), std::string::npos);
}

TEST(Stress, AnUnknownSweepIsAnError) {
  StressOptions o;
  o.out_dir = ldy::testing::fresh_path("stress_bad").string();
  o.sweeps = {"altitude", "rain"};
  o.quiet = true;
  EXPECT_EQ(run_stress(o), 1);
}

}  // namespace
}  // namespace ldy::tools
