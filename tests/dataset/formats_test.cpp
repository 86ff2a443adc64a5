// Datasets as the real readers of each format take them: torchvision's
// VOCDetection, the COCO API's index and evaluator, Ultralytics' and
// Darknet's label-path rules; and `ldy validate --for`, which checks a folder
// against those rules.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "annotations/exporters.h"
#include "annotations/voc.h"
#include "dataset/convert.h"
#include "dataset/reader_rules.h"
#include "tests/test_files.h"
#include "tests/test_process.h"
#include "tools/dataset_command.h"

namespace ldy::dataset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::slurp;

using testing::ProcessResult;
ProcessResult run(const std::string& command) { return testing::run_command(command); }

std::string python_readers(const std::string& arguments) {
  return std::string(LDY_SYSTEM_PYTHON3) + " " + LDY_SOURCE_DIR + "/tests/dataset/real_readers.py " + arguments;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

bool has_defect(const std::vector<Defect>& defects, const std::string& text) {
  for (const auto& d : defects)
    if ((d.where + ": " + d.what).find(text) != std::string::npos) return true;
  return false;
}

std::string describe(const std::vector<Defect>& defects) {
  std::string s;
  for (const auto& d : defects) s += d.where + ": " + d.what + "\n";
  return s;
}

// Two generated sets, made once: a tiny one with every split filled, and one
// with a sequence of every shipped scene preset at full resolution.
class Formats : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tiny_ = testing::fresh_path("formats_tiny");
    const fs::path scene = testing::fresh_path("formats_tiny.yaml");
    std::ofstream(scene) << R"(camera: {width: 160, height: 96}
trajectory: {start_altitude_m: 30, end_altitude_m: 2, descent_speed_mps: 6,
             offset_start_m: [{uniform: [-3, 3]}, {uniform: [-3, 3]}]}
marker: {yaw_deg: {uniform: [0, 360]}}
ground: {texture: {choice: [grass, asphalt, concrete]}}
)";
    tools::GenerateOptions o;
    o.scene_path = scene.string();
    o.sequences = 8;
    o.frames = 4;
    o.out_dir = tiny_.string();
    o.seed = 3;
    o.quiet = true;
    ASSERT_EQ(tools::run_generate(o), 0);

    presets_ = testing::fresh_path("formats_presets");
    const fs::path recipe = testing::fresh_path("formats_presets.yaml");
    std::ofstream r(recipe);
    r << "recipe:\n";
    for (const char* name : {"default", "morning-far", "morning-close", "afternoon-far", "afternoon-close",
                             "evening-far", "evening-close", "stress-altitude", "stress-fog", "stress-low-sun",
                             "stress-wind", "stress-distractors"})
      r << "  - {scene: " << LDY_SOURCE_DIR << "/scenes/" << name << ".yaml, sequences: 1, images: 3}\n";
    r.close();
    o = {};
    o.scene_path = recipe.string();
    o.out_dir = presets_.string();
    o.seed = 11;
    o.quiet = true;
    ASSERT_EQ(tools::run_generate(o), 0);
  }
  static fs::path converted(const fs::path& set, ExportFormat format, const std::string& name,
                            bool keep_difficult = false) {
    const fs::path out = testing::fresh_path(name);
    convert({set.string(), format, out.string(), keep_difficult});
    return out;
  }
  static fs::path copy_of(const fs::path& set, const std::string& name) {
    const fs::path d = testing::fresh_path(name);
    fs::copy(set, d, fs::copy_options::recursive);
    return d;
  }
  static fs::path tiny_, presets_;
};
fs::path Formats::tiny_, Formats::presets_;

TEST_F(Formats, TorchvisionVocDetectionReadsEveryMainSet) {
  const ProcessResult r = run(python_readers("voc " + tiny_.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json got = json::parse(r.output);
  const size_t train = lines_of(tiny_ / "ImageSets/Main/train.txt").size();
  const size_t val = lines_of(tiny_ / "ImageSets/Main/val.txt").size();
  EXPECT_GT(train, 0u);
  EXPECT_GT(val, 0u);
  EXPECT_EQ(got["images"]["train"], train);
  EXPECT_EQ(got["images"]["val"], val);
  EXPECT_EQ(got["images"]["trainval"], train + val);
  EXPECT_TRUE(check_for_reader(tiny_.string(), Reader::kVoc).empty()) << describe(check_for_reader(tiny_.string(), Reader::kVoc));
}

TEST_F(Formats, ExactGroundTruthScoresCocoApOneOnEveryShippedPreset) {
  const fs::path coco = converted(presets_, ExportFormat::kCoco, "formats_presets_coco");
  EXPECT_TRUE(check_for_reader(coco.string(), Reader::kCoco).empty())
      << describe(check_for_reader(coco.string(), Reader::kCoco));
  const ProcessResult r = run(python_readers("coco-ap " + coco.string() + " " + presets_.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json got = json::parse(r.output);
  EXPECT_EQ(got["images"], 36);
  EXPECT_DOUBLE_EQ(got["ap"].get<double>(), 1.0);
  ASSERT_EQ(got["ap_by_scene"].size(), 12u) << got.dump();
  for (const auto& [scene, ap] : got["ap_by_scene"].items()) EXPECT_DOUBLE_EQ(ap.get<double>(), 1.0) << scene;
}

TEST_F(Formats, RoundedCocoBoxesScoreBelowOneSoTheApCheckCanFail) {
  const fs::path coco = converted(presets_, ExportFormat::kCoco, "formats_rounded_coco");
  const fs::path file = coco / "annotations" / "instances_all.json";
  json doc = json::parse(slurp(file));
  for (auto& a : doc["annotations"]) {  // what ldy wrote before: whole pixels, width + 1
    auto b = a["bbox"].get<std::array<double, 4>>();
    const double x0 = std::floor(b[0]), y0 = std::floor(b[1]);
    a["bbox"] = {x0, y0, std::ceil(b[0] + b[2]) - x0 + 1, std::ceil(b[1] + b[3]) - y0 + 1};
  }
  std::ofstream(file) << doc.dump();
  const ProcessResult r = run(python_readers("coco-ap " + coco.string() + " " + presets_.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_LT(json::parse(r.output)["ap"].get<double>(), 0.95) << r.output;
}

TEST_F(Formats, CocoIdsAreTheSameInEverySplitFile) {
  const fs::path coco = converted(tiny_, ExportFormat::kCoco, "formats_tiny_coco");
  const json all = json::parse(slurp(coco / "annotations" / "instances_all.json"));
  std::map<std::string, int> id_of;
  std::set<int> annotation_ids;
  for (const auto& im : all["images"]) id_of[im["file_name"]] = im["id"];
  for (const auto& a : all["annotations"]) EXPECT_TRUE(annotation_ids.insert(a["id"].get<int>()).second);
  size_t split_images = 0;
  for (const char* split : {"train", "val", "test", "trainval"}) {
    const json doc = json::parse(slurp(coco / "annotations" / ("instances_" + std::string(split) + ".json")));
    if (std::string(split) != "trainval") split_images += doc["images"].size();
    for (const auto& im : doc["images"]) EXPECT_EQ(im["id"], id_of.at(im["file_name"])) << split;
    for (const auto& a : doc["annotations"]) EXPECT_TRUE(annotation_ids.count(a["id"].get<int>())) << split;
  }
  EXPECT_EQ(split_images, all["images"].size());
}

TEST_F(Formats, YoloLabelsAreWhereUltralyticsAndBothDarknetsLook) {
  const fs::path yolo = converted(tiny_, ExportFormat::kYolo, "formats_tiny_yolo");
  EXPECT_TRUE(check_for_reader(yolo.string(), Reader::kYolo).empty())
      << describe(check_for_reader(yolo.string(), Reader::kYolo));
  const std::string data = slurp(yolo / "data.yaml");
  EXPECT_NE(data.find("path: " + fs::absolute(yolo).lexically_normal().string() + "\n"), std::string::npos) << data;
  EXPECT_NE(data.find("train: images/train\n"), std::string::npos) << data;
  size_t listed = 0;
  for (const char* split : {"train", "val", "test"}) {
    for (const std::string& image : lines_of(yolo / (std::string(split) + ".txt"))) {
      ++listed;
      ASSERT_TRUE(fs::is_regular_file(image)) << image;
      const std::string id = fs::path(image).stem().string();
      const auto voc = annotations::read_voc((tiny_ / "Annotations" / (id + ".xml")).string());
      const std::string expected = annotations::yolo_label_text(voc, false);
      for (const std::string& label :
           {ultralytics_label_path(image), darknet_label_path(image), alexeyab_darknet_label_path(image)})
        EXPECT_EQ(slurp(label), expected) << label;
    }
  }
  EXPECT_EQ(listed, lines_of(tiny_ / "ImageSets/Main/train.txt").size() +
                        lines_of(tiny_ / "ImageSets/Main/val.txt").size() +
                        lines_of(tiny_ / "ImageSets/Main/test.txt").size());
}

TEST_F(Formats, YoloDropsDifficultObjectsUnlessAskedToKeepThem) {
  int objects = 0, difficult = 0;
  for (const auto& e : fs::directory_iterator(tiny_ / "Annotations"))
    for (const auto& o : annotations::read_voc(e.path().string()).objects) ++objects, difficult += o.difficult;
  ASSERT_GT(difficult, 0) << "the tiny set should have far, small (difficult) markers";
  ASSERT_LT(difficult, objects);
  auto label_lines = [](const fs::path& yolo) {
    size_t n = 0;
    for (const char* split : {"train", "val", "test"})
      for (const auto& e : fs::directory_iterator(yolo / "labels" / split)) n += lines_of(e.path()).size();
    return n;
  };
  EXPECT_EQ(label_lines(converted(tiny_, ExportFormat::kYolo, "formats_drop")), size_t(objects - difficult));
  EXPECT_EQ(label_lines(converted(tiny_, ExportFormat::kYolo, "formats_keep", true)), size_t(objects));
}

TEST(LabelPaths, FollowEachReadersRule) {
  EXPECT_EQ(ultralytics_label_path("/d/images/train/a.jpg"), "/d/labels/train/a.txt");
  EXPECT_EQ(ultralytics_label_path("/images/x/images/train/a.b.png"), "/images/x/labels/train/a.b.txt");
  EXPECT_EQ(darknet_label_path("/d/images/train/a.jpg"), "/d/labels/train/a.txt");
  EXPECT_EQ(darknet_label_path("/voc/JPEGImages/a.jpg"), "/voc/labels/a.txt");
  EXPECT_EQ(alexeyab_darknet_label_path("/voc/JPEGImages/a.jpg"), "/voc/labels/a.txt");
  EXPECT_EQ(alexeyab_darknet_label_path("/d/images/train/a.jpg"), "/d/images/train/a.txt");
}

TEST_F(Formats, ValidateForReadersNamesEachDefect) {
  // VOC: no trainval.txt; an image that is a PNG where VOCDetection opens .jpg.
  const fs::path voc = copy_of(tiny_, "formats_bad_voc");
  fs::remove(voc / "ImageSets/Main/trainval.txt");
  const std::string id = lines_of(voc / "ImageSets/Main/train.txt")[0];
  fs::rename(voc / "JPEGImages" / (id + ".jpg"), voc / "JPEGImages" / (id + ".png"));
  auto d = check_for_reader(voc.string(), Reader::kVoc);
  EXPECT_TRUE(has_defect(d, "trainval.txt: missing: VOCDetection(image_set='trainval')")) << describe(d);
  EXPECT_TRUE(has_defect(d, id + ".jpg, which does not exist (the image is a PNG)")) << describe(d);

  // COCO: an image renumbered in one split file; an annotation without segmentation.
  const fs::path coco = converted(tiny_, ExportFormat::kCoco, "formats_bad_coco");
  const fs::path val = coco / "annotations" / "instances_val.json";
  json doc = json::parse(slurp(val));
  ASSERT_FALSE(doc["images"].empty());
  doc["images"][0]["id"] = 9999;
  std::ofstream(val) << doc.dump();
  const fs::path all = coco / "annotations" / "instances_all.json";
  doc = json::parse(slurp(all));
  doc["annotations"][0].erase("segmentation");
  std::ofstream(all) << doc.dump();
  d = check_for_reader(coco.string(), Reader::kCoco);
  EXPECT_TRUE(has_defect(d, "has id 9999 here but")) << describe(d);
  EXPECT_TRUE(has_defect(d, "instances_all.json: annotations[0]: segmentation is missing")) << describe(d);

  // YOLO: a label file deleted; a class out of range.
  const fs::path yolo = converted(tiny_, ExportFormat::kYolo, "formats_bad_yolo");
  const std::string image = lines_of(yolo / "train.txt")[0];
  fs::remove(ultralytics_label_path(image));
  const std::string second = lines_of(yolo / "train.txt")[1];
  std::ofstream(ultralytics_label_path(second), std::ios::app) << "3 0.5 0.5 0.1 0.1\n";
  d = check_for_reader(yolo.string(), Reader::kYolo);
  EXPECT_TRUE(has_defect(d, "Ultralytics looks for " + ultralytics_label_path(image))) << describe(d);
  EXPECT_TRUE(has_defect(d, "class 3 is not in 0..0")) << describe(d);
}

// Found by fuzz/reader_rules_fuzzer.cpp: a data.yaml whose split entry was a
// 300-character path made std::filesystem throw ("File name too long") out of
// check_for_reader, and a list of folders (which Ultralytics takes) threw a
// YAML conversion error. Each is now a defect naming data.yaml, or checked.
TEST_F(Formats, YoloDataYamlOfAnyShapeIsCheckedNotThrown) {
  const fs::path yolo = converted(tiny_, ExportFormat::kYolo, "formats_yaml_shapes");
  const std::string original = slurp(yolo / "data.yaml");
  auto with_train = [&](const std::string& value) {
    std::string text = original;
    const size_t at = text.find("train: images/train\n");
    EXPECT_NE(at, std::string::npos) << text;
    text.replace(at, std::string("train: images/train\n").size(), "train: " + value + "\n");
    std::ofstream(yolo / "data.yaml", std::ios::trunc) << text;
    return check_for_reader(yolo.string(), Reader::kYolo);
  };
  auto d = with_train("[images/train, images/val]");
  EXPECT_TRUE(d.empty()) << describe(d);
  d = with_train("{folder: images/train}");
  EXPECT_TRUE(has_defect(d, "'train' must be a path or a list of paths")) << describe(d);
  d = with_train(std::string(300, 'x'));
  EXPECT_TRUE(has_defect(d, "data.yaml")) << describe(d);
  EXPECT_TRUE(has_defect(d, "train: ")) << describe(d);
  EXPECT_TRUE(has_defect(d, "does not exist (File name too long)")) << describe(d);
}

TEST_F(Formats, ConvertRefusesWhatValidateWouldCatchAndWritesNothing) {
  struct Case {
    std::string name, damage_xml_from, damage_xml_to, expected;
  };
  const std::string id = lines_of(tiny_ / "ImageSets/Main/train.txt")[0];
  const auto voc = annotations::read_voc((tiny_ / "Annotations" / (id + ".xml")).string());
  ASSERT_FALSE(voc.objects.empty());
  const std::string xmin = "<xmin>" + std::to_string(voc.objects[0].box.xmin) + "</xmin>";
  const std::string width = "<width>" + std::to_string(voc.width) + "</width>";
  for (const Case& c : std::vector<Case>{
           {"min_above_max", xmin, "<xmin>" + std::to_string(voc.width) + "</xmin>", "has min > max"},
           {"size", width, "<width>" + std::to_string(voc.width * 2) + "</width>", "but"},
           {"deleted_image", "", "", "does not exist"}}) {
    const fs::path set = copy_of(tiny_, "formats_convert_" + c.name);
    const fs::path xml = set / "Annotations" / (id + ".xml");
    if (c.damage_xml_from.empty()) {
      fs::remove(set / "JPEGImages" / (id + ".jpg"));
    } else {
      std::string text = slurp(xml);
      ASSERT_NE(text.find(c.damage_xml_from), std::string::npos) << c.name;
      text.replace(text.find(c.damage_xml_from), c.damage_xml_from.size(), c.damage_xml_to);
      std::ofstream(xml) << text;
    }
    const fs::path out = testing::fresh_path("formats_convert_out_" + c.name);
    try {
      convert({set.string(), ExportFormat::kYolo, out.string(), false});
      ADD_FAILURE() << c.name << ": converted a damaged set";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(xml.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

TEST_F(Formats, SeedsAreStringsInEveryJsonFile) {
  const fs::path set = testing::fresh_path("formats_big_seed");
  tools::GenerateOptions o;
  o.scene_path = (tiny_.parent_path() / "formats_tiny.yaml").string();
  o.sequences = 1;
  o.frames = 1;
  o.out_dir = set.string();
  o.seed = 18446744073709551615ull;
  o.quiet = true;
  ASSERT_EQ(tools::run_generate(o), 0);
  const json manifest = json::parse(slurp(set / "manifest.json"));
  EXPECT_EQ(manifest["base_seed"], "18446744073709551615");
  EXPECT_TRUE(manifest["sequences"][0]["seed"].is_string());
  const json line = json::parse(lines_of(set / "groundtruth.jsonl")[0]);
  EXPECT_TRUE(line["conditions"]["seed"].is_string());
  EXPECT_EQ(line["conditions"]["seed"], manifest["sequences"][0]["seed"]);
}

}  // namespace
}  // namespace ldy::dataset
