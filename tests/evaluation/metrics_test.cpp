// ldy eval's metrics: the ground truth scores perfectly, known perturbations
// give the expected numbers, and broken inputs give clear errors.
#include "evaluation/metrics.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "evaluation/report.h"
#include "tests/test_files.h"

namespace ldy::evaluation {
namespace {

namespace fs = std::filesystem;

// Ten frames: a 40 px marker drifting right, far then close, the last two
// without a visible marker.
std::vector<annotations::FrameRecord> truth_frames() {
  std::vector<annotations::FrameRecord> frames;
  for (int i = 0; i < 10; ++i) {
    annotations::FrameRecord r;
    r.image = "frame_" + std::to_string(i) + ".jpg";
    r.frame = i;
    r.altitude_m = 20.0 - 2.0 * i;
    if (i < 8) {
      const double x = 100 + 10 * i;
      r.center_px = std::array<double, 2>{x, 200};
      r.bbox_px = std::array<double, 4>{x - 20, 180, x + 20, 220};
      r.direction_deg = 30.0 * i;
      r.visible_fraction = 1.0;
    }
    frames.push_back(r);
  }
  return frames;
}

std::vector<Prediction> as_predictions(const std::vector<annotations::FrameRecord>& frames) {
  std::vector<Prediction> p;
  for (const auto& f : frames) p.push_back({f, 10.0, "truth"});
  return p;
}

TEST(Eval, TheGroundTruthAsPredictionsScoresPerfectly) {
  const auto truth = truth_frames();
  const MethodMetrics m = evaluate("truth", truth, as_predictions(truth), false, "truth.jsonl");
  const GroupMetrics& all = m.groups.at("all");
  EXPECT_EQ(all.frames, 10);
  EXPECT_EQ(all.marker_frames, 8);
  for (size_t k = 0; k < iou_thresholds().size(); ++k) {
    EXPECT_DOUBLE_EQ(all.precision(k), 1.0);
    EXPECT_DOUBLE_EQ(all.recall(k), 1.0);
  }
  EXPECT_DOUBLE_EQ(mean_of(all.center_errors_px), 0.0);
  EXPECT_DOUBLE_EQ(mean_of(all.direction_errors_deg), 0.0);
  EXPECT_DOUBLE_EQ(all.direction_unknown_share(), 0.0);
  EXPECT_NEAR(1000.0 / mean_of(all.frame_ms), 100.0, 1e-9);
  // Far (above 10 m) and close split the frames.
  EXPECT_EQ(m.groups.at("far").frames + m.groups.at("close").frames, 10);
}

// Frames 0-3 shifted 10 px right (IoU 30/50 = 0.6) with the direction 10
// degrees off, frame 4 without output, frame 5 without a direction, and a
// box on frame 9, which has no marker.
std::vector<Prediction> perturbed_predictions(const std::vector<annotations::FrameRecord>& truth) {
  auto predictions = as_predictions(truth);
  for (int i = 0; i < 4; ++i) {
    auto& r = predictions[i].record;
    (*r.center_px)[0] += 10;
    (*r.bbox_px)[0] += 10;
    (*r.bbox_px)[2] += 10;
    *r.direction_deg += 350;  // wraps to an error of 10 degrees
  }
  predictions[4].record.center_px.reset();
  predictions[4].record.bbox_px.reset();
  predictions[4].record.direction_deg.reset();
  predictions[5].record.direction_deg.reset();
  predictions[9].record.bbox_px = std::array<double, 4>{0, 0, 10, 10};
  return predictions;
}

// One rule for every score: a box matches at threshold t when IoU >= t. The
// four shifted boxes have IoU 1200 / 2000 = 0.6 exactly: matches at 0.6,
// not at 0.7. ldy track's summary scores the same frames the same way.
TEST(Eval, ABoxMatchesAtItsIouExactlyAndTheTrackSummaryAgrees) {
  const auto truth = truth_frames();
  const auto predictions = perturbed_predictions(truth);
  const MethodMetrics m = evaluate("perturbed", truth, predictions, false, "p.jsonl");
  const GroupMetrics& all = m.groups.at("all");
  EXPECT_EQ(all.true_positives[threshold_index(0.6)], 7);
  EXPECT_EQ(all.true_positives[threshold_index(0.7)], 3);
  EXPECT_EQ(all.outputs_without_marker, 1);
  TrackSummary summary;
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& r = predictions[i].record;
    summary.add(&truth[i], {r.center_px, r.direction_deg, r.bbox_px}, 10.0, false);
  }
  summary.add(nullptr, {}, 10.0, true);  // a frame without ground truth, skipped
  EXPECT_EQ(summary.frames, 11);
  EXPECT_EQ(summary.marker_frames(), 8);
  EXPECT_DOUBLE_EQ(summary.recall(), all.recall_at(0.5));
  EXPECT_EQ(summary.false_outputs(), 1);
  EXPECT_DOUBLE_EQ(summary.mean_center_error_px(), mean_of(all.center_errors_px));
  EXPECT_DOUBLE_EQ(summary.fps(), 1000.0 * 10 / 110);  // 10 frames processed in 110 ms
  EXPECT_THROW(threshold_index(0.55), std::invalid_argument);
}

TEST(Eval, TwoHalvesMergedScoreAsTheWhole) {
  const auto truth = truth_frames();
  const auto predictions = perturbed_predictions(truth);
  const GroupMetrics whole = evaluate("p", truth, predictions, false, "p.jsonl").groups.at("all");
  const std::vector<annotations::FrameRecord> first(truth.begin(), truth.begin() + 5), second(truth.begin() + 5, truth.end());
  GroupMetrics merged = evaluate("p", first, predictions, false, "p.jsonl").groups.at("all");
  merged.merge(evaluate("p", second, predictions, false, "p.jsonl").groups.at("all"));
  EXPECT_EQ(merged.to_json(), whole.to_json());
  EXPECT_EQ(merged.outputs_without_marker, whole.outputs_without_marker);
}

TEST(Eval, KnownPerturbationsGiveTheExpectedNumbers) {
  const auto truth = truth_frames();
  const auto predictions = perturbed_predictions(truth);
  const MethodMetrics m = evaluate("perturbed", truth, predictions, false, "p.jsonl");
  const GroupMetrics& all = m.groups.at("all");
  const size_t at50 = 4, at70 = 6;
  // IoU 0.5: TP = 7 (4 shifted + 3 exact), FP = 1 (frame 9), FN = 1 (frame 4).
  EXPECT_NEAR(all.precision(at50), 7.0 / 8.0, 1e-12);
  EXPECT_NEAR(all.recall(at50), 7.0 / 8.0, 1e-12);
  // IoU 0.7: the four shifted boxes (0.6) fail: TP = 3, FP = 5, FN = 5.
  EXPECT_NEAR(all.precision(at70), 3.0 / 8.0, 1e-12);
  EXPECT_NEAR(all.recall(at70), 3.0 / 8.0, 1e-12);
  // CLE over the 7 frames with a centre: four of 10 px, three of 0.
  EXPECT_NEAR(mean_of(all.center_errors_px), 40.0 / 7.0, 1e-12);
  EXPECT_NEAR(median_of(all.center_errors_px), 10.0, 1e-12);
  // PDE: asked on 7 frames, known on 6: four errors of 10 degrees, two of 0.
  EXPECT_EQ(all.direction_asked, 7);
  EXPECT_NEAR(mean_of(all.direction_errors_deg), 40.0 / 6.0, 1e-9);
  EXPECT_NEAR(all.direction_unknown_share(), 1.0 / 7.0, 1e-12);
}

// Frames of 10, 30, 60, 100 and 200 px markers: each lands in its band with
// its own centre and direction errors, and a flipped heading counts above 20.
TEST(Eval, CentreAndDirectionByMarkerWidth) {
  std::vector<annotations::FrameRecord> truth;
  std::vector<Prediction> predictions;
  const double widths[] = {10, 30, 60, 100, 200, 200};
  for (int i = 0; i < 6; ++i) {
    annotations::FrameRecord t;
    t.image = "w" + std::to_string(i) + ".jpg";
    t.frame = i;
    const double w = widths[i];
    t.center_px = std::array<double, 2>{300, 300};
    t.bbox_px = std::array<double, 4>{300 - w / 2, 300 - w / 2, 300 + w / 2, 300 + w / 2};
    t.marker_width_px = w;
    t.direction_deg = 10.0;
    t.visible_fraction = 1.0;
    truth.push_back(t);
    annotations::FrameRecord p = t;
    p.center_px = std::array<double, 2>{300 + 0.1 * (i + 1), 300};  // 0.1, 0.2, ... px off
    if (i == 1) p.direction_deg.reset();                                // 30 px: no direction
    if (i == 5) p.direction_deg = 190.0;                                // a flip
    predictions.push_back({p, 10.0, "m"});
  }
  const GroupMetrics all = evaluate("m", truth, predictions, false, "m.jsonl").groups.at("all");
  ASSERT_EQ(all.bands.size(), width_bands().size());
  auto band = [&](const std::string& name) -> const WidthBand& {
    for (const WidthBand& b : all.bands)
      if (b.name() == name) return b;
    throw std::runtime_error("no band " + name);
  };
  EXPECT_TRUE(band("0-7").center_errors_px.empty());
  ASSERT_EQ(band("7-20").center_errors_px.size(), 1u);
  EXPECT_NEAR(band("7-20").center_errors_px[0], 0.1, 1e-9);
  EXPECT_NEAR(band("20-40").center_errors_px[0], 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(band("20-40").direction_known_share(), 0.0);
  EXPECT_NEAR(band("40-80").center_errors_px[0], 0.3, 1e-9);
  EXPECT_NEAR(band("80-150").center_errors_px[0], 0.4, 1e-9);
  ASSERT_EQ(band("150+").center_errors_px.size(), 2u);
  EXPECT_DOUBLE_EQ(band("150+").direction_known_share(), 1.0);
  EXPECT_EQ(band("150+").direction_errors_above(20.0), 1);
  EXPECT_EQ(band("80-150").direction_errors_above(20.0), 0);
  const auto json = all.to_json();
  ASSERT_EQ(json["by_marker_width"].size(), 6u);
  EXPECT_EQ(json["by_marker_width"][5]["band_px"], "150+");
  EXPECT_EQ(json["by_marker_width"][5]["pde_deg"]["above_20_deg"], 1);
}

TEST(Eval, MissingFramesAreAnErrorOrMissesWhenAsked) {
  const auto truth = truth_frames();
  auto predictions = as_predictions(truth);
  predictions.erase(predictions.begin() + 3);
  try {
    evaluate("m", truth, predictions, false, "short.jsonl");
    FAIL() << "no error for a missing frame";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.jsonl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("frame_3.jpg"), std::string::npos);
  }
  const MethodMetrics m = evaluate("m", truth, predictions, true, "short.jsonl");
  EXPECT_EQ(m.missing_frames, 1);
  EXPECT_NEAR(m.groups.at("all").recall_at(0.5), 7.0 / 8.0, 1e-12);
}

TEST(Eval, BrokenPredictionLinesNameTheFileAndLine) {
  const fs::path path = ldy::testing::fresh_path("broken.jsonl");
  std::ofstream(path) << "{\"image\": \"a.jpg\", \"bbox_px\": [0, 0, 5, 5]}\n{\"image\": \"b.jpg\", \"bbox_px\": [1, 2]\n";
  try {
    read_predictions(path.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.jsonl:2"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::trunc) << "{\"image\": \"a.jpg\"}\n{\"image\": \"b.jpg\", \"bbox_px\": [1, 2, 3]}\n";
  try {
    read_predictions(path.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.jsonl:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bbox_px"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::trunc) << "{\"image\": \"a.jpg\"}\n{\"image\": \"a.jpg\"}\n";
  EXPECT_THROW(read_predictions(path.string()), std::runtime_error);
}

TEST(Eval, TheReportHasTablesAndPlots) {
  const auto truth = truth_frames();
  const fs::path out = ldy::testing::fresh_path("report");
  const std::string md =
      write_report(out.string(), "data",
                   {evaluate("truth", truth, as_predictions(truth), false, "t"),
                    evaluate("perturbed", truth, perturbed_predictions(truth), false, "p")});
  // Tables 7-8 (far, close, all; P and R at IoU 0.5). Perturbed: far 4 of 5
  // found, no false box; close 3 of 3 and the box on frame 9; all 7/8 and 7/8.
  EXPECT_NE(md.find("| truth | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| perturbed | 1.00 | 0.80 | 0.75 | 1.00 | 0.88 | 0.88 |"), std::string::npos) << md;
  // Centre error over the 7 frames it boxed: 4 at 10 px, 3 at 0: mean 5.71, median 10.
  EXPECT_NE(md.find("| perturbed | all | 7 | 5.71 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| perturbed | 6 | 6.67 |"), std::string::npos) << md;  // direction: 4 x 10 deg, 2 x 0
  EXPECT_NE(md.find("| truth | 100.0 |"), std::string::npos) << md;         // 10 ms a frame

  std::ifstream in(out / "metrics.json");
  const auto json = nlohmann::json::parse(in);
  ASSERT_EQ(json["methods"].size(), 2u);
  EXPECT_EQ(json["methods"][1]["name"], "perturbed");
  EXPECT_EQ(json["iou_thresholds"].size(), 9u);
  const auto& pr = json["methods"][1]["groups"]["all"]["precision_recall"];
  ASSERT_EQ(pr.size(), 9u);
  EXPECT_DOUBLE_EQ(pr[4]["iou"].get<double>(), 0.5);
  EXPECT_EQ(pr[4]["tp"], 7);
  EXPECT_EQ(pr[4]["fp"], 1);
  EXPECT_EQ(pr[4]["fn"], 1);
  EXPECT_EQ(pr[6]["tp"], 3);  // IoU 0.7: the shifted boxes (0.6) no longer count

  for (const char* f : {"precision_iou.png", "recall_iou.png", "cle_cdf.png", "cle_altitude.png",
                        "recall_altitude.png", "pde_cdf.png"}) {
    auto image = OIIO::ImageInput::open((out / f).string());
    ASSERT_TRUE(image) << f << ": " << OIIO::geterror();
    const OIIO::ImageSpec& spec = image->spec();
    EXPECT_EQ(spec.width, 900) << f;
    EXPECT_EQ(spec.height, 560) << f;
    ASSERT_EQ(spec.nchannels, 3) << f;
    std::vector<uint8_t> pixels(size_t(spec.width) * spec.height * 3);
    ASSERT_TRUE(image->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, pixels.data())) << f;
    // Axes, labels and two series: a plot, not a blank page.
    size_t inked = 0;
    for (size_t i = 0; i < pixels.size(); i += 3) inked += (pixels[i] < 200 || pixels[i + 1] < 200 || pixels[i + 2] < 200);
    EXPECT_GT(inked, 2000u) << f;
  }
}

}  // namespace
}  // namespace ldy::evaluation
