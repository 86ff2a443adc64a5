// The dataset library's own interface, below the `ldy` commands: options
// checked by field, refusals told apart from failures, progress reported
// through callbacks, merge counts, and validation's defects by kind.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dataset/generate.h"
#include "dataset/layout.h"
#include "dataset/merge.h"
#include "dataset/plan.h"
#include "dataset/validate.h"
#include "tests/test_files.h"

namespace ldy::dataset {
namespace {

namespace fs = std::filesystem;

std::string tiny_scene() {
  const fs::path p = testing::fresh_path("lib_tiny.yaml");
  std::ofstream(p) << "camera: {width: 96, height: 64}\n"
                      "trajectory: {start_altitude_m: 10, end_altitude_m: 1, descent_speed_mps: 6}\n";
  return p.string();
}

GenerateOptions tiny(const fs::path& out, int sequences = 4, int frames = 2) {
  GenerateOptions o;
  o.scene_path = tiny_scene();
  o.sequences = sequences;
  o.frames = frames;
  o.seed = 3;
  o.out_dir = out.string();
  return o;
}

std::string refusal(const GenerateOptions& o) {
  try {
    o.check();
  } catch (const RefusedRequest& e) {
    return e.what();
  }
  return "";
}

size_t count_kind(const ValidationReport& r, DefectKind kind) {
  return size_t(std::count_if(r.defects.begin(), r.defects.end(), [&](const Defect& d) { return d.kind == kind; }));
}

std::string all_defects(const ValidationReport& r) {
  std::string text;
  for (const Defect& d : r.defects) text += d.text() + "\n";
  return text;
}

TEST(DatasetOptions, CheckNamesTheBadField) {
  GenerateOptions o = tiny("x");
  EXPECT_EQ(refusal(o), "");
  o.sequences = 0;
  EXPECT_EQ(refusal(o), "--sequences must be at least 1");
  o = tiny("x");
  o.frames = -2;
  EXPECT_EQ(refusal(o), "--frames must be at least 1");
  o = tiny("x");
  o.shard_index = 3, o.shard_count = 3;
  EXPECT_EQ(refusal(o), "--shard must be I/N with 0 <= I < N");
  o = tiny("x");
  o.threads = -1;
  EXPECT_EQ(refusal(o), "--threads must be 0 (all cores) or more");
  o = tiny("");
  EXPECT_EQ(refusal(o), "--out is empty");
}

TEST(DatasetPlan, FramesAreSpreadOverTheDescentAndSeedsDiffer) {
  EXPECT_EQ(spread_frames(10, 4), (std::vector<int>{0, 3, 6, 9}));
  EXPECT_EQ(spread_frames(3, 5), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(spread_frames(4, 0), (std::vector<int>{0, 1, 2, 3}));
  const auto plan = make_plan(tiny_scene(), 3, 2, 3);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[2].id, "seq0002");
  EXPECT_NE(plan[0].seed, plan[1].seed);
  EXPECT_EQ(plan[0].frames.size(), 2u);
  EXPECT_EQ(image_name(plan[1], 7), "seq0001_00007.jpg");
  // The fingerprint follows the content: another base seed, another plan.
  EXPECT_EQ(plan_fingerprint(plan), plan_fingerprint(make_plan(tiny_scene(), 3, 2, 3)));
  EXPECT_NE(plan_fingerprint(plan), plan_fingerprint(make_plan(tiny_scene(), 3, 2, 4)));
}

TEST(DatasetGenerate, ReportsProgressAndRefusesAFullFolderWithoutWriting) {
  const fs::path out = testing::fresh_path("lib_generated");
  GenerateOptions o = tiny(out);
  std::vector<std::pair<int, int>> progress;
  std::vector<int> written;
  o.on_progress = [&](int done, int total) { progress.emplace_back(done, total); };
  o.on_frame_written = [&](int n) { written.push_back(n); };
  ASSERT_EQ(generate(o), GenerateOutcome::kGenerated);
  ASSERT_EQ(progress.size(), 8u);
  EXPECT_EQ(progress.front(), std::make_pair(1, 8));
  EXPECT_EQ(progress.back(), std::make_pair(8, 8));
  EXPECT_EQ(written, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_TRUE(validate(out.string()).defects.empty()) << all_defects(validate(out.string()));
  // Again into the same folder: refused (not a failure), nothing changed.
  const auto before = fs::last_write_time(out / "manifest.json");
  EXPECT_THROW(generate(tiny(out)), RefusedRequest);
  o.resume = true;
  EXPECT_EQ(generate(o), GenerateOutcome::kAlreadyComplete);
  EXPECT_EQ(fs::last_write_time(out / "manifest.json"), before);
  // A scene that does not exist is a refusal too; a folder that cannot be
  // created is a failure.
  GenerateOptions missing = tiny(testing::fresh_path("lib_missing"));
  missing.scene_path = "no/such/scene.yaml";
  EXPECT_THROW(generate(missing), RefusedRequest);
  GenerateOptions blocked = tiny(out / "manifest.json" / "below");
  try {
    generate(blocked);
    ADD_FAILURE() << "generated below a file";
  } catch (const RefusedRequest& e) {
    ADD_FAILURE() << "refused: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create folder"), std::string::npos) << e.what();
  }
}

TEST(DatasetMerge, CountsWhatItJoined) {
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    GenerateOptions o = tiny(testing::fresh_path("lib_shard" + std::to_string(i)));
    o.shard_index = i, o.shard_count = 2;
    ASSERT_EQ(generate(o), GenerateOutcome::kGenerated);
    shards.push_back(o.out_dir);
  }
  const fs::path out = testing::fresh_path("lib_merged");
  const MergeSummary merged = merge(out.string(), shards);
  EXPECT_EQ(merged.sequences, 4);
  EXPECT_EQ(merged.images, 8);
  EXPECT_FALSE(fs::exists(out / kMergeFile));
  // One shard alone is not the whole run.
  try {
    merge(testing::fresh_path("lib_half").string(), {shards[0]});
    ADD_FAILURE() << "merged half a run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the shards hold 2 of the run's 4 sequences"), std::string::npos) << e.what();
  }
}

class DatasetValidate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = testing::fresh_path("lib_clean");
    ASSERT_EQ(generate(tiny(clean_, 6, 2)), GenerateOutcome::kGenerated);
  }
  static fs::path copy(const std::string& name) {
    const fs::path d = testing::fresh_path(name);
    fs::copy(clean_, d, fs::copy_options::recursive);
    return d;
  }
  static std::string first_train_id(const fs::path& d) {
    std::ifstream in(d / "ImageSets/Main/train.txt");
    std::string id;
    std::getline(in, id);
    return id;
  }
  static inline fs::path clean_;
};

TEST_F(DatasetValidate, ACleanFolderHasCountsAndNoDefects) {
  const ValidationReport r = validate(clean_.string());
  EXPECT_EQ(r.images, 12u);
  EXPECT_EQ(r.annotations, 12u);
  EXPECT_TRUE(r.defects.empty()) << all_defects(r);
  EXPECT_EQ(r.images_per_list.at("trainval"), r.images_per_list.at("train") + r.images_per_list.at("val"));
  int conditions = 0;
  for (const auto& [name, n] : r.images_per_condition) conditions += n;
  EXPECT_EQ(conditions, 12);
}

TEST_F(DatasetValidate, EachDefectHasItsKind) {
  const fs::path d = copy("lib_broken");
  const std::string id = first_train_id(d);
  fs::remove(d / "Annotations" / (id + ".xml"));
  std::ofstream(d / "manifest.json") << "{\"images\": 3, \"sequences\": []}\n";
  std::ofstream(d / "ImageSets/Main/val.txt", std::ios::app) << id << "\n";
  const ValidationReport r = validate(d.string());
  EXPECT_EQ(count_kind(r, DefectKind::kImageWithoutAnnotation), 1u) << all_defects(r);
  EXPECT_EQ(count_kind(r, DefectKind::kBadManifest), 1u) << all_defects(r);
  EXPECT_GE(count_kind(r, DefectKind::kSequenceInTwoSplits), 1u) << all_defects(r);
  // The id now listed in val has no annotation: one more list defect per list naming it.
  EXPECT_GE(count_kind(r, DefectKind::kBadListEntry), 2u) << all_defects(r);
  for (const Defect& defect : r.defects) {
    if (defect.kind == DefectKind::kImageWithoutAnnotation) {
      EXPECT_EQ(defect.text(), (d / "JPEGImages" / (id + ".jpg")).string() + ": image has no annotation");
    }
  }
  EXPECT_EQ(count_kind(r, DefectKind::kMissingFolder), 0u);
  fs::remove_all(d / "ImageSets");
  EXPECT_EQ(count_kind(validate(d.string()), DefectKind::kMissingFolder), 1u);
}

}  // namespace
}  // namespace ldy::dataset
