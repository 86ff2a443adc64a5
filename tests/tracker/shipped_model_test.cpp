// The shipped model file as readers other than ldy take it: onnxruntime runs
// it at every input size the tracker feeds (its dimensions are symbolic) and
// agrees with OpenCV DNN; its metadata says how inputs are scaled; and the
// model card's figures are the file's own.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "tests/test_files.h"
#include "tests/test_process.h"
#include "tracker/detector.h"
#include "tracker/onnx_metadata.h"

namespace ldy::tracker {
namespace {

namespace fs = std::filesystem;

const std::string kModel = std::string(LDY_SOURCE_DIR) + "/models/lightdenseyolo.onnx";
const std::string kOnnxRuntime = std::string(LDY_SOURCE_DIR) + "/.deps/onnxruntime";

std::string metadata(const std::string& key) {
  for (const auto& [k, v] : read_onnx_summary(kModel).metadata)
    if (k == key) return v;
  return "";
}

TEST(ShippedModel, OnnxRuntimeRunsItAtEveryTrackerSizeAndAgreesWithOpenCvDnn) {
  if (!fs::exists(kOnnxRuntime + "/node_modules/onnxruntime-node/package.json"))
    GTEST_SKIP() << "onnxruntime-node is not in .deps/onnxruntime: run scripts/install-deps.sh";
  Detector detector(kModel);
  const std::vector<int> sizes = {96, 128, 160, 320};
  std::string command = "node " + std::string(LDY_SOURCE_DIR) + "/tests/tracker/onnxruntime_run.js " +
                        kOnnxRuntime + " " + kModel;
  std::vector<cv::Mat> expected;
  cv::RNG rng(17);
  for (int size : sizes) {
    const int shape[4] = {1, 3, size, size};
    cv::Mat blob(4, shape, CV_32F);
    rng.fill(blob, cv::RNG::UNIFORM, 0.0, 1.0);
    const fs::path in = testing::fresh_path("ort_in_" + std::to_string(size) + ".f32");
    std::ofstream(in, std::ios::binary).write(reinterpret_cast<const char*>(blob.ptr<float>()),
                                              std::streamsize(blob.total() * sizeof(float)));
    command += " " + std::to_string(size) + " " + in.string() + " " +
               testing::fresh_path("ort_out_" + std::to_string(size) + ".f32").string();
    expected.push_back(detector.forward(blob).clone());
  }
  const testing::ProcessResult run = testing::run_command(command);
  ASSERT_EQ(run.status, 0) << run.output;
  const std::string& printed = run.output;
  const auto dims = nlohmann::json::parse(printed);
  for (size_t i = 0; i < sizes.size(); ++i) {
    const int grid = sizes[i] / 16;
    EXPECT_EQ(dims[i], nlohmann::json({1, 30, grid, grid})) << sizes[i];
    const std::string out = testing::slurp(testing::scratch_folder() / ("ort_out_" + std::to_string(sizes[i]) + ".f32"));
    ASSERT_EQ(out.size(), expected[i].total() * sizeof(float)) << sizes[i];
    const float* a = reinterpret_cast<const float*>(out.data());
    const float* b = expected[i].ptr<float>();
    double scale = 0.0, worst = 0.0;
    for (size_t k = 0; k < expected[i].total(); ++k) scale = std::max(scale, double(std::abs(b[k])));
    for (size_t k = 0; k < expected[i].total(); ++k) worst = std::max(worst, std::abs(double(a[k]) - b[k]) / scale);
    EXPECT_LT(worst, 1e-4) << "input " << sizes[i];
  }
}

TEST(ShippedModel, MetadataSaysHowInputsAreScaledAndLaidOut) {
  Detector detector(kModel);
  for (const auto& [key, value] : detector.spec().io_metadata()) EXPECT_EQ(metadata(key), value) << key;
  EXPECT_NE(metadata("ldy.input_scale").find("pixel / 255"), std::string::npos);
  EXPECT_NE(metadata("ldy.input_channels").find("mean of R, G and B"), std::string::npos);
}

TEST(ShippedModel, TheModelCardGivesTheFilesAnchorsAndTrainingImages) {
  const std::string card = testing::slurp(std::string(LDY_SOURCE_DIR) + "/models/README.md");
  Detector detector(kModel);
  std::string anchors;
  char text[64];
  for (const auto& a : detector.spec().anchors) {
    std::snprintf(text, sizeof text, "%s%.2f × %.2f", anchors.empty() ? "" : ", ", a.width_cells, a.height_cells);
    anchors += text;
  }
  // The card's line may wrap: compare with runs of whitespace made one space.
  const std::string flat = std::regex_replace(card, std::regex("\\s+"), " ");
  EXPECT_NE(flat.find(anchors), std::string::npos) << "models/README.md should list the anchors " << anchors;
  const long long images = std::stoll(metadata("ldy.trained_images"));
  std::snprintf(text, sizeof text, "%lld,%03lld images", images / 1000, images % 1000);
  EXPECT_NE(flat.find(text), std::string::npos) << "models/README.md should say " << text;
}

}  // namespace
}  // namespace ldy::tracker
