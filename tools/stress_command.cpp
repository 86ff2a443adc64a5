#include "tools/stress_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "annotations/atomic_file.h"
#include "evaluation/metrics.h"
#include "evaluation/stress_report.h"
#include "tools/render_command.h"
#include "tools/track_command.h"

namespace ldy::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct Point {
  double value = 0;       // the swept quantity, in the sweep's unit
  std::string label;      // folder name
  std::string marker = "landing";
  // Scene fields that differ from the base.
  double altitude_m = 20;
  double fog_m = 0, wind_mps = 0, shutter_s = 0;
  std::string local_time = "14:00";
  int distractors = 0;
};

struct Sweep {
  std::string name, unit;
  std::vector<Point> points;
};


std::vector<Sweep> make_sweeps(const StressOptions& o) {
  std::vector<Sweep> sweeps;
  auto keep = [&](std::vector<double> values) {
    if (o.quick && values.size() > 2) values = {values.front(), values.back()};
    return values;
  };
  for (const std::string& name : o.sweeps) {
    Sweep s{name, "", {}};
    if (name == "altitude") {
      s.unit = "m";
      for (double a : keep({10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120}))
        for (const char* marker : {"landing", "apriltag", "aruco"}) {
          Point p;
          p.value = a, p.altitude_m = a, p.marker = marker, p.label = evaluation::format_fixed(a, 0) + "m-" + marker;
          s.points.push_back(p);
        }
    } else if (name == "fog") {
      s.unit = "m visibility (0: clear)";
      for (double v : keep({0, 2000, 1000, 500, 250, 125})) {
        Point p;
        p.value = v, p.fog_m = v, p.altitude_m = 30, p.label = evaluation::format_fixed(v, 0) + "m";
        s.points.push_back(p);
      }
    } else if (name == "wind") {
      s.unit = "m/s";
      for (double v : keep({0, 3, 6, 9})) {
        Point p;
        p.value = v, p.wind_mps = v, p.label = evaluation::format_fixed(v, 0) + "mps";
        s.points.push_back(p);
      }
    } else if (name == "sun") {
      s.unit = "local time (sun elevation in the report)";
      const std::vector<std::string> times = {"12:30", "15:30", "17:00", "18:00", "18:30"};
      for (double i : keep({0, 1, 2, 3, 4})) {
        Point p;
        p.local_time = times[static_cast<size_t>(i)], p.value = i, p.label = p.local_time.substr(0, 2) + p.local_time.substr(3);
        s.points.push_back(p);
      }
    } else if (name == "shutter") {
      s.unit = "s";
      for (double v : keep({1.0 / 1000, 1.0 / 250, 1.0 / 60, 1.0 / 30, 1.0 / 15})) {
        Point p;
        p.value = v, p.shutter_s = v, p.wind_mps = 4, p.label = "1_" + evaluation::format_fixed(1.0 / v, 0);
        s.points.push_back(p);
      }
    } else if (name == "distractors") {
      s.unit = "targets";
      for (double v : keep({0, 2, 4, 8})) {
        Point p;
        p.value = v, p.distractors = static_cast<int>(v), p.label = evaluation::format_fixed(v, 0);
        s.points.push_back(p);
      }
    } else {
      throw std::invalid_argument("unknown sweep '" + name + "' (altitude, fog, wind, sun, shutter, distractors)");
    }
    sweeps.push_back(s);
  }
  return sweeps;
}

// A short stretch of descent at the point's altitude (frames at 30 fps).
std::string scene_yaml(const Point& p, const std::string& sweep, unsigned seed, int frames, const std::string& ground) {
  const double speed = 1.5, drop = speed * (frames - 1) / 30.0;
  std::ostringstream y;
  y << "name: stress-" << sweep << "-" << p.label << "\nseed: " << seed << "\n";
  y << "trajectory: {start_altitude_m: " << p.altitude_m << ", end_altitude_m: " << p.altitude_m - drop + 1e-6
    << ", descent_speed_mps: " << speed << ", offset_start_m: [1.5, -1], offset_end_m: [1.4, -0.9], yaw_deg: 30"
    << (p.shutter_s > 0 ? ", velocity_mps: [2, 0]" : "") << "}\n";
  y << "marker: {type: " << p.marker << ", yaw_deg: 50}\n";
  y << "ground: {texture: " << ground << "}\n";
  y << "lighting: {local_time: \"" << p.local_time << "\", date: \"2017-09-20\"}\n";
  if (p.wind_mps > 0) y << "wind: {mean_mps: " << p.wind_mps << ", direction_deg: 70}\n";
  // The camera's auto exposure, as the Phantom 4 (and the training data);
  // the shutter sweep fixes the shutter and keeps the brightness by key.
  if (p.shutter_s > 0)
    y << "exposure: {mode: key, shutter_s: " << p.shutter_s << "}\n";
  else
    y << "exposure: {mode: auto}\n";
  if (p.fog_m > 0) y << "atmosphere: {fog_visibility_m: " << p.fog_m << "}\n";
  if (p.distractors > 0)
    y << "distractors: {decoys: " << p.distractors / 2 << ", discs: " << p.distractors - p.distractors / 2
      << ", area_radius_m: 6}\n";
  return y.str();
}

bool method_runs_on(const std::string& method, const std::string& marker) {
  const tracker::MethodInfo* info = tracker::find_method(method);
  if (info && info->family == tracker::MethodFamily::kFiducial) return marker == method;
  return marker == "landing";
}

}  // namespace

void StressOptions::check() const {
  if (out_dir.empty()) throw std::invalid_argument("--out is required");
  if (frames < 2) throw std::invalid_argument("--frames must be at least 2");
  for (const std::string& method : methods)
    if (!tracker::find_method(method))
      throw std::invalid_argument("--methods: '" + method + "' is not one of " + tracker::method_names());
}

int run_stress(const StressOptions& options) {
  std::vector<Sweep> sweeps;
  try {
    options.check();
    sweeps = make_sweeps(options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ldy stress: error: %s\n", e.what());
    return 2;
  }
  try {
    const fs::path out(options.out_dir);
    fs::create_directories(out);
    json report = {{"seed", options.seed},
                   {"ground", options.ground},
                   {"frames_per_point", options.frames},
                   {"sweeps", json::object()}};
    std::string md = evaluation::stress_report_header(options.frames, options.ground, options.seed);
    for (const Sweep& sweep : sweeps) {
      evaluation::StressSweep sweep_results{sweep.name, sweep.unit, {}, {}};
      auto& results = sweep_results.results;
      auto& sun_elevation = sweep_results.sun_elevation;
      for (const Point& p : sweep.points) {
        const fs::path dir = out / "sweeps" / sweep.name / p.label;
        fs::create_directories(dir);
        const std::string scene_path = (dir / "scene.yaml").string();
        annotations::write_text_atomically(scene_path, scene_yaml(p, sweep.name, options.seed, options.frames, options.ground));
        RenderOptions render;
        render.scene_path = scene_path;
        render.out_dir = (dir / "frames").string();
        render.overwrite = true;
        render.quiet = true;
        if (run_render(render) != 0) throw std::runtime_error(scene_path + ": rendering failed");
        const auto truth = annotations::read_records((dir / "frames" / "groundtruth.jsonl").string());
        if (!truth.empty() && truth.front().sun_elevation_deg) sun_elevation[p.value] = *truth.front().sun_elevation_deg;
        for (const std::string& method : options.methods) {
          if (!method_runs_on(method, p.marker)) continue;
          for (const bool realtime : {false, true}) {
            if (realtime && !options.realtime) continue;
            const std::string name = method + (realtime ? "-rt" : "");
            TrackOptions track;
            track.model = options.model;
            track.input = render.out_dir;
            track.out = (dir / (name + ".jsonl")).string();
            track.method = method;
            track.realtime = realtime;
            track.quiet = true;
            if (run_track(track) != 0)
              throw std::runtime_error("ldy track --method " + method + " failed on " + render.out_dir);
            const auto m = evaluation::evaluate(name, truth, evaluation::read_predictions(track.out), false, track.out);
            const auto& all = m.groups.at("all");
            results[name][p.value] = {all.recall_at(0.5), evaluation::mean_of(all.center_errors_px)};
          }
        }
        if (!options.quiet) std::printf("ldy stress: %s %s done\n", sweep.name.c_str(), p.label.c_str());
      }
      evaluation::add_stress_sweep(sweep_results, options.out_dir, md, report);
    }
    annotations::write_text_atomically((out / "stress.json").string(), report.dump(2) + "\n");
    annotations::write_text_atomically((out / "stress.md").string(), md);
    if (!options.quiet) std::printf("%s\nldy stress: wrote %s\n", md.c_str(), options.out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy stress: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ldy::tools
