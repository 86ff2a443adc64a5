// A small-width lightDenseYOLO trained for a couple of minutes on a small
// generated set: the loss falls and the marker is found on held-out frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/test_files.h"
#include "tools/dataset_command.h"
#include "training/train.h"
#include "training/voc_dataset.h"

namespace ldy::training {
namespace {

namespace fs = std::filesystem;

tracker::NetworkSpec small_spec() {
  tracker::NetworkSpec spec;
  spec.stem_channels = 16;
  spec.growth = 12;
  spec.bottleneck_width = 48;
  spec.block1_layers = 3;
  spec.block2_layers = 4;
  spec.transition1_channels = 32;
  spec.transition2_channels = 64;
  spec.lateral_channels = 16;
  spec.head_channels = 64;
  spec.gray_input = true;
  return spec;
}

std::string small_dataset() {
  static const std::string dir = [] {
    const fs::path out = ldy::testing::fresh_path("small_set");
    tools::GenerateOptions generate;
    generate.scene_path = std::string(LDY_SOURCE_DIR) + "/tests/training/small-set.yaml";
    generate.sequences = 10;
    generate.frames = 10;
    generate.out_dir = out.string();
    generate.seed = 11;
    generate.quiet = true;
    EXPECT_EQ(tools::run_generate(generate), 0);
    return out.string();
  }();
  return dir;
}

TrainOptions small_run(const std::string& out) {
  TrainOptions o;
  o.data_dir = small_dataset();
  o.out_dir = out;
  o.network = small_spec();
  o.batch = 8;
  o.images = 3200;
  o.epoch_images = 800;
  o.learning_rate = 1e-2;  // measured on this set: 1e-2 and 1e-3 both learn (recall 0.88 / 0.81)
  o.curriculum = "96,128@1";
  o.val_images = 16;
  o.val_size = 320;
  o.val_crop_size = 128;
  o.threads = 2;
  o.quiet = true;
  return o;
}

TEST(Training, LossFallsAndTheMarkerIsFoundOnHeldOutFrames) {
  const TrainResult result = run_train(small_run(ldy::testing::fresh_path("small_run").string()));
  ASSERT_TRUE(result.finished);
  EXPECT_LT(result.last_loss, 0.6 * result.first_loss) << "first " << result.first_loss << " last " << result.last_loss;
  // Held-out sequences (the val split), crops around the marker as the tracker takes them.
  EXPECT_GE(result.crop.mean_iou, 0.5);
  EXPECT_GE(result.crop.recall, 0.5);
}

TEST(Training, AResumedRunEqualsAnUninterruptedOne) {
  TrainOptions whole = small_run(ldy::testing::fresh_path("whole").string());
  whole.images = 96;
  whole.epoch_images = 48;
  TrainOptions parts = whole;
  parts.out_dir = ldy::testing::fresh_path("parts").string();
  run_train(whole);
  parts.max_steps = 5;  // stops mid-epoch
  EXPECT_FALSE(run_train(parts).finished);
  parts.max_steps = 0;
  parts.resume = true;
  EXPECT_TRUE(run_train(parts).finished);
  const std::string a = (fs::path(whole.out_dir) / "a.onnx").string(), b = (fs::path(parts.out_dir) / "b.onnx").string();
  run_export({whole.out_dir, a});
  run_export({parts.out_dir, b});
  EXPECT_EQ(ldy::testing::slurp(a), ldy::testing::slurp(b));
}

TEST(Training, BadInputsGiveClearErrors) {
  const std::string data = small_dataset();
  // A corrupt (truncated) checkpoint.
  TrainOptions o = small_run(ldy::testing::fresh_path("corrupt").string());
  o.images = 16;
  o.epoch_images = 8;
  run_train(o);
  const fs::path checkpoint = fs::path(o.out_dir) / "checkpoint.pt";
  const std::string bytes = ldy::testing::slurp(checkpoint);
  { std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2); }
  try {
    run_export({o.out_dir, (fs::path(o.out_dir) / "m.onnx").string()});
    FAIL() << "no error for a truncated checkpoint";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.pt"), std::string::npos) << e.what();
  }
  o.resume = true;
  o.images = 16;
  EXPECT_THROW(run_train(o), std::runtime_error);

  // A dataset whose only class is not 'marker'.
  const fs::path other = ldy::testing::fresh_dir("other_class");
  fs::copy(data, other, fs::copy_options::recursive);
  for (const auto& entry : fs::directory_iterator(other / "Annotations")) {
    std::string xml = ldy::testing::slurp(entry.path());
    for (size_t at; (at = xml.find("<name>marker</name>")) != std::string::npos;) xml.replace(at, 19, "<name>car</name>");
    std::ofstream(entry.path(), std::ios::trunc) << xml;
  }
  try {
    load_voc_split(other.string(), "train");
    FAIL() << "no error for a dataset without the marker class";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("class 'marker'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("car"), std::string::npos) << e.what();
  }
  // An empty split.
  std::ofstream(other / "ImageSets" / "Main" / "empty.txt").close();
  try {
    load_voc_split(other.string(), "empty");
    FAIL() << "no error for an empty split";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.txt"), std::string::npos) << e.what();
  }
  // A split naming a missing image id, with its line.
  std::ofstream(other / "ImageSets" / "Main" / "broken.txt") << "seq0000_00000\nno_such_image\n";
  try {
    load_voc_split(other.string(), "broken");
    FAIL() << "no error for a missing id";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.txt:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ldy::training
