#include "dataset/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "annotations/atomic_file.h"
#include "annotations/seed_json.h"
#include "annotations/voc.h"
#include "render/random.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

std::string image_id(const std::string& image_path) { return fs::path(image_path).stem().string(); }

std::map<std::string, SequenceOnDisk> read_sequences(const fs::path& dir) {
  std::map<std::string, SequenceOnDisk> out;
  if (!fs::is_directory(dir / "sequences")) return out;
  for (const auto& e : fs::directory_iterator(dir / "sequences")) {
    if (e.path().extension() != ".jsonl") continue;
    const fs::path params_path = fs::path(e.path()).replace_extension(".json");
    if (!fs::exists(params_path)) continue;
    SequenceOnDisk s;
    std::ifstream in(params_path);
    try {
      s.params = json::parse(in);
    } catch (const json::exception& ex) {
      throw std::runtime_error(params_path.string() + ": not valid JSON: " + ex.what());
    }
    s.records = annotations::read_records(e.path().string());
    out[e.path().stem().string()] = std::move(s);
  }
  return out;
}

std::map<std::string, SplitAssignment> assign_splits(const std::map<std::string, SequenceOnDisk>& seqs,
                                                uint64_t base_seed) {
  std::map<std::string, std::vector<std::pair<double, std::string>>> by_scene;
  for (const auto& [id, s] : seqs) {
    const int index = s.params.at("index").get<int>();
    const double u = render::philox_uniform4(base_seed, render::RandomStream::kDatasetSplit, uint32_t(index), 0, 0)[0];
    by_scene[s.params.at("scene").get<std::string>()].emplace_back(u, id);
  }
  std::map<std::string, SplitAssignment> out;
  for (auto& [scene, members] : by_scene) {
    std::sort(members.begin(), members.end());
    const int n = int(members.size());
    int n_test = int(std::lround(0.15 * n)), n_val = int(std::lround(0.15 * n));
    if (n >= 3) n_test = std::max(n_test, 1), n_val = std::max(n_val, 1);
    if (n == 2) n_test = 1, n_val = 0;
    for (int i = 0; i < n; ++i) {
      SplitAssignment a;
      a.split = i < n - n_test - n_val ? "train" : i < n - n_test ? "val" : "test";
      a.fold = i < (n + 1) / 2 ? 1 : 2;
      out[members[i].second] = a;
    }
  }
  return out;
}

void finalize(const fs::path& dir) {
  const auto seqs = read_sequences(dir);
  if (seqs.empty()) throw std::runtime_error(dir.string() + ": no finished sequence to list");
  const uint64_t base_seed = annotations::seed_from_json(seqs.begin()->second.params.at("base_seed"),
                                                         seqs.begin()->first + ".json: base_seed");
  const std::string source = seqs.begin()->second.params.at("source").get<std::string>();
  const auto assignment = assign_splits(seqs, base_seed);
  std::vector<annotations::FrameRecord> all;
  std::map<std::string, std::vector<std::string>> lists;
  json manifest_sequences = json::array();
  for (const auto& [id, s] : seqs) {
    const SplitAssignment& a = assignment.at(id);
    for (const auto& r : s.records) {
      all.push_back(r);
      const std::string listed = image_id(r.image);
      lists[a.split].push_back(listed);
      lists[a.fold == 1 ? "fold1_train" : "fold1_test"].push_back(listed);
      lists[a.fold == 1 ? "fold2_test" : "fold2_train"].push_back(listed);
    }
    json entry = s.params;
    entry["split"] = a.split;
    entry["fold"] = a.fold;
    entry["images"] = s.records.size();
    manifest_sequences.push_back(entry);
  }
  annotations::write_records((dir / "groundtruth.jsonl").string(), all);
  // VOC's lists: the main sets (trainval = train + val, as VOCDetection and
  // the devkit expect), the paper's folds, and per class "<id>  1" (present),
  // "<id> -1" (absent) or "<id>  0" (present but difficult).
  lists["trainval"] = lists["train"];
  lists["trainval"].insert(lists["trainval"].end(), lists["val"].begin(), lists["val"].end());
  std::map<std::string, int> presence;
  for (const auto& r : all) {
    const annotations::VocAnnotation voc = annotations::voc_from_record(r, "");
    presence[image_id(r.image)] = voc.objects.empty() ? -1 : voc.objects[0].difficult ? 0 : 1;
  }
  fs::create_directories(dir / "ImageSets" / "Main");
  const fs::path main = dir / "ImageSets" / "Main";
  for (const char* name :
       {"train", "val", "trainval", "test", "fold1_train", "fold1_test", "fold2_train", "fold2_test"}) {
    std::string text;
    for (const auto& id : lists[name]) text += id + "\n";
    annotations::write_text_atomically((main / (std::string(name) + ".txt")).string(), text);
  }
  for (const char* name : {"train", "val", "trainval", "test"}) {
    std::string text;
    char flag[8];
    for (const auto& id : lists[name]) {
      std::snprintf(flag, sizeof flag, " %2d\n", presence[id]);
      text += id + flag;
    }
    annotations::write_text_atomically((main / ("marker_" + std::string(name) + ".txt")).string(), text);
  }
  json manifest = {{"program", "ldy"},
                   {"version", LDY_VERSION},
                   {"source", source},
                   {"base_seed", annotations::seed_to_json(base_seed)},
                   {"images", all.size()},
                   {"sequences", manifest_sequences}};
  annotations::write_text_atomically((dir / "manifest.json").string(), manifest.dump(2) + "\n");
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos)
      fs::remove(e.path(), ec);
  }
}

// The JSON of a marker file (.ldy-run.json, .ldy-merge.json): nullopt when
// absent, null when unreadable or broken (it then matches no run).
std::optional<json> read_marker_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();
  }
}

bool has_entries(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
}

}  // namespace ldy::dataset
