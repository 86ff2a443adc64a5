#include "scenes/scene_loader.h"

#include "scenes/recipe.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/test_files.h"

namespace ldy::scenes {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_scene_text(yaml, "test.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneLoader, EmptyFileGivesTheDocumentedDefaults) {
  const auto s = load_scene_text("", "empty.yaml").description;
  EXPECT_EQ(s.camera.width, 1280);
  EXPECT_EQ(s.camera.height, 720);
  EXPECT_NEAR(s.camera.focal_px(), 684.7, 0.1);
  EXPECT_EQ(s.trajectory.start_altitude_m, 50.0);
  EXPECT_EQ(s.trajectory.end_altitude_m, 1.0);
  EXPECT_EQ(s.trajectory.fps, 30.0);
  EXPECT_EQ(s.marker.size_m, 1.0);
  EXPECT_NEAR(s.lighting.time.hours, 14.0, 1e-12);  // afternoon
  EXPECT_EQ(s.render.samples_per_pixel, 4);
  EXPECT_EQ(s.seed, 1u);
}

TEST(SceneLoader, TimeOfDayPresets) {
  EXPECT_NEAR(load_scene_text("lighting: {time_of_day: morning}", "t").description.lighting.time.hours, 10.0, 1e-12);
  EXPECT_NEAR(load_scene_text("lighting: {time_of_day: evening}", "t").description.lighting.time.hours, 18.0, 1e-12);
  EXPECT_NEAR(load_scene_text("lighting: {local_time: '07:45'}", "t").description.lighting.time.hours, 7.75, 1e-12);
}

TEST(SceneLoader, DistributionsAreSeededAndInRange) {
  const std::string yaml = R"(
trajectory:
  descent_speed_mps: {uniform: [4, 7]}
  yaw_deg: {normal: [0, 10]}
  offset_start_m: [{uniform: [-2, 2]}, 0.5]
marker:
  yaw_deg: {choice: [0, 90, 180]}
ground:
  texture: {choice: [grass, asphalt]}
)";
  std::set<double> speeds;
  std::set<std::string> textures;
  for (uint32_t sequence = 0; sequence < 40; ++sequence) {
    LoadOptions options;
    options.sequence = sequence;
    const auto a = load_scene_text(yaml, "t", options);
    const auto b = load_scene_text(yaml, "t", options);
    EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);  // deterministic
    const auto& d = a.description;
    EXPECT_GE(d.trajectory.descent_speed_mps, 4.0);
    EXPECT_LT(d.trajectory.descent_speed_mps, 7.0);
    EXPECT_GE(d.trajectory.offset_start_m.x(), -2.0);
    EXPECT_LE(d.trajectory.offset_start_m.x(), 2.0);
    EXPECT_EQ(d.trajectory.offset_start_m.y(), 0.5);
    EXPECT_TRUE(d.marker.yaw_deg == 0 || d.marker.yaw_deg == 90 || d.marker.yaw_deg == 180);
    speeds.insert(d.trajectory.descent_speed_mps);
    textures.insert(ldy::render::ground_family_name(d.ground.texture.family));
  }
  EXPECT_EQ(speeds.size(), 40u);
  EXPECT_EQ(textures.size(), 2u);
  LoadOptions other;
  other.seed = 77;
  EXPECT_NE(load_scene_text(yaml, "t", other).description.trajectory.descent_speed_mps,
            load_scene_text(yaml, "t").description.trajectory.descent_speed_mps);
}

TEST(SceneLoader, ResolvedSceneReloadsToTheSameValues) {
  const std::string yaml = "trajectory: {descent_speed_mps: {uniform: [4, 7]}}\nmarker: {yaw_deg: {normal: [0, 30]}}\n";
  const auto first = load_scene_text(yaml, "t", LoadOptions{5, 3});
  const auto again = load_scene_text(first.resolved_yaml, "resolved.yaml");
  EXPECT_EQ(again.description.trajectory.descent_speed_mps, first.description.trajectory.descent_speed_mps);
  EXPECT_EQ(again.description.marker.yaw_deg, first.description.marker.yaw_deg);
  EXPECT_EQ(again.description.seed, 5u);
  EXPECT_EQ(again.resolved_yaml, first.resolved_yaml);
}

struct BadInput {
  const char* yaml;
  const char* location;  // file:line expected in the message
  const char* key;       // key path expected in the message
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << "'" << b.yaml << "'"; }

class BadScene : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadScene, NamesFileLineAndKey) {
  const BadInput& bad = GetParam();
  const std::string message = error_of(bad.yaml);
  ASSERT_FALSE(message.empty()) << "no error for: " << bad.yaml;
  EXPECT_NE(message.find(bad.location), std::string::npos) << message;
  EXPECT_NE(message.find(bad.key), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BadScene,
    ::testing::Values(
        BadInput{"camera:\n  widht: 1280\n", "test.yaml:2:", "camera.widht"},                      // unknown key
        BadInput{"bogus: 1\n", "test.yaml:1:", "bogus"},                                            // unknown section
        BadInput{"camera:\n  width: wide\n", "test.yaml:2:", "camera.width"},                       // wrong type
        BadInput{"camera:\n  width: 12.5\n", "test.yaml:2:", "camera.width"},                       // not an integer
        BadInput{"trajectory:\n  start_altitude_m: -3\n", "test.yaml:2:", "trajectory.start_altitude_m"},  // range
        BadInput{"trajectory:\n  start_altitude_m: 5\n  end_altitude_m: 8\n", "test.yaml:3:", "trajectory.end_altitude_m"},
        BadInput{"marker:\n  yaw_deg: {uniform: [5]}\n", "test.yaml:2:", "marker.yaw_deg"},        // bad distribution
        BadInput{"marker:\n  yaw_deg: {gamma: [1, 2]}\n", "test.yaml:2:", "marker.yaw_deg"},       // unknown distribution
        BadInput{"marker:\n  size_m: {uniform: [0.5, 80]}\n", "test.yaml:2:", "marker.size_m"},    // drawn value out of range
        BadInput{"ground:\n  texture: lava\n", "test.yaml:2:", "ground.texture"},                   // bad enum
        BadInput{"ground:\n  texture: image\n  image: missing.png\n", "test.yaml:3:", "ground.image"},  // missing file
        BadInput{"lighting:\n  date: 2017-02-30\n", "test.yaml:2:", "lighting.date"},
        BadInput{"lighting:\n  time_of_day: noon\n", "test.yaml:2:", "lighting.time_of_day"},
        BadInput{"lighting:\n  time_of_day: morning\n  local_time: '09:00'\n", "test.yaml:3:", "lighting.local_time"},
        BadInput{"lighting:\n  shadows: maybe\n", "test.yaml:2:", "lighting.shadows"},
        BadInput{"trajectory:\n  offset_start_m: [1, 2, 3]\n", "test.yaml:2:", "trajectory.offset_start_m"},
        BadInput{"boxes:\n  - {x_m: 1, colour: red}\n", "test.yaml:2:", "boxes[0].colour"},
        BadInput{"render:\n  tile_size_px: 30\n", "test.yaml:2:", "render.tile_size_px"},
        BadInput{"camera: [1, 2]\n", "test.yaml:1:", "camera"},
        // Keys that are lists or mappings threw yaml-cpp's bare "bad conversion".
        BadInput{"camera:\n  ? [width]\n  : 3\n", "test.yaml:2:", "expected a plain key"},
        BadInput{"marker:\n  yaw_deg: {? [uniform]: [0, 1]}\n", "test.yaml:2:", "marker.yaw_deg"},
        BadInput{"camera:\n  width: [1280\n", "test.yaml:", "YAML syntax error"},
        BadInput{"seed: -4\n", "test.yaml:1:", "seed"},
        BadInput{"camera:\n  distortion: {k1: 2}\n", "test.yaml:2:", "camera.distortion.k1"},
        BadInput{"atmosphere:\n  fog_visibility_m: 5\n", "test.yaml:2:", "atmosphere.fog_visibility_m"},
        BadInput{"sensor:\n  iso: 50\n", "test.yaml:2:", "sensor.iso"},
        BadInput{"sensor:\n  gain: 2\n", "test.yaml:2:", "sensor.gain"},
        // A repeated key (the first used to win, the second was ignored).
        BadInput{"camera:\n  width: 640\n  width: 1280\n", "test.yaml:3:", "camera.width: appears twice"},
        BadInput{"seed: 1\nseed: 2\n", "test.yaml:2:", "seed: appears twice"}));

TEST(SceneLoader, ListsOfBoxesAndDecalsHaveALimitNamedInTheError) {
  // 198,000 boxes took over 60 s and 3.5 GB before anything was said.
  for (const std::string list : {"boxes", "decals"}) {
    std::string yaml = list + ":\n";
    for (int i = 0; i < 10000; ++i) yaml += "  - {x_m: 3}\n";
    EXPECT_EQ(error_of(yaml), "") << list << ": 10,000 are allowed";
    yaml += "  - {x_m: 3}\n";
    EXPECT_EQ(error_of(yaml), "test.yaml:2:3: " + list + ": 10001 " + list + "; at most 10000 are allowed");
  }
}

TEST(SceneLoader, DistractorsExpandIntoBoxesAndDecalsThatReload) {
  const std::string yaml = "distractors: {discs: 3, rings: 2, decoys: 1, poles: {choice: [1, 2]}, paint_lines: 2, covers: 1}\n";
  const auto first = load_scene_text(yaml, "t", LoadOptions{9, 0});
  const auto& d = first.description;
  EXPECT_EQ(d.decals.size(), 6u);
  EXPECT_GE(d.boxes.size(), 4u);
  for (const auto& decal : d.decals) {
    const double r = std::hypot(decal.centre_m.x(), decal.centre_m.y());
    EXPECT_GE(r, 1.2);
    EXPECT_LE(r, 15.0);
  }
  const auto again = load_scene_text(first.resolved_yaml, "resolved.yaml");
  ASSERT_EQ(again.description.decals.size(), d.decals.size());
  ASSERT_EQ(again.description.boxes.size(), d.boxes.size());
  EXPECT_EQ(again.description.decals[2].centre_m, d.decals[2].centre_m);
  EXPECT_EQ(again.description.boxes.back().size_m, d.boxes.back().size_m);
  EXPECT_EQ(again.resolved_yaml, first.resolved_yaml);
  // Another sequence draws other places.
  EXPECT_NE(load_scene_text(yaml, "t", LoadOptions{9, 1}).description.decals[0].centre_m, d.decals[0].centre_m);
}

TEST(SceneLoader, MissingFileIsAnError) {
  EXPECT_THROW(load_scene_file("/nonexistent/scene.yaml"), SceneError);
}

TEST(SceneLoader, EveryShippedSceneLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(LDY_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".yaml" || is_recipe_file(entry.path().string())) continue;
    SCOPED_TRACE(entry.path().string());
    const auto loaded = load_scene_file(entry.path().string());
    EXPECT_GT(loaded.description.trajectory.frame_count(), 1);
    ++count;
  }
  EXPECT_GE(count, 7);  // default plus the six paper presets
}

TEST(Recipe, DDroneCDB2RecipeHasTheTablesImageCount) {
  const auto entries = load_recipe(std::string(LDY_SOURCE_DIR) + "/scenes/ddronec-db2.yaml");
  ASSERT_EQ(entries.size(), 6u);
  int images = 0;
  for (const auto& e : entries) {
    images += e.images;
    // Every sequence must fit in its scene's descent.
    const auto scene = load_scene_file(e.scene_path).description;
    EXPECT_LE((e.images + e.sequences - 1) / e.sequences, scene.trajectory.frame_count()) << e.scene_path;
  }
  EXPECT_EQ(images, 10642);
}

TEST(Recipe, BadRecipesNameTheLine) {
  const std::string path = ldy::testing::fresh_path("bad_recipe.yaml").string();
  for (const char* text : {"recipe:\n  - {scene: nothere.yaml, sequences: 1, images: 3}\n",
                           "recipe:\n  - {scene: default.yaml, sequences: 0, images: 3}\n",
                           "recipe:\n  - {scene: default.yaml, images: 3, colour: red}\n"}) {
    std::ofstream(path) << text;
    std::filesystem::copy_file(std::string(LDY_SOURCE_DIR) + "/scenes/default.yaml",
                               ldy::testing::scratch_folder() / "default.yaml",
                               std::filesystem::copy_options::overwrite_existing);
    try {
      load_recipe(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":2:"), std::string::npos) << e.what();
    }
  }
}

// Found by fuzz/recipe_fuzzer.cpp: a key that is itself a list or a mapping
// threw yaml-cpp's bare "bad conversion", naming no file.
TEST(Recipe, AKeyThatIsNotPlainTextNamesTheFileAndLine) {
  const std::string path = ldy::testing::fresh_path("complex_key_recipe.yaml").string();
  for (const char* text : {"recipe:\n? - {scene: a}\n: 3\n", "recipe:\n  - {? [scene]: default.yaml, images: 3}\n"}) {
    std::ofstream(path, std::ios::trunc) << text;
    try {
      load_recipe(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected a plain key, not a list or a mapping"), std::string::npos)
          << e.what();
    }
  }
}

TEST(SceneLoader, PaperPresetsMatchTableFive) {
  const std::string dir = std::string(LDY_SOURCE_DIR) + "/scenes/";
  const auto far = load_scene_file(dir + "afternoon-far.yaml").description;
  EXPECT_EQ(far.trajectory.start_altitude_m, 50.0);
  EXPECT_EQ(far.trajectory.end_altitude_m, 10.0);
  EXPECT_EQ(far.trajectory.descent_speed_mps, 7.0);
  const auto close = load_scene_file(dir + "morning-close.yaml").description;
  EXPECT_EQ(close.trajectory.start_altitude_m, 10.0);
  EXPECT_EQ(close.trajectory.end_altitude_m, 1.0);
  EXPECT_EQ(close.trajectory.descent_speed_mps, 4.0);
  EXPECT_NEAR(load_scene_file(dir + "evening-far.yaml").description.lighting.time.hours, 18.0, 1e-12);
}

}  // namespace
}  // namespace ldy::scenes
