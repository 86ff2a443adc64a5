// Bad tracker inputs give clear errors naming the file: videos, folders,
// frame sizes and model files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "tests/test_files.h"
#include "tracker/detector.h"
#include "tracker/frame_source.h"
#include "tracker/onnx_metadata.h"

namespace ldy::tracker {
namespace {

namespace fs = std::filesystem;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TrackerInputs, UnreadableAndEmptyVideos) {
  const fs::path garbage = ldy::testing::fresh_path("garbage.mp4");
  std::ofstream(garbage) << "this is not a video";
  std::string e = error_of([&] {
    auto source = open_frame_source(garbage.string());
    Frame f;
    source->next(f);
  });
  EXPECT_NE(e.find("garbage.mp4"), std::string::npos) << e;

  const fs::path empty = ldy::testing::fresh_path("empty.mp4");
  std::ofstream(empty).close();
  e = error_of([&] {
    auto source = open_frame_source(empty.string());
    Frame f;
    source->next(f);
  });
  EXPECT_NE(e.find("empty.mp4"), std::string::npos) << e;

  EXPECT_NE(error_of([] { open_frame_source("/no/such/video.mp4"); }).find("not found"), std::string::npos);
}

TEST(TrackerInputs, FramesOfTheWrongSizeAndEmptyFolders) {
  const fs::path dir = ldy::testing::fresh_dir("frames");
  EXPECT_NE(error_of([&] { open_frame_source(dir.string()); }).find("no image files"), std::string::npos);
  cv::imwrite((dir / "a.png").string(), cv::Mat(720, 1280, CV_8UC3, cv::Scalar(50, 60, 70)));
  cv::imwrite((dir / "b.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(50, 60, 70)));
  auto source = open_frame_source(dir.string());
  Frame f;
  ASSERT_TRUE(source->next(f));
  const std::string e = error_of([&] { source->next(f); });
  EXPECT_NE(e.find("b.png"), std::string::npos) << e;
  EXPECT_NE(e.find("640x480"), std::string::npos) << e;
  EXPECT_NE(e.find("1280x720"), std::string::npos) << e;

  const fs::path tiny = ldy::testing::fresh_dir("tiny");
  cv::imwrite((tiny / "a.png").string(), cv::Mat(20, 30, CV_8UC3, cv::Scalar(0, 0, 0)));
  auto tiny_source = open_frame_source(tiny.string());
  EXPECT_NE(error_of([&] { tiny_source->next(f); }).find("smaller than"), std::string::npos);
}

TEST(TrackerInputs, ModelsThatAreMissingCorruptOrNotLightDenseYolo) {
  EXPECT_NE(error_of([] { Detector d("/no/such/model.onnx"); }).find("not found"), std::string::npos);
  // A folder used to fail with "basic_filebuf::underflow".
  const std::string folder = ldy::testing::fresh_dir("model_folder").string();
  EXPECT_NE(error_of([&] { Detector d(folder); }).find(folder + ": not a model file"), std::string::npos);

  const fs::path text = ldy::testing::fresh_path("text.onnx");
  std::ofstream(text) << "hello, I am not a model";
  std::string e = error_of([&] { Detector d(text.string()); });
  EXPECT_NE(e.find("text.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("not a valid ONNX"), std::string::npos) << e;

  // A valid protobuf ModelProto with a graph but none of our metadata:
  // ir_version 7 (field 1), graph (field 7) = {name: "g"}.
  const fs::path other = ldy::testing::fresh_path("other.onnx");
  const std::string bytes = std::string("\x08\x07", 2) + std::string("\x3a\x03\x0a\x01g", 5);
  std::ofstream(other, std::ios::binary) << bytes;
  e = error_of([&] { Detector d(other.string()); });
  EXPECT_NE(e.find("not a lightDenseYOLO model"), std::string::npos) << e;

  // A truncated file: the length of the graph field runs past the end.
  const fs::path cut = ldy::testing::fresh_path("cut.onnx");
  std::ofstream(cut, std::ios::binary) << std::string("\x08\x07\x3a\x40\x0a", 5);
  e = error_of([&] { read_onnx_summary(cut.string()); });
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("cut.onnx"), std::string::npos) << e;
}

// tests/tracker/models/tiny-lightdenseyolo.onnx: a lightDenseYOLO of 2,000
// weights (ldy train --growth 2 ... --max-steps 1, ldy export). It loads and
// runs. Two bytes of it changed, as fuzz/model_fuzzer.cpp found, make OpenCV
// 4.6's ONNX importer dereference a null pointer: that is an error naming
// the file, not a crash of ldy.
TEST(TrackerInputs, AModelThatCrashesOpenCvsImporterIsAnErrorNotACrash) {
  const fs::path tiny = fs::path(LDY_SOURCE_DIR) / "tests/tracker/models/tiny-lightdenseyolo.onnx";
  Detector good(tiny.string());
  EXPECT_EQ(good.spec().growth, 2);
  const cv::Mat output = good.forward(cv::Mat(std::vector<int>{1, 3, 96, 96}, CV_32F, cv::Scalar(0.5)));
  EXPECT_EQ(output.size[1], good.spec().output_channels());

  std::string bytes = ldy::testing::slurp(tiny);
  ASSERT_EQ(bytes.size(), 30705u);
  ASSERT_EQ(bytes[5554], 'n');
  ASSERT_EQ(bytes[24617], '=');
  bytes[5554] = 'l';
  bytes[24617] = '>';
  const fs::path broken = ldy::testing::fresh_path("importer-crash.onnx");
  std::ofstream(broken, std::ios::binary) << bytes;
  const std::string e = error_of([&] { Detector d(broken.string()); });
  EXPECT_NE(e.find(broken.string() + ": corrupt model: OpenCV DNN crashes loading or running it"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace ldy::tracker
