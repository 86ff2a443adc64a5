#include "evaluation/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "annotations/atomic_file.h"
#include "evaluation/plot.h"

namespace ldy::evaluation {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, const char* format = "%.3f") {
  if (!std::isfinite(v)) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// Group order: all, far, close, then the conditions in the paper's order.
std::vector<std::string> ordered_groups(const std::vector<MethodMetrics>& methods) {
  std::set<std::string> present;
  for (const auto& m : methods)
    for (const auto& [g, _] : m.groups) present.insert(g);
  std::vector<std::string> order;
  for (const char* g : {"morning-far", "morning-close", "afternoon-far", "afternoon-close", "evening-far",
                        "evening-close", "far", "close", "all"})
    if (present.erase(g)) order.push_back(g);
  order.insert(order.end(), present.begin(), present.end());
  return order;
}

const GroupMetrics* group(const MethodMetrics& m, const std::string& g) {
  const auto it = m.groups.find(g);
  return it == m.groups.end() ? nullptr : &it->second;
}

// Mean of `values` in altitude bins of `bin_m`.
Series binned(const std::string& name, const std::vector<double>& altitude, const std::vector<double>& values,
              double bin_m, double max_altitude) {
  const int bins = static_cast<int>(std::ceil(max_altitude / bin_m));
  std::vector<double> sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  for (size_t i = 0; i < altitude.size(); ++i) {
    if (!std::isfinite(altitude[i]) || !std::isfinite(values[i])) continue;
    const int b = std::clamp(static_cast<int>(altitude[i] / bin_m), 0, bins - 1);
    sum[b] += values[i];
    ++count[b];
  }
  Series s{name, {}, {}};
  for (int b = 0; b < bins; ++b) {
    s.x.push_back((b + 0.5) * bin_m);
    s.y.push_back(count[b] ? sum[b] / count[b] : std::nan(""));
  }
  return s;
}

}  // namespace

std::string write_report(const std::string& out_dir, const std::string& data_dir,
                         const std::vector<MethodMetrics>& methods) {
  fs::create_directories(out_dir);
  const fs::path out(out_dir);
  const auto groups = ordered_groups(methods);
  const size_t at50 = 4;  // IoU 0.5

  nlohmann::json all = {{"data", data_dir}, {"iou_thresholds", iou_thresholds()}, {"methods", nlohmann::json::array()}};
  for (const auto& m : methods) {
    nlohmann::json j = {{"name", m.name}, {"missing_frames", m.missing_frames}, {"groups", nlohmann::json::object()}};
    for (const auto& [g, metrics] : m.groups) j["groups"][g] = metrics.to_json();
    all["methods"].push_back(j);
  }
  annotations::write_text_atomically((out / "metrics.json").string(), all.dump(2) + "\n");

  std::string md = "# ldy eval\n\nData: `" + data_dir + "`. Regenerate with the command that wrote this report.\n\n";
  md += "## Precision and recall at IoU 0.5 (the paper's Tables 7-8)\n\n| method |";
  for (const auto& g : groups) md += " " + g + " P | " + g + " R |";
  md += "\n|---|";
  for (size_t i = 0; i < groups.size(); ++i) md += "---|---|";
  md += "\n";
  for (const auto& m : methods) {
    md += "| " + m.name + " |";
    for (const auto& g : groups) {
      const GroupMetrics* gm = group(m, g);
      md += " " + (gm ? fmt(gm->precision(at50), "%.2f") : "–") + " | " + (gm ? fmt(gm->recall(at50), "%.2f") : "–") + " |";
    }
    md += "\n";
  }
  md += "\n## Centre location error, px (Figures 16-18)\n\n| method | group | frames | mean | std | median |\n|---|---|---|---|---|---|\n";
  for (const auto& m : methods)
    for (const char* g : {"far", "close", "all"})
      if (const GroupMetrics* gm = group(m, g))
        md += "| " + m.name + " | " + g + " | " + std::to_string(gm->center_errors_px.size()) + " | " +
              fmt(mean_of(gm->center_errors_px), "%.2f") + " | " + fmt(stddev_of(gm->center_errors_px), "%.2f") +
              " | " + fmt(median_of(gm->center_errors_px), "%.2f") + " |\n";
  md += "\n## Predicted direction error, degrees (Figure 20)\n\n| method | frames with a direction | mean | median | direction unknown |\n|---|---|---|---|---|\n";
  for (const auto& m : methods)
    if (const GroupMetrics* gm = group(m, "all"))
      md += "| " + m.name + " | " + std::to_string(gm->direction_errors_deg.size()) + " | " +
            fmt(mean_of(gm->direction_errors_deg), "%.2f") + " | " + fmt(median_of(gm->direction_errors_deg), "%.2f") +
            " | " + fmt(100.0 * gm->direction_unknown_share(), "%.0f %%") + " |\n";
  md += "\n## Centre and direction by marker width (all frames)\n\n| method | width, px | frames | CLE mean | CLE median "
        "| direction known | PDE mean | PDE median | PDE > 20° |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : methods)
    if (const GroupMetrics* gm = group(m, "all"))
      for (const WidthBand& b : gm->bands) {
        if (b.center_errors_px.empty() && b.direction_asked == 0) continue;
        md += "| " + m.name + " | " + b.name() + " | " + std::to_string(b.center_errors_px.size()) + " | " +
              fmt(mean_of(b.center_errors_px), "%.2f") + " | " + fmt(median_of(b.center_errors_px), "%.2f") + " | " +
              fmt(100.0 * b.direction_known_share(), "%.0f %%") + " | " + fmt(mean_of(b.direction_errors_deg), "%.2f") +
              " | " + fmt(median_of(b.direction_errors_deg), "%.2f") + " | " +
              std::to_string(b.direction_errors_above(20.0)) + " |\n";
      }
  md += "\n## Speed on these frames, this machine (Table 9)\n\n| method | frames/s (read + track) |\n|---|---|\n";
  for (const auto& m : methods)
    if (const GroupMetrics* gm = group(m, "all"))
      md += "| " + m.name + " | " + (gm->frame_ms.empty() ? "–" : fmt(1000.0 / mean_of(gm->frame_ms), "%.1f")) + " |\n";
  md += "\n## Plots\n\n![precision](precision_iou.png)\n![recall](recall_iou.png)\n![CLE CDF](cle_cdf.png)\n"
        "![CLE by altitude](cle_altitude.png)\n![recall by altitude](recall_altitude.png)\n![PDE CDF](pde_cdf.png)\n";
  annotations::write_text_atomically((out / "report.md").string(), md);

  // Plots.
  LinePlot precision{"Precision against IoU threshold (all frames)", "IoU threshold", "precision", {}, 0.1, 0.9, 0, 1};
  LinePlot recall{"Recall against IoU threshold (all frames)", "IoU threshold", "recall", {}, 0.1, 0.9, 0, 1};
  LinePlot cle{"Centre location error, CDF (all frames)", "CLE (px)", "share of frames", {}, 0, 1, 0, 1, false};
  LinePlot pde{"Predicted direction error, CDF", "PDE (degrees)", "share of frames with a direction", {}, 0, 1, 0, 1, false};
  double max_altitude = 1.0, max_cle = 1.0, max_pde = 1.0;
  for (const auto& m : methods)
    if (const GroupMetrics* gm = group(m, "all")) {
      for (const auto& [alt, _] : gm->found_by_altitude) max_altitude = std::max(max_altitude, alt);
      if (!gm->center_errors_px.empty()) {
        std::vector<double> sorted = gm->center_errors_px;
        std::sort(sorted.begin(), sorted.end());
        max_cle = std::max(max_cle, sorted[static_cast<size_t>(0.95 * (sorted.size() - 1))]);
      }
      for (double e : gm->direction_errors_deg) max_pde = std::max(max_pde, e);
    }
  cle.x_max = max_cle;
  pde.x_max = std::min(180.0, max_pde);
  LinePlot cle_alt{"Mean centre location error by altitude", "altitude (m)", "mean CLE (px)", {}, 0, max_altitude, 0, 1};
  LinePlot recall_alt{"Recall (IoU > 0.5) by altitude", "altitude (m)", "recall", {}, 0, max_altitude, 0, 1};
  const double bin = max_altitude > 30 ? 5.0 : max_altitude > 10 ? 2.0 : 1.0;
  for (const auto& m : methods) {
    const GroupMetrics* gm = group(m, "all");
    if (!gm) continue;
    Series p{m.name, {}, {}}, r{m.name, {}, {}};
    for (size_t k = 0; k < iou_thresholds().size(); ++k) {
      p.x.push_back(iou_thresholds()[k]), p.y.push_back(gm->precision(k));
      r.x.push_back(iou_thresholds()[k]), r.y.push_back(gm->recall(k));
    }
    precision.series.push_back(p);
    recall.series.push_back(r);
    cle.series.push_back(cdf_series(m.name, gm->center_errors_px));
    pde.series.push_back(cdf_series(m.name, gm->direction_errors_deg));
    Series ca = binned(m.name, gm->center_error_altitudes_m, gm->center_errors_px, bin, max_altitude);
    for (double y : ca.y)
      if (std::isfinite(y)) cle_alt.y_max = std::max(cle_alt.y_max, 1.1 * y);
    cle_alt.series.push_back(ca);
    std::vector<double> alt, found;
    for (const auto& [a, f] : gm->found_by_altitude) alt.push_back(a), found.push_back(f ? 1.0 : 0.0);
    recall_alt.series.push_back(binned(m.name, alt, found, bin, max_altitude));
  }
  write_plot(precision, (out / "precision_iou.png").string());
  write_plot(recall, (out / "recall_iou.png").string());
  write_plot(cle, (out / "cle_cdf.png").string());
  write_plot(cle_alt, (out / "cle_altitude.png").string());
  write_plot(recall_alt, (out / "recall_altitude.png").string());
  write_plot(pde, (out / "pde_cdf.png").string());
  return md;
}

}  // namespace ldy::evaluation
