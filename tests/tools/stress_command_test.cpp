// ldy stress end to end on the ends of two sweeps: the files appear, the
// AprilTag sheet is found at 10 m and lost at 120 m (11 px at 62 m is its
// limit: measurements.md), and kcf and ldy-nopc give their measured figures.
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
  // kcf (from the first frame's true box) and ldy without a centre refinement
  // (the box centre). Measured 2026-12-15: kcf recall 1.00 / 0.75 at 10 / 120 m,
  // centre error 2.86 px at 10 m, 0.92 / 1.27 px at wind 0 / 9 m/s; ldy-nopc
  // 1.00 / 0.75, 1.65 px at 10 m, 0.85 / 1.20 px in the wind.
  for (const char* method : {"kcf", "ldy-nopc"}) {
    const auto& altitude = report["sweeps"]["altitude"][method];
    ASSERT_EQ(altitude.size(), 2u) << method;
    EXPECT_EQ(altitude[0]["recall"], 1.0) << method;
    EXPECT_LT(altitude[0]["cle_px"].get<double>(), 4.0) << method;
    EXPECT_GE(altitude[1]["recall"].get<double>(), 0.5) << method << " at 120 m";
    const auto& wind = report["sweeps"]["wind"][method];
    ASSERT_EQ(wind.size(), 2u) << method;
    for (const auto& point : wind) {
      EXPECT_EQ(point["recall"], 1.0) << method << " wind " << point["value"];
      EXPECT_LT(point["cle_px"].get<double>(), 2.0) << method << " wind " << point["value"];
    }
    EXPECT_EQ(report["breaking_points"][method]["recall_below_0.5"], "–") << method;
  }
  EXPECT_NE(ldy::testing::slurp(out / "stress.md").find("Breaking points"), std::string::npos);
}

TEST(Stress, AnUnknownSweepIsAnError) {
  StressOptions o;
  o.out_dir = ldy::testing::fresh_path("stress_bad").string();
  o.sweeps = {"altitude", "rain"};
  o.quiet = true;
  EXPECT_EQ(run_stress(o), 2);  // refused before anything is rendered
}

}  // namespace
}  // namespace ldy::tools
