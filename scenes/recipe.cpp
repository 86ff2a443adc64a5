#include "scenes/recipe.h"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "scenes/scene_loader.h"

namespace ldy::scenes {

namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& at, const std::string& key,
                       const std::string& what) {
  std::string where = file;
  if (at && at.Mark().line >= 0)
    where += ":" + std::to_string(at.Mark().line + 1) + ":" + std::to_string(at.Mark().column + 1);
  throw SceneError(where + ": " + key + ": " + what);
}

YAML::Node load(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SceneError(path + ": cannot open");
  } catch (const YAML::ParserException& e) {
    throw SceneError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

// A mapping key as text; a key that is itself a list or a mapping (YAML's
// "? " form; found by fuzz/recipe_fuzzer.cpp, it threw yaml-cpp's "bad
// conversion" without the file) is an error at its line.
std::string key_text(const std::string& file, const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) fail(file, key, where, "expected a plain key, not a list or a mapping");
  return key.Scalar();
}

}  // namespace

bool is_recipe_file(const std::string& path) {
  const YAML::Node root = load(path);
  return root.IsMap() && root["recipe"];
}

std::vector<RecipeEntry> load_recipe(const std::string& path) {
  const YAML::Node root = load(path);
  if (!root.IsMap() || !root["recipe"]) fail(path, root, "recipe", "missing");
  for (const auto& kv : root) {
    const std::string k = key_text(path, kv.first, "recipe file");
    if (k != "recipe") fail(path, kv.first, k, "unknown key");
  }
  const YAML::Node list = root["recipe"];
  if (!list.IsSequence() || list.size() == 0) fail(path, list, "recipe", "expected a non-empty list");
  std::vector<RecipeEntry> entries;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string key = "recipe[" + std::to_string(i) + "]";
    if (!item.IsMap()) fail(path, item, key, "expected {scene, sequences, images}");
    RecipeEntry e;
    for (const auto& kv : item) {
      const std::string k = key_text(path, kv.first, key);
      int value = 0;
      if (k == "scene") {
        if (!kv.second.IsScalar()) fail(path, kv.second, key + ".scene", "expected a file name");
        const std::filesystem::path p(kv.second.as<std::string>());
        e.scene_path = p.is_absolute() ? p.string()
                                       : (std::filesystem::path(path).parent_path() / p).lexically_normal().string();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(e.scene_path, ec))
          fail(path, kv.second, key + ".scene", "no such file: " + e.scene_path);
      } else if (k == "sequences" || k == "images") {
        if (!kv.second.IsScalar() || !YAML::convert<int>::decode(kv.second, value) || value < 1)
          fail(path, kv.second, key + "." + k, "expected a positive integer");
        (k == "sequences" ? e.sequences : e.images) = value;
      } else {
        fail(path, kv.first, key + "." + k, "unknown key");
      }
    }
    if (e.scene_path.empty()) fail(path, item, key + ".scene", "missing");
    if (e.images == 0) fail(path, item, key + ".images", "missing");
    if (e.images < e.sequences) fail(path, item, key + ".images", "fewer images than sequences");
    entries.push_back(e);
  }
  return entries;
}

}  // namespace ldy::scenes
