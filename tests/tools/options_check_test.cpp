// Each command's options struct checks itself: defaults pass, and a bad
// field throws std::invalid_argument naming the option.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tools/eval_command.h"
#include "tools/land_command.h"
#include "tools/render_command.h"
#include "tools/stress_command.h"
#include "tools/track_command.h"

namespace ldy::tools {
namespace {

template <typename Options>
std::string refusal(const Options& o) {
  try {
    o.check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(OptionsCheck, TrackNamesTheBadOption) {
  TrackOptions o;
  EXPECT_EQ(refusal(o), "");
  o.method = "yolo";
  EXPECT_EQ(refusal(o).rfind("--method must be one of ldy, ", 0), 0u) << refusal(o);
  o = TrackOptions{};
  o.fps = std::nan("");
  EXPECT_EQ(refusal(o), "--fps must be a frame rate above 0 and at most 10000");
  o = TrackOptions{};
  o.method = "kcf", o.latency = "model";
  EXPECT_EQ(refusal(o), "--latency model: the cost model covers the ldy methods only, not kcf");
}

TEST(OptionsCheck, RenderLandEvalAndStressNameTheBadOption) {
  RenderOptions render;
  EXPECT_EQ(refusal(render), "");
  render.stride = 0;
  EXPECT_EQ(refusal(render), "--frames and --stride must be >= 1, --first >= 0");
  render = RenderOptions{};
  render.threads = 100000;
  EXPECT_EQ(refusal(render), "--threads must be from 0 (all cores) to 256");

  LandOptions land;
  EXPECT_EQ(refusal(land), "");
  land.wind_mps = 25.0;
  EXPECT_EQ(refusal(land), "--wind-mps must be from 0 to 20");

  EvalOptions eval;
  EXPECT_EQ(refusal(eval), "give at least one --pred file");
  eval.predictions = {"a.jsonl", "b.jsonl"};
  eval.names = {"a"};
  EXPECT_EQ(refusal(eval), "give one --name per --pred file, or none");

  StressOptions stress;
  EXPECT_EQ(refusal(stress), "--out is required");
  stress.out_dir = "report";
  EXPECT_EQ(refusal(stress), "");
  stress.methods = {"ldy", "yolo"};
  EXPECT_EQ(refusal(stress).rfind("--methods: 'yolo' is not one of ldy, ", 0), 0u) << refusal(stress);
}

}  // namespace
}  // namespace ldy::tools
