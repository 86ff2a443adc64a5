// What ldy land writes: a JSON line per frame, a summary per run, and over
// several runs the distribution of touchdown errors (summary.json, a
// markdown table), the touchdown scatter on the sheet and the descent
// profiles (PNG).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "landing/landing_run.h"

namespace ldy::landing {

nlohmann::json frame_json(const LandingFrame& frame);
// Everything but wall_s (which goes to timing.json): the same seed gives the same bytes.
nlohmann::json summary_json(const LandingSummary& summary);

struct RunRecord {
  std::string name;       // run_000, ...
  uint64_t seed = 0;      // the run's scene seed
  double marker_yaw_deg = 0.0;
  LandingSummary summary;
  std::vector<std::pair<double, double>> altitude_profile;  // (time s, true height m), per taken frame
};

struct CampaignStats {
  int runs = 0, landed = 0, on_sheet = 0;   // on the 1 m sheet: |x|, |y| <= half its side in its own frame
  double error_median_m = 0, error_p95_m = 0, error_max_m = 0;
  double heading_median_deg = 0, heading_max_deg = 0;
  double time_median_s = 0, wall_median_s = 0, wall_max_s = 0;
  int lost_events = 0;
  double max_tilt_deg = 0;
};
CampaignStats campaign_stats(const std::vector<RunRecord>& runs, double sheet_side_m);

// The touchdown point in the sheet's own axes (metres from its centre).
Eigen::Vector2d offset_on_sheet(const RunRecord& run);

// summary.json, landing.md, touchdown.png and descent.png in `out_dir`
// (atomic writes; the same for the same seed), and timing.json (the
// wall-clock seconds of each run). `command` is quoted in the markdown.
void write_campaign_report(const std::vector<RunRecord>& runs, double sheet_side_m, const std::string& out_dir,
                           const std::string& title, const std::string& command);

}  // namespace ldy::landing
