// A small-width lightDenseYOLO trained for a couple of minutes on a small
// generated set: the loss falls and the marker is found on held-out frames.
#include <sys/resource.h>

#include <csignal>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/test_files.h"
#include "tools/dataset_command.h"
#include "training/sampler.h"
#include "training/train.h"
#include "training/voc_dataset.h"

namespace ldy::training {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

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
  try {
    run_train(o);
    FAIL() << "no error when resuming from a truncated checkpoint";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.pt"), std::string::npos) << e.what();
  }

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

// The tracker's crops: square, max(96, 3 x marker) px give or take a fifth,
// the marker inside and labelled.
// A file size limit (a full disk): `ldy train` used to end in std::terminate
// (libtorch's writer throws from a destructor) with a temporary file left.
// Now: an error naming the checkpoint, nothing half-written, and --resume
// completes once there is room; the same for the export.
TEST(Training, AFullDiskIsAnErrorAndResumeCompletesAfterwards) {
  TrainOptions o = small_run(ldy::testing::fresh_path("full_disk").string());
  o.images = 16;
  o.epoch_images = 8;
  struct rlimit original {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &original), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  auto limit = [&](rlim_t bytes) {
    struct rlimit l = original;
    l.rlim_cur = bytes;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &l), 0);
  };
  limit(20 * 1024);
  std::string error;
  try {
    run_train(o);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &original), 0);
  EXPECT_NE(error.find("checkpoint.pt: write failed after"), std::string::npos) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  for (const auto& entry : fs::directory_iterator(o.out_dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "checkpoint.pt"));

  o.resume = true;
  const TrainResult resumed = run_train(o);
  EXPECT_TRUE(resumed.finished);
  const std::string onnx = (fs::path(o.out_dir) / "m.onnx").string();
  limit(10 * 1024);
  error.clear();
  try {
    run_export({o.out_dir, onnx});
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &original), 0);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("m.onnx: write failed after"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(onnx));
  run_export({o.out_dir, onnx});
  EXPECT_TRUE(fs::exists(onnx));
}

TEST(Sampler, NativeWindowsAreTheTrackersCrops) {
  const auto images = load_voc_split(small_dataset(), "train");
  SamplerOptions options;
  options.frame_share = options.zoom_share = 0.0;
  options.native_share = 1.0;
  const Sampler sampler(images, options, 3);
  int native = 0;
  for (uint32_t slot = 0; slot < 200; ++slot) {
    const SampleGeometry g = sampler.geometry(7, slot, 96);
    const LabeledImage& image = images[g.image_index];
    if (image.boxes.empty()) {
      EXPECT_EQ(g.kind, WindowKind::kRandom);
      continue;
    }
    ++native;
    ASSERT_EQ(g.kind, WindowKind::kNative);
    const auto& b = image.boxes[0];
    const double expected = std::max(96.0, 3.0 * std::max(b[2] - b[0], b[3] - b[1]));
    EXPECT_EQ(g.window.width, g.window.height);
    EXPECT_GE(g.window.width, std::floor(expected * std::exp(-0.2)));
    EXPECT_LE(g.window.width, std::ceil(expected * std::exp(0.2)));
    const double cx = (b[0] + b[2]) / 2 + 0.5, cy = (b[1] + b[3]) / 2 + 0.5;
    EXPECT_LE(std::abs(g.window.x + g.window.width / 2.0 - cx), 0.3 * g.window.width + 1);
    EXPECT_LE(std::abs(g.window.y + g.window.height / 2.0 - cy), 0.3 * g.window.height + 1);
    EXPECT_EQ(g.boxes.size(), 1u) << "the marker is inside its crop";
  }
  EXPECT_GT(native, 100);
}

TEST(Sampler, HardNegativesAreProposalsOffTheMarker) {
  auto images = load_voc_split(small_dataset(), "train");
  find_hard_negatives(images, 4);
  size_t total = 0;
  for (const LabeledImage& image : images) {
    EXPECT_LE(image.hard_negatives.size(), 4u);
    total += image.hard_negatives.size();
    for (const auto& n : image.hard_negatives)
      for (const auto& b : image.boxes) {
        const double size = std::max({b[2] - b[0], b[3] - b[1], n[2]});
        EXPECT_GE(std::hypot(n[0] - (b[0] + b[2]) / 2, n[1] - (b[1] + b[3]) / 2), size) << image.id;
      }
  }
  ASSERT_GT(total, 0u) << "textured ground always has some blob the proposer likes";
  SamplerOptions options;
  options.frame_share = options.zoom_share = 0.0;
  options.hard_negative_share = 1.0;
  const Sampler sampler(images, options, 3);
  int hard = 0;
  for (uint32_t slot = 0; slot < 100; ++slot) {
    const SampleGeometry g = sampler.geometry(2, slot, 96);
    if (images[g.image_index].hard_negatives.empty()) continue;
    ASSERT_EQ(g.kind, WindowKind::kHardNegative);
    ++hard;
    const bool centred = std::any_of(images[g.image_index].hard_negatives.begin(),
                                     images[g.image_index].hard_negatives.end(), [&](const auto& n) {
                                       return std::abs(g.window.x + g.window.width / 2.0 - n[0] - 0.5) <=
                                                  0.15 * g.window.width + 1 &&
                                              std::abs(g.window.y + g.window.height / 2.0 - n[1] - 0.5) <=
                                                  0.15 * g.window.height + 1;
                                     });
    EXPECT_TRUE(centred) << "slot " << slot;
  }
  EXPECT_GT(hard, 0);
  SamplerOptions too_much;
  too_much.native_share = 0.5;  // 0.25 + 0.55 + 0.5 > 1
  try {
    too_much.check();
    FAIL() << "no error for window shares that add up to more than 1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shares must not sum above 1"), std::string::npos) << e.what();
  }
}

// A fine-tuning run starts from another run's weights and network.
TEST(Training, InitFromStartsFromAnotherRunsWeights) {
  TrainOptions base = small_run(ldy::testing::fresh_path("init_base").string());
  base.images = 16;
  base.epoch_images = 8;
  run_train(base);
  TrainOptions tuned = small_run(ldy::testing::fresh_path("init_tuned").string());
  tuned.init_from = base.out_dir;
  tuned.network = tracker::NetworkSpec{};  // the paper's widths: replaced by the base run's
  tuned.network.gray_input = true;
  tuned.images = 16;
  tuned.epoch_images = 8;
  tuned.sampler.native_share = 0.1;
  tuned.sampler.hard_negative_share = 0.1;
  run_train(tuned);
  const std::string state = ldy::testing::slurp(fs::path(tuned.out_dir) / "state.json");
  EXPECT_NE(state.find("\"init_from_step\": 2"), std::string::npos) << state;
  const json base_state = json::parse(ldy::testing::slurp(fs::path(base.out_dir) / "state.json"));
  EXPECT_EQ(json::parse(state)["network"], base_state["network"]) << "the base run's network and anchors";
  // Resuming must repeat the new sampler options.
  TrainOptions changed = tuned;
  changed.resume = true;
  changed.images = 32;
  changed.sampler.native_share = 0.05;
  try {
    run_train(changed);
    FAIL() << "no error for a changed native share";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("identity.images"), std::string::npos) << e.what();
  }
  changed.images = 16;
  try {
    run_train(changed);
    FAIL() << "no error for a changed native share";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("identity.native_share"), std::string::npos) << e.what();
  }
  // Colour input from a gray run is refused, naming its state.json.
  TrainOptions colour = small_run(ldy::testing::fresh_path("init_colour").string());
  colour.init_from = base.out_dir;
  colour.network.gray_input = false;
  try {
    run_train(colour);
    FAIL() << "no error for colour input from a gray run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("state.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gray"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ldy::training
