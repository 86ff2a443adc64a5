#include "dataset/merge.h"

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "annotations/atomic_file.h"
#include "dataset/layout.h"
#include "dataset/plan.h"
#include "dataset/refused_request.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

MergeSummary merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs) {
  const fs::path out(out_dir);
  if (shard_dirs.empty()) throw RefusedRequest("no shard folders given");
  // A merge that failed (a full disk) is run again with the same shards
  // into the same folder: what it copied is copied again.
  const json merge = {{"shards", shard_dirs}};
  if (has_entries(out)) {
    const std::optional<json> previous = read_marker_file(out / kMergeFile);
    if (!previous) throw RefusedRequest(out.string() + " is not empty");
    if (*previous != merge)
      throw RefusedRequest(out.string() + " holds an unfinished merge of other shards (" + previous->dump() +
                               "); merge those again, or into a new folder");
  }
  std::optional<json> identity;
  std::map<std::string, fs::path> seen;
  std::optional<int> plan_sequences;
  for (const auto& shard : shard_dirs) {
    const fs::path dir(shard);
    if (fs::exists(dir / kRunFile)) throw std::runtime_error(shard + ": the shard's run is not finished");
    if (!fs::exists(dir / "manifest.json")) throw std::runtime_error(shard + ": no manifest.json: not an ldy dataset");
    for (const auto& [id, s] : read_sequences(dir)) {
      json who = {{"source", s.params.at("source")}, {"base_seed", s.params.at("base_seed")}};
      if (s.params.contains("plan")) who["plan"] = s.params["plan"];
      if (!identity) identity = who;
      if (who != *identity)
        throw std::runtime_error(shard + ": sequence " + id + " comes from another run (" + who.dump() +
                                 " vs " + identity->dump() + ")");
      if (seen.count(id)) throw std::runtime_error(shard + ": sequence " + id + " is also in " + seen[id].string());
      seen[id] = dir;
      if (s.params.contains("plan_sequences")) plan_sequences = s.params["plan_sequences"].get<int>();
    }
  }
  // Every sequence of the run, from all its shards.
  if (plan_sequences) {
    std::vector<std::string> missing;
    for (int i = 0; i < *plan_sequences; ++i)
      if (!seen.count(sequence_id(i))) missing.push_back(sequence_id(i));
    if (!missing.empty()) {
      std::string list;
      for (size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
      if (missing.size() > 5) list += ", ...";
      throw std::runtime_error("the shards hold " + std::to_string(seen.size()) + " of the run's " +
                               std::to_string(*plan_sequences) + " sequences (missing " + list +
                               "): merge every shard of the run");
    }
  }
  fs::create_directories(out);
  annotations::write_text_atomically((out / kMergeFile).string(), merge.dump() + "\n");
  remove_stale_temporaries(out);
  for (const char* sub : {"JPEGImages", "Annotations", "sequences"}) fs::create_directories(out / sub);
  int copied = 0;
  for (const auto& [id, dir] : seen) {
    for (const char* ext : {".json", ".jsonl"})
      annotations::copy_file_atomically((dir / "sequences" / (id + ext)).string(),
                                        (out / "sequences" / (id + ext)).string());
    for (const auto& r : annotations::read_records((dir / "sequences" / (id + ".jsonl")).string())) {
      const std::string name = fs::path(r.image).filename().string();
      // Checked, flushed and renamed into place: a full disk leaves no
      // truncated image at its final name.
      annotations::copy_file_atomically((dir / "JPEGImages" / name).string(), (out / "JPEGImages" / name).string());
      annotations::copy_file_atomically((dir / "Annotations" / (image_id(name) + ".xml")).string(),
                                        (out / "Annotations" / (image_id(name) + ".xml")).string());
      ++copied;
    }
  }
  finalize(out);
  fs::remove(out / kMergeFile);
  return {static_cast<int>(seen.size()), copied};
}

}  // namespace ldy::dataset
