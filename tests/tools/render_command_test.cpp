#include "tools/render_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "annotations/frame_record.h"
#include "tests/test_files.h"
#include "tests/test_process.h"

namespace ldy::tools {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) { return testing::fresh_path(name); }
using testing::slurp;

std::string write_scene(const std::string& name, const std::string& yaml) {
  const fs::path p = testing::fresh_path(name + ".yaml");
  std::ofstream(p) << yaml;
  return p.string();
}


const char* kSmallScene = R"(
camera: {width: 256, height: 144}
trajectory: {start_altitude_m: 12, end_altitude_m: 2, descent_speed_mps: 6}
marker: {yaw_deg: {uniform: [0, 360]}}
ground: {texture: concrete}
boxes:
  - {x_m: 1.5, y_m: 0.5, size_m: [0.5, 0.5, 2]}
)";

TEST(RenderCommand, WritesFramesGroundTruthAndResolvedScene) {
  RenderOptions o;
  o.scene_path = write_scene("small", kSmallScene);
  o.out_dir = fresh("render_ok").string();
  o.frames = 3;
  o.stride = 10;
  o.quiet = true;
  ASSERT_EQ(run_render(o), 0);
  const auto records = annotations::read_records((fs::path(o.out_dir) / "groundtruth.jsonl").string());
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[1].frame, 10);
  for (const auto& r : records) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(o.out_dir) / r.image)) << r.image;
    EXPECT_TRUE(r.center_px.has_value());
  }
  EXPECT_TRUE(fs::is_regular_file(fs::path(o.out_dir) / "scene_resolved.yaml"));
  // A second run into the same folder refuses.
  EXPECT_NE(run_render(o), 0);
}

TEST(RenderCommand, OutputIsBitIdenticalAcrossRunsAndThreadCounts) {
  RenderOptions o;
  o.scene_path = write_scene("determinism", kSmallScene);
  o.frames = 2;
  o.stride = 7;
  o.quiet = true;
  std::vector<fs::path> dirs;
  for (int threads : {1, 2, 2}) {
    o.threads = threads;
    o.out_dir = fresh("render_threads_" + std::to_string(dirs.size())).string();
    ASSERT_EQ(run_render(o), 0);
    dirs.push_back(o.out_dir);
  }
  for (const char* name : {"frame_00000.jpg", "frame_00007.jpg", "groundtruth.jsonl", "scene_resolved.yaml"}) {
    ASSERT_FALSE(slurp(dirs[0] / name).empty()) << name;
    for (size_t i = 1; i < dirs.size(); ++i)
      EXPECT_EQ(slurp(dirs[0] / name), slurp(dirs[i] / name)) << name;
  }
  // Lossless frames too.
  o.scene_path = write_scene("determinism_png", std::string(kSmallScene) + "output: {format: png}\n");
  std::vector<std::string> png;
  for (int threads : {1, 2}) {
    o.threads = threads;
    o.out_dir = fresh("render_png_" + std::to_string(threads)).string();
    ASSERT_EQ(run_render(o), 0);
    png.push_back(slurp(fs::path(o.out_dir) / "frame_00007.png"));
  }
  ASSERT_FALSE(png[0].empty());
  EXPECT_EQ(png[0], png[1]);
}

TEST(RenderCommand, WritesAnMp4TheCameraWay) {
  RenderOptions o;
  o.scene_path = write_scene("video", kSmallScene);
  o.out_dir = fresh("render_video").string();
  o.video_path = testing::fresh_path("render.mp4").string();
  o.frames = 5;
  o.quiet = true;
  ASSERT_EQ(run_render(o), 0);
  cv::VideoCapture capture(o.video_path);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) {
    EXPECT_EQ(frame.cols, 256);
    EXPECT_EQ(frame.rows, 144);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
}

TEST(RenderCommand, BadSceneWritesNothing) {
  for (const char* yaml : {"camera:\n  widht: 3\n", "trajectory: {start_altitude_m: abc}\n",
                           "ground: {texture: image, image: nothere.png}\n", "[1, 2"}) {
    RenderOptions o;
    o.scene_path = write_scene("bad", yaml);
    o.out_dir = fresh("render_bad").string();
    o.quiet = true;
    EXPECT_EQ(run_render(o), 2) << yaml;
    EXPECT_FALSE(fs::exists(o.out_dir)) << yaml;
  }
}

TEST(RenderCommand, UnwritableFolderIsAClearErrorAndLeavesNothing) {
  RenderOptions o;
  o.scene_path = write_scene("small2", kSmallScene);
  o.out_dir = "/proc/ldy_cannot_write_here";
  o.frames = 1;
  o.quiet = true;
  EXPECT_EQ(run_render(o), 1);
  EXPECT_FALSE(fs::exists(o.out_dir));
}

TEST(RenderCommand, RunningOutOfMemoryNamesTheFrameSizeAndLeavesNothing) {
  // 8192 x 8192 under a 1.2 GB address-space limit used to end in a bare
  // "std::bad_alloc".
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ulimit -v leaves no room for AddressSanitizer's shadow memory; the normal build runs this test";
#endif
  const std::string scene = write_scene("huge_frames", "camera: {width: 8192, height: 8192}\n");
  const fs::path out = fresh("huge_frames_out");
  const testing::ProcessResult r = testing::run_command("(ulimit -v 1200000; " + std::string(LDY_BINARY) +
                                                        " render --frames 1 --quiet --out " + out.string() +
                                                        " --scene " + scene + ")");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("ldy render: out of memory for frames of 8192 x 8192 (camera.width x camera.height"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommand, AFileSizeLimitIsAnErrorNamingTheFrameAndLeavesNoTruncatedFrame) {
  // Used to exit 0 with every PNG cut at 102,400 bytes (libpng's write
  // error was printed and ignored), and `ldy validate` passed the set.
  const std::string scene = write_scene("png_limit", "output: {format: png}\n");
  for (const std::string command : {"render --frames 2 --out ", "generate --sequences 1 --frames 2 --quiet --out "}) {
    const fs::path out = fresh("png_limit_out");
    const testing::ProcessResult r = testing::run_command("(trap '' XFSZ; ulimit -f 100; " + std::string(LDY_BINARY) +
                                                          " " + command + out.string() + " --scene " + scene + ")");
    EXPECT_NE(r.status, 0) << command << r.output;
    EXPECT_NE(r.output.find("00000.png: write failed"), std::string::npos) << r.output;  // frame_ or seq0000_
    EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
    // No frame at its final name is shorter than a whole PNG (its IEND chunk
    // ends it), and no temporary file is left.
    std::error_code ec;
    if (fs::exists(out))
      for (const auto& entry : fs::recursive_directory_iterator(out)) {
        const std::string name = entry.path().filename().string();
        EXPECT_EQ(name.find(".tmp"), std::string::npos) << entry.path();
        if (entry.path().extension() == ".png") {
          const std::string bytes = slurp(entry.path().string());
          ASSERT_GE(bytes.size(), 12u);
          EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND") << entry.path();
        }
      }
  }
}

TEST(RenderCommand, OverwriteRemovesTheStaleFramesOfALongerRunAndNothingElse) {
  RenderOptions o;
  o.scene_path = write_scene("stale", kSmallScene);
  o.out_dir = fresh("stale_out").string();
  o.frames = 4;
  o.quiet = true;
  ASSERT_EQ(run_render(o), 0);
  std::ofstream(fs::path(o.out_dir) / "notes.txt") << "mine";
  o.frames = 2;
  o.overwrite = true;
  ASSERT_EQ(run_render(o), 0);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(o.out_dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  const std::string ext = fs::path(names.front()).extension().string();
  EXPECT_EQ(names, (std::vector<std::string>{"frame_00000" + ext, "frame_00001" + ext, "groundtruth.jsonl", "notes.txt",
                                             "scene_resolved.yaml"}));
  EXPECT_EQ(annotations::read_records((fs::path(o.out_dir) / "groundtruth.jsonl").string()).size(), 2u);
}

TEST(RenderCommand, BuiltInDefaultSceneIsTheShippedFile) {
  EXPECT_EQ(std::string(builtin_default_scene()), slurp(std::string(LDY_SOURCE_DIR) + "/scenes/default.yaml"));
}

}  // namespace
}  // namespace ldy::tools
