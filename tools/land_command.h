// ldy land: the tracker lands the rendered drone, closed loop, in wind
// (landing/, docs/landing.md). Runs are members of the scene's family,
// each with its own seed; per run a trajectory (JSON lines), a summary and
// an optional overlay video; over the runs a report.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ldy::tools {

struct LandOptions {
  std::string scene_path;                // empty: the built-in default scene
  std::string out_dir;                   // must be empty or absent
  std::string model;                     // empty: the shipped model
  int runs = 1;
  std::optional<uint64_t> seed;          // base seed of the runs (default: the scene's)
  bool video = false;                    // overlay.mp4 per run
  // Overrides of the scene's start and wind.
  std::optional<double> start_altitude_m;
  std::optional<double> wind_mps;        // mean wind; gusts follow from it unless the scene sets them
  std::optional<double> start_offset_m;  // start uniformly in a disc of this radius around the marker
  std::optional<double> cover_at_m;      // a box covers the marker for cover_s once below this height
  double cover_s = 1.0;
  std::string latency = "model";         // model (deterministic) or clock
  double max_time_s = 120.0;
  int threads = 2;
  std::string command_line;              // quoted in the report
  bool quiet = false;

  // Throws std::invalid_argument naming the first bad option.
  void check() const;
};

// Returns the exit status: 0 when every run landed, 3 when any did not
// (the report is written either way), 1 or 2 on an error.
int run_land(const LandOptions& options);

}  // namespace ldy::tools
