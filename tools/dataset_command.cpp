#include "tools/dataset_command.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "annotations/atomic_file.h"
#include "annotations/image_file.h"
#include "annotations/exporters.h"
#include "annotations/frame_record.h"
#include "annotations/seed_json.h"
#include "annotations/voc.h"
#include "dataset/convert.h"
#include "dataset/reader_rules.h"
#include "dataset/voc_dataset.h"
#include "render/ground_truth.h"
#include "render/image_io.h"
#include "render/random.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "scenes/recipe.h"
#include "scenes/scene_loader.h"
#include "tools/frame_writer.h"
#include "tools/limits.h"
#include "tools/render_command.h"

namespace ldy::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kRunFile = ".ldy-run.json";  // present while a run is unfinished
constexpr const char* kMergeFile = ".ldy-merge.json";  // present while a merge is unfinished

// ---------------------------------------------------------------- planning

struct SequencePlan {
  int index = 0;
  std::string id;          // "seq0007"
  std::string scene_path;  // the scene file this sequence is drawn from
  uint64_t seed = 0;
  int image_budget = 0;    // 0: every frame of the descent
  scenes::LoadedScene scene;
  std::vector<int> frames;
};

std::string sequence_id(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "seq%04d", index);
  return buf;
}

// `count` frames spread evenly over the descent's `total`, first and last included.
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

// Builds every sequence's plan, loading every scene, before anything is
// written: a bad scene or recipe stops the run with nothing on disk.
std::vector<SequencePlan> make_plan(const GenerateOptions& o, uint64_t base_seed) {
  std::vector<std::pair<std::string, int>> groups;  // scene, images per sequence
  const bool recipe = scenes::is_recipe_file(o.scene_path);
  if (recipe) {
    if (o.frames) throw std::runtime_error("--frames does not apply to a recipe (it sets images per scene)");
    int total = 0;
    for (const auto& e : scenes::load_recipe(o.scene_path)) {
      for (int j = 0; j < e.sequences; ++j)
        groups.emplace_back(e.scene_path, e.images / e.sequences + (j < e.images % e.sequences ? 1 : 0));
      total += e.sequences;
    }
    if (o.sequences && *o.sequences != total)
      throw std::runtime_error(o.scene_path + ": the recipe has " + std::to_string(total) +
                               " sequences; leave out --sequences or give " + std::to_string(total));
  } else {
    const int n = o.sequences.value_or(1);
    for (int i = 0; i < n; ++i) groups.emplace_back(o.scene_path, o.frames.value_or(0));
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

// What the plan renders, independent of how its scene files were named: a
// 64-bit FNV-1a over each sequence's id, seed, frames and resolved scene. A
// scene file edited between two runs into one folder changes it.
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

// ---------------------------------------------------------------- progress

// A bar on a terminal; a line every ten seconds in a log.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) == 1) {}
  void add(int n) {
    done_ += n;
    if (quiet_) return;
    const double elapsed = seconds();
    const double rate = done_ / std::max(elapsed, 1e-9);
    const double eta = (total_ - done_) / std::max(rate, 1e-9);
    if (tty_) {
      const int width = 30, filled = total_ > 0 ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f frames/s  ETA %d:%02d ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_,
                   total_, rate, int(eta) / 60, int(eta) % 60);
      if (done_ >= total_) std::fprintf(stderr, "\n");
    } else if (elapsed - last_line_ >= 10.0 || done_ >= total_) {
      last_line_ = elapsed;
      std::fprintf(stderr, "ldy generate: %d/%d frames, %.1f frames/s, ETA %d s\n", done_, total_, rate, int(eta));
    }
  }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  int total_, done_ = 0;
  bool quiet_, tty_;
  double last_line_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// ---------------------------------------------------------------- rendering

std::string time_of_day_label(double hours) {
  return hours < 12.0 ? "morning" : hours < 16.0 ? "afternoon" : "evening";
}

// The paper's "far" set flies 50 m to 10 m, "close" 10 m to 1 m.
std::string distance_label(double altitude_m) { return altitude_m > 10.0 ? "far" : "close"; }

json conditions_of(const render::SceneDescription& d, const render::FrameExposure& e,
                   const annotations::FrameRecord& r, uint64_t seed) {
  char clock[16];
  const double h = d.lighting.time.hours;
  std::snprintf(clock, sizeof clock, "%02d:%02d", int(h), int(std::lround((h - int(h)) * 60)) % 60);
  char date[16];
  std::snprintf(date, sizeof date, "%04d-%02d-%02d", d.lighting.time.year, d.lighting.time.month, d.lighting.time.day);
  return {{"scene", d.name},
          {"time_of_day", time_of_day_label(h)},
          {"distance", distance_label(r.altitude_m.value_or(0.0))},
          {"local_time", clock},
          {"date", date},
          {"latitude_deg", d.lighting.latitude_deg},
          {"longitude_deg", d.lighting.longitude_deg},
          {"sun_elevation_deg", r.sun_elevation_deg.value_or(0.0)},
          {"sun_azimuth_deg", r.sun_azimuth_deg.value_or(0.0)},
          {"turbidity", d.lighting.turbidity},
          {"cloud_cover", d.lighting.cloud_cover},
          {"wind_mps", d.wind.mean_mps},
          {"wind_direction_deg", d.wind.direction_deg},
          {"shutter_s", e.shutter_s},
          {"iso", e.iso},
          {"sensor_noise", d.sensor.noise},
          {"fog_visibility_m", d.atmosphere.fog_visibility_m > 0.0 ? json(d.atmosphere.fog_visibility_m) : json(nullptr)},
          {"seed", annotations::seed_to_json(seed)}};
}

std::string image_name(const SequencePlan& s, int frame) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05d%s", s.id.c_str(), frame,
                render::image_extension(s.scene.description.output.format));
  return buf;
}

std::string stem(const std::string& name) { return fs::path(name).stem().string(); }

// Test hook: LDY_TEST_KILL_AFTER_FRAMES=K sends this process SIGKILL after K
// frames are on disk, the way a crash or a pre-empted job ends.
void maybe_kill(int frames_written) {
  static const char* env = std::getenv("LDY_TEST_KILL_AFTER_FRAMES");
  if (env && frames_written >= std::atoi(env)) ::kill(::getpid(), SIGKILL);
}

// Identity of a run: every sequence file carries it, so that merge can check
// that its shards belong together.
struct RunIdentity {
  std::string source;  // the scene or recipe file as given
  uint64_t base_seed = 1;
  std::string plan;    // plan_fingerprint: the same in every shard of a run
  int sequences = 0;   // in the whole plan, so that a merge knows them all
  // VOC's <folder> names the dataset (VOC2007, VOC2012); ours is named after
  // its scene or recipe file, the same in every shard.
  std::string dataset_name() const { return fs::path(source).stem().string(); }
};

void render_sequence(const SequencePlan& s, const RunIdentity& run, const fs::path& out,
                     tbb::task_arena& arena, Progress& progress, int& frames_written) {
  const render::SceneDescription& d = s.scene.description;
  const render::RayScene ray_scene(d);
  const render::FrameRenderer renderer(ray_scene);
  std::vector<annotations::FrameRecord> records;
  PipelinedFrameWriter writer;
  render::LinearImage image;  // reused frame to frame
  for (int frame : s.frames) {
    const std::string name = image_name(s, frame);
    std::vector<uint8_t>& pixels = writer.buffer();
    arena.execute([&] {
      renderer.render(frame, image);
      render::to_srgb8(image, pixels);
    });
    annotations::FrameRecord r = render::compute_ground_truth(ray_scene, renderer, frame, name);
    r.image = "JPEGImages/" + name;
    r.sequence = s.id;
    r.conditions = conditions_of(d, renderer.exposure(frame), r, s.seed);
    annotations::FrameRecord for_voc = r;
    for_voc.image = name;
    const annotations::VocAnnotation voc = annotations::voc_from_record(for_voc, run.dataset_name());
    records.push_back(r);
    if (writer.wait()) maybe_kill(++frames_written);
    const std::string image_path = (out / "JPEGImages" / name).string();
    const std::string xml_path = (out / "Annotations" / (stem(name) + ".xml")).string();
    const int w = image.width, h = image.height, q = d.output.jpeg_quality;
    writer.start([=](const std::vector<uint8_t>& rgb8) {
      render::write_image_rgb8(image_path, w, h, rgb8, q);
      annotations::write_voc(xml_path, voc);
    });
    progress.add(1);
  }
  if (writer.wait()) maybe_kill(++frames_written);
  // The sequence's parameters, then its records: the records file marks the
  // sequence complete for --resume.
  json params = {{"id", s.id},
                 {"index", s.index},
                 {"scene", s.scene_path},
                 {"seed", annotations::seed_to_json(s.seed)},
                 {"frames", s.frames},
                 {"resolved_scene", s.scene.resolved_yaml},
                 {"source", run.source},
                 {"base_seed", annotations::seed_to_json(run.base_seed)},
                 {"plan", run.plan},
                 {"plan_sequences", run.sequences},
                 {"version", LDY_VERSION}};
  annotations::write_text_atomically((out / "sequences" / (s.id + ".json")).string(), params.dump(2) + "\n");
  annotations::write_records((out / "sequences" / (s.id + ".jsonl")).string(), records);
}

// ---------------------------------------------------------------- finalising

struct SequenceOnDisk {
  json params;
  std::vector<annotations::FrameRecord> records;
};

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

// Splits are made per scene, by sequence, never by frame: each scene's
// sequences are ordered by a Philox draw of (base seed, index) and dealt out
// 70/15/15 to train/val/test, and halved into the paper's two folds.
struct Assignment {
  std::string split;
  int fold = 1;  // 1: the first half (fold1_train, fold2_test); 2: the second
};

std::map<std::string, Assignment> assign_splits(const std::map<std::string, SequenceOnDisk>& seqs,
                                                uint64_t base_seed) {
  std::map<std::string, std::vector<std::pair<double, std::string>>> by_scene;
  for (const auto& [id, s] : seqs) {
    const int index = s.params.at("index").get<int>();
    const double u = render::philox_uniform4(base_seed, render::RandomStream::kDatasetSplit, uint32_t(index), 0, 0)[0];
    by_scene[s.params.at("scene").get<std::string>()].emplace_back(u, id);
  }
  std::map<std::string, Assignment> out;
  for (auto& [scene, members] : by_scene) {
    std::sort(members.begin(), members.end());
    const int n = int(members.size());
    int n_test = int(std::lround(0.15 * n)), n_val = int(std::lround(0.15 * n));
    if (n >= 3) n_test = std::max(n_test, 1), n_val = std::max(n_val, 1);
    if (n == 2) n_test = 1, n_val = 0;
    for (int i = 0; i < n; ++i) {
      Assignment a;
      a.split = i < n - n_test - n_val ? "train" : i < n - n_test ? "val" : "test";
      a.fold = i < (n + 1) / 2 ? 1 : 2;
      out[members[i].second] = a;
    }
  }
  return out;
}

// Writes groundtruth.jsonl, ImageSets/Main/*.txt and manifest.json from the
// sequences on disk: the same sequences always give the same bytes, however
// many shards rendered them.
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
    const Assignment& a = assignment.at(id);
    for (const auto& r : s.records) {
      all.push_back(r);
      const std::string image_id = stem(r.image);
      lists[a.split].push_back(image_id);
      lists[a.fold == 1 ? "fold1_train" : "fold1_test"].push_back(image_id);
      lists[a.fold == 1 ? "fold2_test" : "fold2_train"].push_back(image_id);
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
    presence[stem(r.image)] = voc.objects.empty() ? -1 : voc.objects[0].difficult ? 0 : 1;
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

}  // namespace

bool parse_shard(const std::string& text, int& index, int& count) {
  int i, n;
  char tail;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n) return false;
  index = i;
  count = n;
  return true;
}

int run_generate(const GenerateOptions& o) {
  const uint64_t base_seed = o.seed.value_or(1);
  std::vector<SequencePlan> plan;
  try {
    if (o.sequences && *o.sequences < 1) throw std::runtime_error("--sequences must be at least 1");
    if (o.frames && *o.frames < 1) throw std::runtime_error("--frames must be at least 1");
    if (o.threads < 0 || o.threads > kMaxThreads)
      throw std::runtime_error("--threads must be from 0 (all cores) to " + std::to_string(kMaxThreads));
    plan = make_plan(o, base_seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy generate: %s\n", e.what());
    return 2;
  }
  const fs::path out(o.out_dir);
  GenerateOptions given = o;
  auto run_of = [&] {
    return json{{"source", given.scene_path},
                {"plan", plan_fingerprint(plan)},
                {"base_seed", annotations::seed_to_json(base_seed)},
                {"sequences", plan.size()},
                {"frames", o.frames ? json(*o.frames) : json(nullptr)},
                {"shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)}};
  };
  json run = run_of();
  if (has_entries(out)) {
    if (!o.resume) {
      std::fprintf(stderr, "ldy generate: %s is not empty (add --resume to continue an interrupted run)\n",
                   out.c_str());
      return 2;
    }
    const std::optional<json> run_file = read_marker_file(out / kRunFile);
    const json previous = run_file.value_or(json());
    // The same scene file under another name (an absolute path, another
    // working folder) continues under the name the run started with, so
    // that every sequence records the same one.
    if (previous.is_object() && previous.contains("source") && previous["source"].is_string() &&
        previous["source"] != given.scene_path) {
      std::error_code ec;
      if (fs::equivalent(previous["source"].get<std::string>(), given.scene_path, ec)) {
        given.scene_path = previous["source"].get<std::string>();
        try {
          plan = make_plan(given, base_seed);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "ldy generate: %s\n", e.what());
          return 2;
        }
        run = run_of();
      }
    }
    // Sequences already on disk must be what the scene describes now.
    try {
      const auto done = read_sequences(out);
      for (const SequencePlan& s : plan) {
        const auto it = done.find(s.id);
        if (it == done.end()) continue;
        const json& p = it->second.params;
        if (!p.contains("resolved_scene") || p["resolved_scene"] != s.scene.resolved_yaml ||
            !p.contains("frames") || p["frames"] != json(s.frames))
          throw std::runtime_error((out / "sequences" / (s.id + ".json")).string() + ": sequence " + s.id +
                                   " was rendered from another scene than " + given.scene_path +
                                   " now gives (edited since?); generate into a new folder");
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ldy generate: %s\n", e.what());
      return 2;
    }
    if (!run_file && fs::exists(out / "manifest.json")) {
      std::fprintf(stderr, "ldy generate: %s is already complete\n", out.c_str());
      return 0;
    }
    if (previous != run) {
      const bool same_options = previous.is_object() && previous.contains("plan") && [&] {
        json a = previous, b = run;
        a.erase("plan"), b.erase("plan");
        return a == b;
      }();
      if (same_options)
        std::fprintf(stderr,
                     "ldy generate: %s was started from other scene content (plan %s, now %s: %s was edited "
                     "since?); generate into a new folder\n",
                     out.c_str(), previous["plan"].dump().c_str(), run["plan"].dump().c_str(),
                     given.scene_path.c_str());
      else
        std::fprintf(stderr, "ldy generate: %s was started with other options (%s); resume with the same ones\n",
                     out.c_str(), previous.is_null() ? "unknown" : previous.dump().c_str());
      return 2;
    }
  }

  const int threads = o.threads > 0 ? o.threads : int(tbb::info::default_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
  tbb::task_arena arena(threads);
  try {
    for (const char* sub : {"JPEGImages", "Annotations", "sequences", "ImageSets/Main"}) {
      std::error_code ec;
      fs::create_directories(out / sub, ec);
      if (ec) throw std::runtime_error((out / sub).string() + ": cannot create folder: " + ec.message());
    }
    annotations::write_text_atomically((out / kRunFile).string(), run.dump() + "\n");
    remove_stale_temporaries(out);
    const auto done = read_sequences(out);
    std::vector<const SequencePlan*> todo;
    int total_frames = 0;
    for (const SequencePlan& s : plan) {
      if (s.index % o.shard_count != o.shard_index || done.count(s.id)) continue;
      todo.push_back(&s);
      total_frames += int(s.frames.size());
    }
    Progress progress(total_frames, o.quiet);
    int frames_written = 0;
    const RunIdentity identity{given.scene_path, base_seed, run["plan"].get<std::string>(),
                               static_cast<int>(plan.size())};
    for (const SequencePlan* s : todo) render_sequence(*s, identity, out, arena, progress, frames_written);
    finalize(out);
    fs::remove(out / kRunFile);
  } catch (const std::exception& e) {
    int width = 0, height = 0;
    for (const SequencePlan& s : plan)
      if (s.scene.description.camera.width * s.scene.description.camera.height > width * height)
        width = s.scene.description.camera.width, height = s.scene.description.camera.height;
    std::fprintf(stderr, "ldy generate: %s\n", rendering_error_text(e, width, height).c_str());
    return 1;
  }
  return 0;
}

int run_merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool quiet) {
  const fs::path out(out_dir);
  try {
    if (shard_dirs.empty()) throw std::runtime_error("no shard folders given");
    // A merge that failed (a full disk) is run again with the same shards
    // into the same folder: what it copied is copied again.
    const json merge = {{"shards", shard_dirs}};
    if (has_entries(out)) {
      const std::optional<json> previous = read_marker_file(out / kMergeFile);
      if (!previous) throw std::runtime_error(out.string() + " is not empty");
      if (*previous != merge)
        throw std::runtime_error(out.string() + " holds an unfinished merge of other shards (" + previous->dump() +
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
        annotations::copy_file_atomically((dir / "Annotations" / (stem(name) + ".xml")).string(),
                                          (out / "Annotations" / (stem(name) + ".xml")).string());
        ++copied;
      }
    }
    finalize(out);
    fs::remove(out / kMergeFile);
    if (!quiet) std::fprintf(stderr, "ldy merge: %zu sequences, %d images into %s\n", seen.size(), copied, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy merge: %s\n", e.what());
    return 1;
  }
  return 0;
}

namespace {

// A dataset's manifest.json against its ground truth: present, valid JSON,
// and counting the images it has, in all and per sequence.
void check_manifest(const fs::path& path, size_t lines, const std::map<std::string, size_t>& lines_per_sequence,
                    const std::function<void(const std::string&)>& defect) {
  const std::string where = path.string() + ": ";
  std::ifstream in(path);
  if (!in) return defect(where + "missing (every ldy dataset with groundtruth.jsonl has one)");
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& e) {
    return defect(where + "not valid JSON: " + e.what());
  }
  if (!manifest.is_object() || !manifest.contains("images") || !manifest["images"].is_number_unsigned())
    defect(where + "field 'images' is missing or not a count");
  else if (manifest["images"].get<size_t>() != lines)
    defect(where + "field 'images' is " + manifest["images"].dump() + " but groundtruth.jsonl has " +
           std::to_string(lines) + " lines");
  if (!manifest.is_object() || !manifest.contains("sequences") || !manifest["sequences"].is_array())
    return defect(where + "field 'sequences' is missing or not a list");
  for (size_t k = 0; k < manifest["sequences"].size(); ++k) {
    const json& e = manifest["sequences"][k];
    const std::string field = "sequences[" + std::to_string(k) + "]";
    if (!e.is_object() || !e.contains("id") || !e["id"].is_string() || !e.contains("images") ||
        !e["images"].is_number_unsigned()) {
      defect(where + "field '" + field + "' lacks its id or image count");
      continue;
    }
    const std::string id = e["id"].get<std::string>();
    const auto it = lines_per_sequence.find(id);
    const size_t have = it == lines_per_sequence.end() ? 0 : it->second;
    if (e["images"].get<size_t>() != have)
      defect(where + "field '" + field + ".images' is " + e["images"].dump() + " but groundtruth.jsonl has " +
             std::to_string(have) + " lines of sequence " + id);
  }
}

}  // namespace

int run_validate(const std::string& dir_text) {
  const fs::path dir(dir_text);
  std::vector<std::string> defects;
  auto defect = [&](const std::string& what) { defects.push_back(what); };
  if (!fs::is_directory(dir / "JPEGImages")) defect((dir / "JPEGImages").string() + ": missing folder");
  if (!fs::is_directory(dir / "Annotations")) defect((dir / "Annotations").string() + ": missing folder");
  std::map<std::string, fs::path> images, annotations_by_id;
  if (defects.empty()) {
    for (const auto& e : fs::directory_iterator(dir / "JPEGImages"))
      if (e.is_regular_file()) images[e.path().stem().string()] = e.path();
    for (const auto& e : fs::directory_iterator(dir / "Annotations"))
      if (e.is_regular_file() && e.path().extension() == ".xml") annotations_by_id[e.path().stem().string()] = e.path();
  }
  for (const auto& [id, path] : images)
    if (!annotations_by_id.count(id)) defect(path.string() + ": image has no annotation");
  std::map<std::string, int> objects_per_class;
  std::map<std::string, annotations::VocAnnotation> vocs;
  for (const auto& [id, path] : annotations_by_id) {
    if (!images.count(id)) defect(path.string() + ": annotation has no image");
    annotations::VocAnnotation a;
    try {
      a = annotations::read_voc(path.string());
    } catch (const std::exception& e) {
      defect(e.what());
      continue;
    }
    vocs[id] = a;
    if (images.count(id)) {
      auto input = OIIO::ImageInput::open(images[id].string());
      if (!input) {
        defect(images[id].string() + ": unreadable image");
      } else if (const auto why = annotations::image_truncation(images[id].string())) {
        defect(images[id].string() + ": " + *why);
      } else if (input->spec().width != a.width || input->spec().height != a.height) {
        defect(path.string() + ": size " + std::to_string(a.width) + "x" + std::to_string(a.height) +
               " but the image is " + std::to_string(input->spec().width) + "x" + std::to_string(input->spec().height));
      }
    }
    for (const auto& o : a.objects) {
      ++objects_per_class[o.name];
      const auto& b = o.box;
      const std::string box = "[" + std::to_string(b.xmin) + ", " + std::to_string(b.ymin) + ", " +
                              std::to_string(b.xmax) + ", " + std::to_string(b.ymax) + "]";
      if (b.xmin > b.xmax || b.ymin > b.ymax)
        defect(path.string() + ": object '" + o.name + "' box " + box + " has " +
               (b.xmin > b.xmax ? "xmin > xmax" : "ymin > ymax"));
      else if (b.xmin < 1 || b.ymin < 1 || b.xmax > a.width || b.ymax > a.height)
        defect(path.string() + ": object '" + o.name + "' box " + box + " is not inside the " +
               std::to_string(a.width) + "x" + std::to_string(a.height) + " image");
    }
  }
  // Split lists name existing images.
  std::map<std::string, std::set<std::string>> list_members;
  if (fs::is_directory(dir / "ImageSets" / "Main")) {
    for (const auto& e : fs::directory_iterator(dir / "ImageSets" / "Main")) {
      if (e.path().extension() != ".txt") continue;
      for (const auto& [id, n] : dataset::read_id_list(e.path().string())) {
        list_members[e.path().stem().string()].insert(id);
        if (!images.count(id) || !annotations_by_id.count(id))
          defect(e.path().string() + ":" + std::to_string(n) + ": '" + id + "' has no image or annotation");
      }
    }
  } else {
    defect((dir / "ImageSets" / "Main").string() + ": missing folder");
  }
  // Our ground truth, where present: centres inside boxes, sequences not split.
  std::map<std::string, int> per_condition;
  if (fs::exists(dir / "groundtruth.jsonl")) {
    std::vector<annotations::FrameRecord> records;
    try {
      records = annotations::read_records((dir / "groundtruth.jsonl").string());
    } catch (const std::exception& e) {
      defect(e.what());
    }
    std::map<std::string, std::string> sequence_of;
    std::map<std::string, size_t> line_of;  // image id -> its line, 1-based
    std::map<std::string, size_t> lines_per_sequence;
    for (size_t i = 0; i < records.size(); ++i) {
      const auto& r = records[i];
      const std::string id = stem(r.image);
      const std::string where = (dir / "groundtruth.jsonl").string() + ":" + std::to_string(i + 1);
      if (!images.count(id)) defect(where + ": '" + r.image + "' is not in JPEGImages");
      if (line_of.count(id))
        defect(where + ": '" + r.image + "' is also on line " + std::to_string(line_of[id]));
      else
        line_of[id] = i + 1;
      ++lines_per_sequence[r.sequence.value_or("")];
      // The annotation holds what the ground truth gives: one marker, or none.
      if (vocs.count(id)) {
        const size_t expected = annotations::voc_from_record(r, "").objects.size();
        if (vocs[id].objects.size() != expected)
          defect(annotations_by_id[id].string() + ": " + std::to_string(vocs[id].objects.size()) +
                 " objects, but " + where + " gives " + std::to_string(expected));
      }
      if (r.sequence) sequence_of[id] = *r.sequence;
      if (r.conditions.is_object())
        ++per_condition[r.conditions.value("time_of_day", "?") + "-" + r.conditions.value("distance", "?")];
      if (r.center_px && r.bbox_px) {
        const auto& c = *r.center_px;
        const auto& b = *r.bbox_px;
        if (r.visible_fraction >= 1.0 && (c[0] < b[0] || c[0] > b[2] || c[1] < b[1] || c[1] > b[3]))
          defect(where + ": center_px (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) +
                 ") lies outside bbox_px");
      }
    }
    if (!records.empty())
      for (const auto& [id, path] : images)
        if (!line_of.count(id)) defect(path.string() + ": image has no line in groundtruth.jsonl");
    check_manifest(dir / "manifest.json", records.size(), lines_per_sequence, defect);
    for (const auto& [a, b] : {std::pair<const char*, const char*>{"train", "test"}, {"train", "val"},
                               {"val", "test"}, {"fold1_train", "fold1_test"}, {"fold2_train", "fold2_test"}}) {
      std::set<std::string> seqs_a;
      for (const auto& id : list_members[a])
        if (sequence_of.count(id)) seqs_a.insert(sequence_of[id]);
      std::set<std::string> leaked;
      for (const auto& id : list_members[b])
        if (sequence_of.count(id) && seqs_a.count(sequence_of[id])) leaked.insert(sequence_of[id]);
      for (const auto& s : leaked) defect(std::string("sequence ") + s + " is in both " + a + " and " + b);
    }
  }
  std::printf("%s: %zu images, %zu annotations\n", dir.c_str(), images.size(), annotations_by_id.size());
  for (const auto& [name, n] : objects_per_class) std::printf("  objects '%s': %d\n", name.c_str(), n);
  for (const auto& [name, n] : list_members) std::printf("  list %s: %zu images\n", name.c_str(), n.size());
  for (const auto& [name, n] : per_condition) std::printf("  condition %s: %d images\n", name.c_str(), n);
  for (const auto& d : defects) std::printf("DEFECT %s\n", d.c_str());
  std::printf("%zu defects\n", defects.size());
  return defects.empty() ? 0 : 1;
}

int run_convert(const std::string& dir, const std::string& format, const std::string& out_dir, bool keep_difficult) {
  try {
    dataset::ConvertOptions o;
    o.dataset_dir = dir;
    o.out_dir = out_dir;
    o.keep_difficult = keep_difficult;
    if (format == "yolo")
      o.format = dataset::ExportFormat::kYolo;
    else if (format == "coco")
      o.format = dataset::ExportFormat::kCoco;
    else
      throw std::runtime_error("--to must be yolo or coco");
    dataset::convert(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy convert: %s\n", e.what());
    return 1;
  }
  return 0;
}

int run_validate_for_reader(const std::string& dir, const std::string& reader) {
  dataset::Reader r;
  if (reader == "voc") r = dataset::Reader::kVoc;
  else if (reader == "coco") r = dataset::Reader::kCoco;
  else if (reader == "yolo") r = dataset::Reader::kYolo;
  else {
    std::fprintf(stderr, "ldy validate: --for must be voc, coco or yolo, not '%s'\n", reader.c_str());
    return 2;
  }
  const auto defects = dataset::check_for_reader(dir, r);
  for (const auto& d : defects) std::printf("DEFECT %s: %s\n", d.where.c_str(), d.what.c_str());
  std::printf("%zu defects for %s readers\n", defects.size(), reader.c_str());
  return defects.empty() ? 0 : 1;
}

}  // namespace ldy::tools
