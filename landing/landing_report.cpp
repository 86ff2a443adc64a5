#include "landing/landing_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "annotations/atomic_file.h"
#include "annotations/frame_record.h"
#include "evaluation/plot.h"

namespace ldy::landing {

using nlohmann::json;

namespace {

json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
template <class T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

// The q-quantile (0..1) by linear interpolation; 0 for no values.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double x = q * (v.size() - 1);
  const size_t i = size_t(x);
  return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (x - i) : v.back();
}

}  // namespace

json frame_json(const LandingFrame& f) {
  json j = {{"frame", f.frame},
            {"time_s", f.time_s},
            {"stage", to_string(f.stage)},
            {"true_position_m", vec(f.truth.position_m)},
            {"true_velocity_mps", vec(f.truth.velocity_mps)},
            {"true_yaw_deg", f.truth.yaw_deg},
            {"tilt_deg", f.truth.tilt_deg()},
            {"measured_height_m", f.measured_height_m},
            {"command", {{"velocity_mps", vec(f.command.velocity_mps)}, {"yaw_rate_dps", f.command.yaw_rate_dps}}},
            {"covered", f.covered},
            {"estimated_offset_m", f.estimated_offset_m ? vec(*f.estimated_offset_m) : json(nullptr)}};
  if (!f.taken) {
    j["tracker"] = {{"state", "skipped"}};
    return j;
  }
  const tracker::TrackResult& r = *f.track;
  j["tracker"] = {{"state", tracker::to_string(r.state)},
                  {"center_px", optional_json(r.center_px)},
                  {"direction_deg", optional_json(r.direction_deg)},
                  {"bbox_px", optional_json(r.bbox_px)},
                  {"confidence", r.confidence},
                  {"latency_ms", f.latency_ms}};
  if (f.truth_record) {
    const annotations::FrameRecord& t = *f.truth_record;
    j["truth"] = {{"center_px", optional_json(t.center_px)},
                  {"direction_deg", optional_json(t.direction_deg)},
                  {"marker_width_px", optional_json(t.marker_width_px)},
                  {"visible_fraction", t.visible_fraction}};
  }
  return j;
}

json summary_json(const LandingSummary& s) {
  return {{"outcome", to_string(s.outcome)},
          {"time_s", s.time_s},
          {"touchdown_offset_m", vec(s.touchdown_offset_m)},
          {"touchdown_error_m", s.touchdown_error_m},
          {"heading_error_deg", optional_json(s.heading_error_deg)},
          {"touchdown_speed_mps", s.touchdown_speed_mps},
          {"lost_events", s.lost_events},
          {"max_tilt_deg", s.max_tilt_deg},
          {"frames", s.frames},
          {"frames_taken", s.frames_taken},
          {"frames_skipped", s.frames_skipped},
          {"frames_detected", s.frames_detected},
          {"start_altitude_m", s.start_altitude_m},
          {"start_offset_m", vec(s.start_offset_m)},
          {"wind_mean_mps", s.wind_mean_mps}};
}

Eigen::Vector2d offset_on_sheet(const RunRecord& run) {
  const double a = -run.marker_yaw_deg * M_PI / 180.0;
  const Eigen::Vector2d& o = run.summary.touchdown_offset_m;
  return {std::cos(a) * o.x() - std::sin(a) * o.y(), std::sin(a) * o.x() + std::cos(a) * o.y()};
}

CampaignStats campaign_stats(const std::vector<RunRecord>& runs, double sheet_side_m) {
  CampaignStats s;
  s.runs = int(runs.size());
  std::vector<double> errors, headings, times, walls;
  for (const RunRecord& r : runs) {
    walls.push_back(r.summary.wall_s);
    s.lost_events += r.summary.lost_events;
    s.max_tilt_deg = std::max(s.max_tilt_deg, r.summary.max_tilt_deg);
    if (r.summary.outcome != Outcome::kLanded) continue;
    ++s.landed;
    const Eigen::Vector2d o = offset_on_sheet(r);
    if (std::abs(o.x()) <= sheet_side_m / 2 && std::abs(o.y()) <= sheet_side_m / 2) ++s.on_sheet;
    errors.push_back(r.summary.touchdown_error_m);
    if (r.summary.heading_error_deg) headings.push_back(std::abs(*r.summary.heading_error_deg));
    times.push_back(r.summary.time_s);
  }
  s.error_median_m = quantile(errors, 0.5);
  s.error_p95_m = quantile(errors, 0.95);
  s.error_max_m = quantile(errors, 1.0);
  s.heading_median_deg = quantile(headings, 0.5);
  s.heading_max_deg = quantile(headings, 1.0);
  s.time_median_s = quantile(times, 0.5);
  s.wall_median_s = quantile(walls, 0.5);
  s.wall_max_s = quantile(walls, 1.0);
  return s;
}

void write_campaign_report(const std::vector<RunRecord>& runs, double sheet_side_m, const std::string& out_dir,
                           const std::string& title, const std::string& command) {
  namespace fs = std::filesystem;
  const CampaignStats st = campaign_stats(runs, sheet_side_m);
  json all = json::array();
  for (const RunRecord& r : runs) {
    json j = summary_json(r.summary);
    j["run"] = r.name;
    j["seed"] = r.seed;
    j["touchdown_on_sheet_m"] = vec(offset_on_sheet(r));
    all.push_back(j);
  }
  const json stats = {{"runs", st.runs},
                      {"landed", st.landed},
                      {"on_sheet", st.on_sheet},
                      {"touchdown_error_median_m", st.error_median_m},
                      {"touchdown_error_p95_m", st.error_p95_m},
                      {"touchdown_error_max_m", st.error_max_m},
                      {"heading_error_median_deg", st.heading_median_deg},
                      {"heading_error_max_deg", st.heading_max_deg},
                      {"time_to_land_median_s", st.time_median_s},
                      {"lost_events", st.lost_events},
                      {"max_tilt_deg", st.max_tilt_deg}};
  annotations::write_text_atomically((fs::path(out_dir) / "summary.json").string(),
                                     json{{"title", title}, {"stats", stats}, {"runs", all}}.dump(2) + "\n");
  // Wall-clock times apart: everything else is the same for the same seed.
  json walls = json::array();
  for (const RunRecord& r : runs) walls.push_back({{"run", r.name}, {"wall_s", r.summary.wall_s}});
  annotations::write_text_atomically(
      (fs::path(out_dir) / "timing.json").string(),
      json{{"wall_median_s", st.wall_median_s}, {"wall_max_s", st.wall_max_s}, {"runs", walls}}.dump(2) + "\n");

  std::string md = "# " + title + "\n\n```\n" + command + "\n```\n\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "| runs | landed | on the sheet | touchdown error median / p95 / max (cm) | heading error median / max "
                "(deg) | time to land median (s) | lost-track events | highest tilt (deg) |\n"
                "|---|---|---|---|---|---|---|---|\n"
                "| %d | %d | %d | %.1f / %.1f / %.1f | %.2f / %.2f | %.1f | %d | %.1f |\n\n",
                st.runs, st.landed, st.on_sheet, 100 * st.error_median_m, 100 * st.error_p95_m, 100 * st.error_max_m,
                st.heading_median_deg, st.heading_max_deg, st.time_median_s, st.lost_events, st.max_tilt_deg);
  md += line;
  md += "| run | seed | outcome | start offset (m) | wind (m/s) | touchdown on the sheet x, y (cm) | error (cm) | heading "
        "(deg) | time (s) | lost | skipped frames |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunRecord& r : runs) {
    const LandingSummary& s = r.summary;
    const Eigen::Vector2d o = offset_on_sheet(r);
    char heading[32] = "-";
    if (s.heading_error_deg) std::snprintf(heading, sizeof heading, "%.2f", *s.heading_error_deg);
    std::snprintf(line, sizeof line, "| %s | %llu | %s | %.2f | %.1f | %.1f, %.1f | %.1f | %s | %.1f | %d | %d / %d |\n",
                  r.name.c_str(), static_cast<unsigned long long>(r.seed), to_string(s.outcome), s.start_offset_m.norm(),
                  s.wind_mean_mps, 100 * o.x(), 100 * o.y(), 100 * s.touchdown_error_m,
                  heading,
                  s.time_s, s.lost_events, s.frames_skipped, s.frames);
    md += line;
  }
  annotations::write_text_atomically((fs::path(out_dir) / "landing.md").string(), md);

  // Touchdown scatter in the sheet's axes, with the sheet's outline.
  evaluation::LinePlot scatter;
  scatter.title = "Touchdown points on the sheet";
  scatter.x_label = "sheet x (m)";
  scatter.y_label = "sheet y (m)";
  const double h = sheet_side_m / 2;
  scatter.x_min = -1.2 * h, scatter.x_max = 1.2 * h, scatter.y_min = -1.2 * h, scatter.y_max = 1.2 * h;
  scatter.equal_scale = true;
  scatter.series.push_back({"sheet", {-h, h, h, -h, -h}, {-h, -h, h, h, -h}});
  scatter.series.back().lines = true;
  evaluation::Series points{"touchdown", {}, {}};
  points.lines = false;
  for (const RunRecord& r : runs)
    if (r.summary.outcome == Outcome::kLanded) {
      const Eigen::Vector2d o = offset_on_sheet(r);
      points.x.push_back(o.x());
      points.y.push_back(o.y());
    }
  scatter.series.push_back(points);
  evaluation::write_plot(scatter, (fs::path(out_dir) / "touchdown.png").string());
  // The same, zoomed to the points (at least +-10 cm), in centimetres.
  double reach = 0.1;
  for (size_t i = 0; i < points.x.size(); ++i) reach = std::max({reach, std::abs(points.x[i]), std::abs(points.y[i])});
  evaluation::LinePlot zoom = scatter;
  zoom.title = "Touchdown points, near the sheet's centre";
  zoom.x_label = "sheet x (cm)";
  zoom.y_label = "sheet y (cm)";
  zoom.x_min = zoom.y_min = -120 * reach, zoom.x_max = zoom.y_max = 120 * reach;
  zoom.series.erase(zoom.series.begin());  // the outline is off this scale
  for (double& v : zoom.series[0].x) v *= 100;
  for (double& v : zoom.series[0].y) v *= 100;
  evaluation::write_plot(zoom, (fs::path(out_dir) / "touchdown-zoom.png").string());

  // Descent profiles: true height against time.
  evaluation::LinePlot profile;
  profile.title = "Descent profiles";
  profile.x_label = "time (s)";
  profile.y_label = "height (m)";
  profile.markers = false;
  profile.x_min = 0, profile.y_min = 0;
  profile.x_max = 1, profile.y_max = 1;
  for (const RunRecord& r : runs) {
    evaluation::Series s{r.name, {}, {}};
    for (const auto& [t, z] : r.altitude_profile) {
      s.x.push_back(t), s.y.push_back(z);
      profile.x_max = std::max(profile.x_max, t), profile.y_max = std::max(profile.y_max, z);
    }
    profile.series.push_back(std::move(s));
  }
  profile.y_max *= 1.05;
  evaluation::write_plot(profile, (fs::path(out_dir) / "descent.png").string());
}

}  // namespace ldy::landing
