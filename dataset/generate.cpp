#include "dataset/generate.h"

#include <cstdio>
#include <filesystem>
#include <new>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "annotations/atomic_file.h"
#include "annotations/frame_record.h"
#include "annotations/seed_json.h"
#include "annotations/voc.h"
#include "dataset/layout.h"
#include "dataset/plan.h"
#include "dataset/sequence_renderer.h"
#include "render/image_io.h"
#include "render/ray_scene.h"
#include "render/renderer.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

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

// Renders one sequence into out and writes its sequences/<id>.json and
// .jsonl last (the records mark it finished for --resume).
void render_sequence(const SequencePlan& s, const RunIdentity& run, const fs::path& out, int threads,
                     const SequenceCallbacks& progress) {
  const render::SceneDescription& d = s.scene.description;
  const render::RayScene ray_scene(d);
  const render::FrameRenderer renderer(ray_scene);
  std::vector<annotations::FrameRecord> records;
  SequenceCallbacks callbacks = progress;
  callbacks.image_name = [&](int frame) { return image_name(s, frame); };
  callbacks.prepare_write = [&](RenderedFrame& f) -> PipelinedFrameWriter::Write {
    annotations::FrameRecord& r = f.record;
    const std::string name = r.image;
    r.image = "JPEGImages/" + name;
    r.sequence = s.id;
    r.conditions = conditions_of(d, renderer.exposure(f.frame), r, s.seed);
    annotations::FrameRecord for_voc = r;
    for_voc.image = name;
    const annotations::VocAnnotation voc = annotations::voc_from_record(for_voc, run.dataset_name());
    records.push_back(r);
    const std::string image_path = (out / "JPEGImages" / name).string();
    const std::string xml_path = (out / "Annotations" / (image_id(name) + ".xml")).string();
    const int w = f.width, h = f.height, q = d.output.jpeg_quality;
    return [=](const std::vector<uint8_t>& rgb8) {
      render::write_image_rgb8(image_path, w, h, rgb8, q);
      annotations::write_voc(xml_path, voc);
    };
  };
  render_frames(ray_scene, renderer, s.frames, threads, callbacks);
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

}  // namespace

void GenerateOptions::check() const {
  if (sequences && *sequences < 1) throw RefusedRequest("--sequences must be at least 1");
  if (frames && *frames < 1) throw RefusedRequest("--frames must be at least 1");
  if (threads < 0) throw RefusedRequest("--threads must be 0 (all cores) or more");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw RefusedRequest("--shard must be I/N with 0 <= I < N");
  if (out_dir.empty()) throw RefusedRequest("--out is empty");
}

namespace {

std::vector<SequencePlan> plan_or_refuse(const std::string& source, const GenerateOptions& o, uint64_t base_seed) {
  try {
    return make_plan(source, o.sequences, o.frames, base_seed);
  } catch (const std::exception& e) {
    throw RefusedRequest(e.what());
  }
}

// The frame size that needs the most memory, for an out-of-memory message.
std::pair<int, int> largest_frame(const std::vector<SequencePlan>& plan) {
  int width = 0, height = 0;
  for (const SequencePlan& s : plan)
    if (s.scene.description.camera.width * s.scene.description.camera.height > width * height)
      width = s.scene.description.camera.width, height = s.scene.description.camera.height;
  return {width, height};
}

}  // namespace

GenerateOutcome generate(const GenerateOptions& o) {
  o.check();
  const uint64_t base_seed = o.seed.value_or(1);
  std::string source = o.scene_path;
  std::vector<SequencePlan> plan = plan_or_refuse(source, o, base_seed);
  const fs::path out(o.out_dir);
  auto run_of = [&] {
    return json{{"source", source},
                {"plan", plan_fingerprint(plan)},
                {"base_seed", annotations::seed_to_json(base_seed)},
                {"sequences", plan.size()},
                {"frames", o.frames ? json(*o.frames) : json(nullptr)},
                {"shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)}};
  };
  json run = run_of();
  if (has_entries(out)) {
    if (!o.resume) throw RefusedRequest(out.string() + " is not empty (add --resume to continue an interrupted run)");
    const std::optional<json> run_file = read_marker_file(out / kRunFile);
    const json previous = run_file.value_or(json());
    // The same scene file under another name (an absolute path, another
    // working folder) continues under the name the run started with, so
    // that every sequence records the same one.
    if (previous.is_object() && previous.contains("source") && previous["source"].is_string() &&
        previous["source"] != source) {
      std::error_code ec;
      if (fs::equivalent(previous["source"].get<std::string>(), source, ec)) {
        source = previous["source"].get<std::string>();
        plan = plan_or_refuse(source, o, base_seed);
        run = run_of();
      }
    }
    // Sequences already on disk must be what the scene describes now.
    std::map<std::string, SequenceOnDisk> done;
    try {
      done = read_sequences(out);
    } catch (const std::exception& e) {
      throw RefusedRequest(e.what());
    }
    for (const SequencePlan& s : plan) {
      const auto it = done.find(s.id);
      if (it == done.end()) continue;
      const json& p = it->second.params;
      if (!p.contains("resolved_scene") || p["resolved_scene"] != s.scene.resolved_yaml || !p.contains("frames") ||
          p["frames"] != json(s.frames))
        throw RefusedRequest((out / "sequences" / (s.id + ".json")).string() + ": sequence " + s.id +
                             " was rendered from another scene than " + source +
                             " now gives (edited since?); generate into a new folder");
    }
    if (!run_file && fs::exists(out / "manifest.json")) return GenerateOutcome::kAlreadyComplete;
    if (previous != run) {
      const bool same_options = previous.is_object() && previous.contains("plan") && [&] {
        json a = previous, b = run;
        a.erase("plan"), b.erase("plan");
        return a == b;
      }();
      if (same_options)
        throw RefusedRequest(out.string() + " was started from other scene content (plan " + previous["plan"].dump() +
                             ", now " + run["plan"].dump() + ": " + source +
                             " was edited since?); generate into a new folder");
      throw RefusedRequest(out.string() + " was started with other options (" +
                           (previous.is_null() ? std::string("unknown") : previous.dump()) +
                           "); resume with the same ones");
    }
  }

  const int threads = o.threads > 0 ? o.threads : int(tbb::info::default_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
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
    int rendered = 0, written = 0;
    SequenceCallbacks progress;
    progress.on_rendered = [&](size_t) {
      ++rendered;
      if (o.on_progress) o.on_progress(rendered, total_frames);
    };
    progress.on_written = [&](int) {
      ++written;
      if (o.on_frame_written) o.on_frame_written(written);
    };
    const RunIdentity identity{source, base_seed, run["plan"].get<std::string>(), static_cast<int>(plan.size())};
    for (const SequencePlan* s : todo) render_sequence(*s, identity, out, threads, progress);
    finalize(out);
    fs::remove(out / kRunFile);
  } catch (const std::bad_alloc& e) {
    const auto [width, height] = largest_frame(plan);
    throw std::runtime_error(rendering_error_text(e, width, height));
  }
  return GenerateOutcome::kGenerated;
}

}  // namespace ldy::dataset
