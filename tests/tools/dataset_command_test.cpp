#include "tools/dataset_command.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "annotations/frame_record.h"
#include "annotations/voc.h"
#include "tests/test_files.h"
#include "tests/test_process.h"
#include "tracker/frame_source.h"

namespace ldy::tools {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) { return testing::fresh_path("ds_" + name); }
using testing::slurp;

// Every file under a folder, by relative path, with its bytes.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = slurp(e.path());
  return files;
}

std::string tiny_scene() {
  const fs::path p = fresh("tiny.yaml");
  std::ofstream(p) << R"(camera: {width: 128, height: 80}
trajectory:
  start_altitude_m: 14
  end_altitude_m: 1
  descent_speed_mps: 6
  yaw_deg: {uniform: [0, 360]}
  offset_start_m: [{uniform: [-4, 4]}, {uniform: [-4, 4]}]
marker: {yaw_deg: {uniform: [0, 360]}}
ground: {texture: {choice: [grass, asphalt, concrete]}}
)";
  return p.string();
}

GenerateOptions options(const std::string& out, int sequences = 6, int frames = 3) {
  GenerateOptions o;
  o.scene_path = tiny_scene();
  o.sequences = sequences;
  o.frames = frames;
  o.out_dir = out;
  o.seed = 5;
  o.quiet = true;
  return o;
}

std::vector<std::string> lines(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Generate, WritesTheVocLayoutSplitBySequence) {
  const fs::path out = fresh("layout");
  ASSERT_EQ(run_generate(options(out.string())), 0);
  for (const char* p : {"JPEGImages", "Annotations", "ImageSets/Main/train.txt", "ImageSets/Main/val.txt",
                        "ImageSets/Main/test.txt", "ImageSets/Main/fold1_train.txt", "ImageSets/Main/fold1_test.txt",
                        "ImageSets/Main/fold2_train.txt", "ImageSets/Main/fold2_test.txt", "groundtruth.jsonl",
                        "manifest.json"})
    EXPECT_TRUE(fs::exists(out / p)) << p;
  EXPECT_FALSE(fs::exists(out / ".ldy-run.json"));
  const auto records = annotations::read_records((out / "groundtruth.jsonl").string());
  ASSERT_EQ(records.size(), 18u);
  std::map<std::string, std::string> sequence_of;
  for (const auto& r : records) {
    ASSERT_TRUE(r.sequence);
    sequence_of[fs::path(r.image).stem().string()] = *r.sequence;
    EXPECT_TRUE(r.conditions.is_object());
    EXPECT_TRUE(fs::exists(out / r.image)) << r.image;
  }
  // Each sequence sits in exactly one of train/val/test, and the folds swap.
  std::map<std::string, std::set<std::string>> split_of_sequence;
  size_t listed = 0;
  for (const char* split : {"train", "val", "test"})
    for (const auto& id : lines(out / "ImageSets/Main" / (std::string(split) + ".txt"))) {
      split_of_sequence[sequence_of.at(id)].insert(split);
      ++listed;
    }
  EXPECT_EQ(listed, records.size());
  for (const auto& [seq, splits] : split_of_sequence) EXPECT_EQ(splits.size(), 1u) << seq;
  EXPECT_EQ(lines(out / "ImageSets/Main/fold1_train.txt"), lines(out / "ImageSets/Main/fold2_test.txt"));
  EXPECT_EQ(lines(out / "ImageSets/Main/fold1_test.txt"), lines(out / "ImageSets/Main/fold2_train.txt"));
  EXPECT_EQ(run_validate(out.string()), 0);
  // Different sequences drew different scenes.
  std::set<std::string> resolved;
  for (const auto& e : fs::directory_iterator(out / "sequences"))
    if (e.path().extension() == ".json") resolved.insert(slurp(e.path()));
  EXPECT_EQ(resolved.size(), 6u);
}

TEST(Generate, ThreeShardsMergedEqualOneRunByteForByte) {
  const fs::path whole = fresh("whole");
  ASSERT_EQ(run_generate(options(whole.string())), 0);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    GenerateOptions o = options(fresh("shard" + std::to_string(i)).string());
    o.shard_index = i;
    o.shard_count = 3;
    ASSERT_EQ(run_generate(o), 0);
    shards.push_back(o.out_dir);
  }
  const fs::path merged = fresh("merged");
  ASSERT_EQ(run_merge(merged.string(), shards, true), 0);
  const auto a = tree(whole), b = tree(merged);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(bytes == b.at(path)) << path;
  }
  // A shard of another run is refused.
  GenerateOptions other = options(fresh("other").string());
  other.seed = 6;
  other.shard_index = 1;
  other.shard_count = 3;
  ASSERT_EQ(run_generate(other), 0);
  EXPECT_NE(run_merge(fresh("bad_merge").string(), {shards[0], other.out_dir}, true), 0);
  // The same shard twice is refused.
  EXPECT_NE(run_merge(fresh("twice").string(), {shards[0], shards[0]}, true), 0);
  // No shards, or a folder that holds something else: refused (exit 2), as a
  // bad option is; a failure exits 1.
  EXPECT_EQ(run_merge(fresh("none").string(), {}, true), 2);
  EXPECT_EQ(run_merge(whole.string(), shards, true), 2);
  // Two of the three shards: refused, with nothing written.
  const fs::path partial = fresh("two_of_three");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_merge(partial.string(), {shards[0], shards[2]}, false), 1);
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(said.find("the shards hold 4 of the run's 6 sequences (missing seq0001, seq0004)"), std::string::npos)
      << said;
  EXPECT_FALSE(fs::exists(partial));
  // A merge that fails on a file size limit is run again into the same
  // folder, and gives the same bytes; other shards into it are refused.
  const fs::path retried = fresh("retried");
  std::string command = "(trap '' XFSZ; ulimit -f 8; " + std::string(LDY_BINARY) + " merge --quiet --out " +
                        retried.string();
  for (const auto& s : shards) command += " " + s;
  const testing::ProcessResult failed = testing::run_command(command + ")");
  ASSERT_NE(failed.status, 0) << failed.output;
  EXPECT_NE(failed.output.find("File too large"), std::string::npos) << failed.output;
  EXPECT_EQ(run_merge(retried.string(), {shards[0], shards[1]}, true), 2);  // refused: exit 2
  ASSERT_EQ(run_merge(retried.string(), shards, true), 0);
  const auto c = tree(retried);
  ASSERT_EQ(a.size(), c.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(c.count(path)) << path;
    EXPECT_TRUE(bytes == c.at(path)) << path;
  }
}

TEST(Generate, ResumesAfterAKillWithoutDuplicatesOrTruncatedFiles) {
  const fs::path reference = fresh("uninterrupted");
  ASSERT_EQ(run_generate(options(reference.string())), 0);
  const fs::path out = fresh("killed");
  const std::string command =
      std::string(LDY_GENERATE_UNTIL_KILLED) + " 7 " + tiny_scene() + " 6 3 5 " + out.string();
  const int status = std::system(command.c_str());
  ASSERT_NE(status, 0) << "the run should have been killed";
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
  // Without --resume the folder is refused.
  EXPECT_NE(run_generate(options(out.string())), 0);
  // With other options it is refused too.
  GenerateOptions changed = options(out.string(), 6, 4);
  changed.resume = true;
  EXPECT_NE(run_generate(changed), 0);
  GenerateOptions resume = options(out.string());
  resume.resume = true;
  ASSERT_EQ(run_generate(resume), 0);
  const auto a = tree(reference), b = tree(out);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(bytes == b.at(path)) << path;
  }
}

TEST(Generate, ResumeComparesTheScenesContentNotItsPath) {
  const fs::path reference = fresh("resume_reference");
  ASSERT_EQ(run_generate(options(reference.string())), 0);
  const std::string scene = tiny_scene();
  const std::string original = slurp(scene);
  auto killed_run = [&](const fs::path& out) {
    const std::string command =
        std::string(LDY_GENERATE_UNTIL_KILLED) + " 7 " + scene + " 6 3 5 " + out.string();
    ASSERT_NE(std::system(command.c_str()), 0) << "the run should have been killed";
  };
  // Edited between the kill and the resume (the width): refused, nothing added.
  const fs::path edited = fresh("resume_edited");
  killed_run(edited);
  const auto before = tree(edited);
  GenerateOptions o = options(edited.string());  // (rewrites the scene file: edit it after)
  o.scene_path = scene;
  o.resume = true;
  std::ofstream(scene) << std::string(original).replace(original.find("width: 128"), 10, "width: 160");
  EXPECT_EQ(run_generate(o), 2);
  EXPECT_EQ(tree(edited), before);
  std::ofstream(scene) << original;
  // The same file under another name (a link to it): resumed under the name
  // the run started with, byte-identical to an uninterrupted run.
  const fs::path renamed = fresh("resume_renamed");
  killed_run(renamed);
  const fs::path link = fresh("tiny_link.yaml");
  fs::create_symlink(scene, link);
  o.out_dir = renamed.string();
  o.scene_path = link.string();
  ASSERT_EQ(run_generate(o), 0);
  const auto a = tree(reference), b = tree(renamed);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    ASSERT_TRUE(b.count(path)) << path;
    EXPECT_TRUE(bytes == b.at(path)) << path;
  }
  // A finished set resumed after an edit: refused too, not "already complete".
  std::ofstream(scene) << std::string(original).replace(original.find("width: 128"), 10, "width: 160");
  o.scene_path = scene;
  EXPECT_EQ(run_generate(o), 2);
  std::ofstream(scene) << original;
  EXPECT_EQ(run_generate(o), 0);
}

TEST(Generate, RefusesBadInputAndWritesNothing) {
  const fs::path out = fresh("bad");
  GenerateOptions o = options(out.string());
  const fs::path bad = fresh("bad.yaml");
  std::ofstream(bad) << "camera: {widht: 3}\n";
  o.scene_path = bad.string();
  EXPECT_EQ(run_generate(o), 2);
  EXPECT_FALSE(fs::exists(out));
  o = options(out.string(), 2, 500);  // more frames than the descent has: all of them
  o.out_dir = fresh("cap").string();
  EXPECT_EQ(run_generate(o), 0);
  EXPECT_EQ(annotations::read_records((fs::path(o.out_dir) / "groundtruth.jsonl").string()).size(), 2u * 66u);
  GenerateOptions unwritable = options("/proc/ldy_no_such_place");
  EXPECT_EQ(run_generate(unwritable), 1);
  int i, n;
  EXPECT_FALSE(parse_shard("3/3", i, n));
  EXPECT_FALSE(parse_shard("1/0", i, n));
  EXPECT_FALSE(parse_shard("a/b", i, n));
  EXPECT_TRUE(parse_shard("2/3", i, n));
}

class Validate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = fresh("validate_clean");
    ASSERT_EQ(run_generate(options(clean_.string(), 3, 2)), 0);
  }
  // A copy of the clean dataset to plant one defect in.
  fs::path copy(const std::string& name) {
    const fs::path dst = fresh("validate_" + name);
    fs::copy(clean_, dst, fs::copy_options::recursive);
    return dst;
  }
  static fs::path clean_;
};
fs::path Validate::clean_;

std::string first_id(const fs::path& dir) { return lines(dir / "ImageSets/Main/train.txt").at(0); }

// What run_validate printed, and its exit code.
std::pair<int, std::string> validate_output(const fs::path& d) {
  ::testing::internal::CaptureStdout();
  const int code = run_validate(d.string());
  return {code, ::testing::internal::GetCapturedStdout()};
}

TEST_F(Validate, CleanDatasetPasses) { EXPECT_EQ(run_validate(clean_.string()), 0); }

TEST_F(Validate, MissingAnnotation) {
  const fs::path d = copy("missing_xml");
  fs::remove(d / "Annotations" / (first_id(d) + ".xml"));
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find("DEFECT " + (d / "JPEGImages" / (first_id(d) + ".jpg")).string() + ": image has no annotation"),
            std::string::npos)
      << said;
}

TEST_F(Validate, BoxOutsideTheImage) {
  const fs::path d = copy("box_out");
  const fs::path xml = d / "Annotations" / (first_id(d) + ".xml");
  auto a = annotations::read_voc(xml.string());
  ASSERT_FALSE(a.objects.empty());
  a.objects[0].box.xmax = a.width + 5;
  annotations::write_voc(xml.string(), a);
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find(xml.string() + ": object 'marker' box ["), std::string::npos) << said;
  EXPECT_NE(said.find("] is not inside the 128x80 image"), std::string::npos) << said;
}

TEST_F(Validate, CentreOutsideTheBox) {
  const fs::path d = copy("centre_out");
  auto records = annotations::read_records((d / "groundtruth.jsonl").string());
  for (auto& r : records)
    if (r.bbox_px && r.visible_fraction >= 1.0) {
      (*r.center_px)[0] = (*r.bbox_px)[2] + 10.0;
      break;
    }
  annotations::write_records((d / "groundtruth.jsonl").string(), records);
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find(") lies outside bbox_px"), std::string::npos) << said;
}

TEST_F(Validate, ATruncatedJpegIsADefectAndTrackingItIsAnError) {
  // `head -c 2000` of a frame: libjpeg decodes it with grey rows and a
  // warning, so validate passed it and ldy track went on silently.
  const fs::path d = copy("truncated_jpeg");
  const fs::path image = d / "JPEGImages" / (first_id(d) + ".jpg");
  fs::resize_file(image, 2000);
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_validate(d.string()), 1);
  const std::string said = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(said.find(image.string() + ": is truncated: no JPEG end-of-image marker"), std::string::npos) << said;
  auto source = tracker::open_frame_source(d.string());
  tracker::Frame f;
  std::string error;
  try {
    while (source->next(f)) {
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_NE(error.find(image.string() + ": is truncated"), std::string::npos) << error;
}

TEST_F(Validate, DeletedAndDuplicatedGroundTruthLinesAreDefects) {
  const fs::path d = copy("gt_lines");
  const fs::path gt = d / "groundtruth.jsonl";
  std::vector<std::string> l = lines(gt);
  ASSERT_EQ(l.size(), 6u);
  const std::string deleted_image = nlohmann::json::parse(l[1])["image"].get<std::string>();
  const std::string duplicated_image = nlohmann::json::parse(l[3])["image"].get<std::string>();
  std::ofstream out(gt, std::ios::trunc);
  for (size_t i = 0; i < l.size(); ++i)
    if (i != 1) out << l[i] << "\n";
  out << l[3] << "\n";  // line 6 repeats line 3 (the old line 4)
  out.close();
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find((d / deleted_image).string() + ": image has no line in groundtruth.jsonl"), std::string::npos)
      << said;
  EXPECT_NE(said.find(gt.string() + ":6: '" + duplicated_image + "' is also on line 3"), std::string::npos) << said;
}

TEST_F(Validate, AMissingBrokenOrStaleManifestIsADefect) {
  const fs::path missing = copy("no_manifest");
  fs::remove(missing / "manifest.json");
  auto [code, said] = validate_output(missing);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find((missing / "manifest.json").string() + ": missing"), std::string::npos) << said;
  const fs::path broken = copy("broken_manifest");
  fs::resize_file(broken / "manifest.json", 40);
  std::tie(code, said) = validate_output(broken);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find((broken / "manifest.json").string() + ": not valid JSON"), std::string::npos) << said;
  const fs::path stale = copy("stale_manifest");
  auto manifest = nlohmann::json::parse(slurp(stale / "manifest.json"));
  manifest["images"] = 7;
  manifest["sequences"][0]["images"] = 3;
  std::ofstream(stale / "manifest.json") << manifest.dump(2);
  std::tie(code, said) = validate_output(stale);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find("manifest.json: field 'images' is 7 but groundtruth.jsonl has 6 lines"), std::string::npos)
      << said;
  EXPECT_NE(said.find("manifest.json: field 'sequences[0].images' is 3 but groundtruth.jsonl has 2 lines of "
                      "sequence seq0000"),
            std::string::npos)
      << said;
}

TEST_F(Validate, TwoObjectsInAnImageAndInvertedBoxesAreNamed) {
  const fs::path d = copy("two_objects");
  const fs::path xml = d / "Annotations" / (first_id(d) + ".xml");
  auto a = annotations::read_voc(xml.string());
  ASSERT_EQ(a.objects.size(), 1u);
  a.objects.push_back(a.objects[0]);
  std::swap(a.objects[1].box.xmin, a.objects[1].box.xmax);
  a.objects[1].box.xmax = a.objects[1].box.xmin - 3;
  annotations::write_voc(xml.string(), a);
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find(xml.string() + ": 2 objects, but "), std::string::npos) << said;
  EXPECT_NE(said.find("has xmin > xmax"), std::string::npos) << said;
  EXPECT_EQ(said.find("is not inside"), std::string::npos) << said;
}

TEST_F(Validate, SplitListNamesAMissingImage) {
  const fs::path d = copy("bad_list");
  std::ofstream(d / "ImageSets/Main/val.txt", std::ios::app) << "seq9999_00000\n";
  const auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find("val.txt:" + std::to_string(lines(d / "ImageSets/Main/val.txt").size()) +
                      ": 'seq9999_00000' has no image or annotation"),
            std::string::npos)
      << said;
}

TEST_F(Validate, BrokenXmlAndSequenceLeak) {
  const fs::path d = copy("broken_xml");
  std::ofstream(d / "Annotations" / (first_id(d) + ".xml")) << "<annotation><filename>x";
  auto [code, said] = validate_output(d);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find("DEFECT " + (d / "Annotations" / (first_id(d) + ".xml")).string()), std::string::npos) << said;
  const fs::path leak = copy("leak");
  std::ofstream(leak / "ImageSets/Main/test.txt", std::ios::app) << first_id(leak) << "\n";
  std::tie(code, said) = validate_output(leak);
  EXPECT_EQ(code, 1);
  EXPECT_NE(said.find(" is in both train and test"), std::string::npos) << said;
}

TEST_F(Validate, ConvertsToYoloAndCocoAndRefusesAnUnknownFormat) {
  const fs::path yolo = fresh("yolo");
  ASSERT_EQ(run_convert(clean_.string(), "yolo", yolo.string(), false), 0);
  EXPECT_EQ(slurp(yolo / "obj.names"), "marker\n");
  EXPECT_TRUE(fs::exists(yolo / "data.yaml"));
  const fs::path coco = fresh("coco");
  ASSERT_EQ(run_convert(clean_.string(), "coco", coco.string(), false), 0);
  const auto doc = nlohmann::json::parse(slurp(coco / "annotations" / "instances_all.json"));
  EXPECT_EQ(doc["images"].size(), 6u);
  const fs::path bad = fresh("bad_format");
  EXPECT_EQ(run_convert(clean_.string(), "darknet", bad.string(), false), 2);  // a bad option: exit 2
  EXPECT_EQ(run_convert(clean_.string(), "yolo", yolo.string(), false), 2);     // a folder not empty: exit 2
  EXPECT_EQ(run_convert((clean_ / "no_such_set").string(), "yolo", fresh("from_nothing").string(), false), 1);  // a failure
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(Validate, ListsTrainvalAndPerClassListsAsVoc) {
  const auto train = lines(clean_ / "ImageSets/Main/train.txt");
  const auto val = lines(clean_ / "ImageSets/Main/val.txt");
  std::vector<std::string> expected = train;
  expected.insert(expected.end(), val.begin(), val.end());
  EXPECT_EQ(lines(clean_ / "ImageSets/Main/trainval.txt"), expected);
  const auto per_class = lines(clean_ / "ImageSets/Main/marker_trainval.txt");
  ASSERT_EQ(per_class.size(), expected.size());
  for (size_t i = 0; i < per_class.size(); ++i) {
    const std::string id = expected[i];
    const auto voc = annotations::read_voc((clean_ / "Annotations" / (id + ".xml")).string());
    const std::string flag = voc.objects.empty() ? "-1" : voc.objects[0].difficult ? " 0" : " 1";
    EXPECT_EQ(per_class[i], id + " " + flag);
    EXPECT_EQ(voc.folder, "ds_tiny");  // named after the scene file, as VOC names VOC2007
  }
}

}  // namespace
}  // namespace ldy::tools
