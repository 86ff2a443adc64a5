#include "dataset/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "render/image_io.h"
#include "render/random.h"
#include "scenes/recipe.h"

namespace ldy::dataset {

std::string sequence_id(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "seq%04d", index);
  return buf;
}

std::vector<int> spread_frames(int total, int count) {
  std::vector<int> frames;
  if (count <= 0 || count >= total) {
    for (int f = 0; f < total; ++f) frames.push_back(f);
    return frames;
  }
  for (int k = 0; k < count; ++k)
    frames.push_back(count == 1 ? 0 : int(std::lround(double(k) * (total - 1) / (count - 1))));
  return frames;
}

std::vector<SequencePlan> make_plan(const std::string& source, std::optional<int> sequences,
                                    std::optional<int> frames, uint64_t base_seed) {
  std::vector<std::pair<std::string, int>> groups;  // scene, images per sequence
  const bool recipe = scenes::is_recipe_file(source);
  if (recipe) {
    if (frames) throw std::runtime_error("--frames does not apply to a recipe (it sets images per scene)");
    int total = 0;
    for (const auto& e : scenes::load_recipe(source)) {
      for (int j = 0; j < e.sequences; ++j)
        groups.emplace_back(e.scene_path, e.images / e.sequences + (j < e.images % e.sequences ? 1 : 0));
      total += e.sequences;
    }
    if (sequences && *sequences != total)
      throw std::runtime_error(source + ": the recipe has " + std::to_string(total) +
                               " sequences; leave out --sequences or give " + std::to_string(total));
  } else {
    const int n = sequences.value_or(1);
    for (int i = 0; i < n; ++i) groups.emplace_back(source, frames.value_or(0));
  }
  std::vector<SequencePlan> plan;
  for (size_t i = 0; i < groups.size(); ++i) {
    SequencePlan s;
    s.index = int(i);
    s.id = sequence_id(s.index);
    s.scene_path = groups[i].first;
    s.image_budget = groups[i].second;
    s.seed = render::sequence_seed(base_seed, s.index);
    scenes::LoadOptions load;
    load.seed = s.seed;
    s.scene = scenes::load_scene_file(s.scene_path, load);
    const int total = s.scene.description.trajectory.frame_count();
    // --frames caps a sequence; a recipe's image count must fit in it.
    if (!recipe) s.image_budget = std::min(s.image_budget, total);
    if (s.image_budget > total)
      throw std::runtime_error(s.scene_path + ": sequence " + s.id + " needs " + std::to_string(s.image_budget) +
                               " images but its descent has " + std::to_string(total) + " frames");
    s.frames = spread_frames(total, s.image_budget);
    plan.push_back(std::move(s));
  }
  return plan;
}

std::string plan_fingerprint(const std::vector<SequencePlan>& plan) {
  uint64_t h = 14695981039346656037ull;
  auto add = [&](const std::string& text) {
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xffu) * 1099511628211ull;  // a separator no text byte sequence can fake
  };
  for (const SequencePlan& s : plan) {
    add(s.id);
    add(std::to_string(s.seed));
    for (int f : s.frames) add(std::to_string(f));
    add(s.scene.resolved_yaml);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string image_name(const SequencePlan& s, int frame) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05d%s", s.id.c_str(), frame,
                render::image_extension(s.scene.description.output.format));
  return buf;
}

}  // namespace ldy::dataset
