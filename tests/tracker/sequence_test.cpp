// Deterministic tracker tests: sequences rendered with fixed seeds
// (tests/tracker/sequences/*.yaml), tracked with the shipped model
// (models/lightdenseyolo.onnx), scored against their ground truth.
//
// Each threshold is the figure the shipped model measured on this machine,
// with a margin; the measured figure is written beside it. A retrained model
// changes them: rerun with LDY_PRINT_FIGURES=1 and update both.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "tests/test_files.h"
#include "scenes/scene_loader.h"
#include "tools/render_command.h"
#include "tools/track_command.h"
#include "evaluation/metrics.h"

namespace ldy::tracker {
namespace {

using evaluation::TrackSummary;

namespace fs = std::filesystem;

struct Expectation {
  const char* sequence;
  double min_recall;                 // IoU >= 0.5 on frames with a visible marker
  double max_mean_center_error_px;
  double max_median_direction_error_deg;  // < 0: the direction is not asked (small boxes)
  double min_direction_known;        // share of frames with a direction, when asked
  int seeds = 1;                     // renderings pooled: the scene's seed and the next ones
};

void PrintTo(const Expectation& e, std::ostream* os) { *os << e.sequence; }

struct Tracked {
  TrackSummary summary;
  std::vector<nlohmann::json> lines;
  std::vector<annotations::FrameRecord> truth;
};

Tracked render_and_track(const std::string& name, const std::string& method = "ldy",
                         std::optional<uint64_t> seed = std::nullopt) {
  const std::string tag = seed ? "_" + std::to_string(*seed) : "";
  const fs::path dir = ldy::testing::fresh_dir("seq_" + name + "_" + method + tag);
  tools::RenderOptions render;
  render.scene_path = std::string(LDY_SOURCE_DIR) + "/tests/tracker/sequences/" + name + ".yaml";
  render.out_dir = (dir / "frames").string();
  render.quiet = true;
  render.seed = seed;
  EXPECT_EQ(tools::run_render(render), 0);
  tools::TrackOptions track;
  track.model = std::string(LDY_SOURCE_DIR) + "/models/lightdenseyolo.onnx";
  track.input = render.out_dir;
  track.out = (dir / "results.jsonl").string();
  track.method = method;
  track.quiet = true;
  Tracked t;
  EXPECT_EQ(tools::run_track(track, &t.summary), 0);
  std::ifstream in(track.out);
  for (std::string line; std::getline(in, line);) t.lines.push_back(nlohmann::json::parse(line));
  t.truth = annotations::read_records((fs::path(render.out_dir) / "groundtruth.jsonl").string());
  if (std::getenv("LDY_PRINT_FIGURES"))
    std::printf("[figures] %s%s %s: recall %.3f, centre error mean %.2f median %.2f px, direction error median %.2f deg "
                "known %.2f, false outputs %d, %d frames\n",
                name.c_str(), tag.c_str(), method.c_str(), t.summary.recall(), t.summary.mean_center_error_px(),
                t.summary.median_center_error_px(), t.summary.median_direction_error_deg(),
                t.summary.direction_known_share(), t.summary.false_outputs(), t.summary.frames);
  return t;
}

class TrackedSequence : public ::testing::TestWithParam<Expectation> {};

TEST_P(TrackedSequence, MeetsTheShippedModelsFigures) {
  const Expectation e = GetParam();
  TrackSummary summary;
  if (e.seeds == 1) {
    summary = render_and_track(e.sequence).summary;
  } else {
    const uint64_t first = scenes::load_scene_file(std::string(LDY_SOURCE_DIR) + "/tests/tracker/sequences/" +
                                                   e.sequence + ".yaml")
                               .description.seed;
    for (int i = 0; i < e.seeds; ++i) summary.merge(render_and_track(e.sequence, "ldy", first + uint64_t(i)).summary);
    if (std::getenv("LDY_PRINT_FIGURES"))
      std::printf("[figures] %s, %d seeds pooled: recall %.3f, centre error mean %.2f px\n", e.sequence, e.seeds,
                  summary.recall(), summary.mean_center_error_px());
  }
  EXPECT_GE(summary.recall(), e.min_recall);
  EXPECT_LE(summary.mean_center_error_px(), e.max_mean_center_error_px);
  if (e.max_median_direction_error_deg >= 0) {
    EXPECT_LE(summary.median_direction_error_deg(), e.max_median_direction_error_deg);
    EXPECT_GE(summary.direction_known_share(), e.min_direction_known);
  }
}

// Thresholds: see the header comment. Measured figures in the comments.
INSTANTIATE_TEST_SUITE_P(
    Sequences, TrackedSequence,
    // Measured with models/lightdenseyolo.onnx (the far-range fine-tuning, step 6937), this
    // machine, 2026-12-15, with the pattern fit and the heading filter:
    //   far        five seeds (101-105) pooled: recall 1.000, CLE mean 0.06 px, direction median
    //              0.36-0.69 deg, known on 100 % of frames. The model of step 1875 with the same
    //              tracker: 0.955 and 0.22 px; with the full frame at 320 only: 0.774.
    //   far70      a 70 m start (9.8-10.7 px), five seeds pooled: recall 0.994, CLE mean 0.17 px,
    //              direction median per seed 0.7-2.5 deg, known on 0.97-1.00 of frames (step
    //              1875: 0.884, 0.56 px, known on 0.41-1.00).
    //   close      recall 1.000, CLE mean 0.04 px, direction median 0.06 deg, known on 100 %
    //              (before the fit: 3.11 px, known on 38 %)
    //   morning    recall 1.000, CLE mean 0.03 px, direction median 0.35 deg, known 100 %
    //   afternoon  recall 1.000, CLE mean 0.02 px, direction median 0.42 deg, known 100 %
    //   evening    recall 1.000, CLE mean 0.03 px, direction median 0.34 deg, known 100 %
    //   wind       recall 1.000, CLE mean 0.41 px, direction median 0.12 deg, known 100 %
    ::testing::Values(Expectation{"far", 0.95, 0.15, 1.0, 0.95, 5}, Expectation{"far70", 0.95, 0.35, 3.0, 0.9, 5},
                      Expectation{"close", 0.95, 0.1, 0.2, 0.95},
                      Expectation{"morning", 0.95, 0.1, 0.75, 0.95}, Expectation{"afternoon", 0.95, 0.1, 0.75, 0.95},
                      Expectation{"evening", 0.95, 0.1, 0.75, 0.95}, Expectation{"wind", 0.95, 0.6, 0.3, 0.95}),
    [](const ::testing::TestParamInfo<Expectation>& info) { return std::string(info.param.sequence); });

TEST(TrackedSequence, TheDecoyNeverCapturesTheTrack) {
  const Tracked t = render_and_track("decoy");
  // The decoy is 3 m (over 100 px) from the marker: no output centre may be near it.
  double worst = 0.0;
  for (size_t i = 0; i < t.lines.size(); ++i) {
    if (t.lines[i]["center_px"].is_null() || !t.truth[i].center_px) continue;
    const auto c = t.lines[i]["center_px"].get<std::array<double, 2>>();
    worst = std::max(worst, std::hypot(c[0] - (*t.truth[i].center_px)[0], c[1] - (*t.truth[i].center_px)[1]));
  }
  if (std::getenv("LDY_PRINT_FIGURES")) std::printf("[figures] decoy: worst centre error %.2f px\n", worst);
  EXPECT_LT(worst, 1.0);                // measured 0.07 px (2.54 before the pattern fit)
  EXPECT_GE(t.summary.recall(), 0.9);   // measured 1.000
}

TEST(TrackedSequence, AWhiteRingAndADiscWithoutAMarkerGiveNoBox) {
  // 52 frames, 90 m to 30 m over concrete, one frame in five: the ring (1.2 m)
  // and the disc pass the acquisition now and then, but their tracks are weak
  // (confidence 0.05-0.25), and from 20 px they show no wedge.
  const Tracked t = render_and_track("look-alikes");
  ASSERT_EQ(t.summary.marker_frames(), 0);
  ASSERT_EQ(t.summary.frames, 52);
  if (std::getenv("LDY_PRINT_FIGURES")) std::printf("[figures] look-alikes: %d false outputs\n", t.summary.false_outputs());
  // Measured 0 (43 before weak tracks were hidden; 0 also since a track is
  // shown only once its wedge is seen).
  EXPECT_EQ(t.summary.false_outputs(), 0);
}

TEST(TrackedSequence, APredictedTrackBridgesAShortFullOcclusionAndReacquires) {
  const Tracked t = render_and_track("occlusion");
  int hidden = 0, predicted_while_hidden = 0, visible_after = 0, found_after = 0;
  bool seen_hidden = false;
  for (size_t i = 0; i < t.lines.size(); ++i) {
    const double visible = t.truth[i].visible_fraction;
    if (visible == 0.0) {
      seen_hidden = true;
      ++hidden;
      if (t.lines[i]["state"] == "predicted") ++predicted_while_hidden;
    } else if (seen_hidden && visible > 0.9) {
      ++visible_after;
      if (t.lines[i]["state"] == "detected") ++found_after;
    }
  }
  if (std::getenv("LDY_PRINT_FIGURES"))
    std::printf("[figures] occlusion: predicted on %d of %d hidden frames, detected on %d of %d after\n",
                predicted_while_hidden, hidden, found_after, visible_after);
  ASSERT_GT(hidden, 10);
  ASSERT_GT(visible_after, 3);
  EXPECT_GE(static_cast<double>(predicted_while_hidden) / hidden, 0.9);  // measured 17 of 17
  EXPECT_GE(static_cast<double>(found_after) / visible_after, 0.75);     // measured 4 of 4
}

}  // namespace
}  // namespace ldy::tracker
