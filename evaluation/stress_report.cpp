#include "evaluation/stress_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "evaluation/plot.h"

namespace ldy::evaluation {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string format_fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string stress_report_header(int frames, const std::string& ground, unsigned seed) {
  return "# ldy stress\n\nEach point: " + std::to_string(frames) + " frames of a slow descent (1.5 m/s) at 30 fps over " +
         ground + ", seed " + std::to_string(seed) +
         "; every method on the same frames. Recall: output box with IoU >= 0.5; CLE: mean centre "
         "error (px) on frames with an output.\n";
}

void add_stress_sweep(const StressSweep& s, const std::string& out_dir, std::string& md, json& report) {
  // Tables, JSON, plots.
  std::vector<double> values;
  for (const auto& [_, by_value] : s.results)
    for (const auto& [v, __] : by_value)
      if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  std::sort(values.begin(), values.end());
  auto column = [&](double v) {
    if (s.name == "sun") return (s.sun_elevation.count(v) ? format_fixed(s.sun_elevation.at(v), 1) : "?") + "°";
    if (s.name == "shutter") return "1/" + format_fixed(1.0 / v, 0);
    if (s.name == "fog" && v == 0) return std::string("clear");
    return format_fixed(v, 0);
  };
  md += "\n## " + s.name + " (" + s.unit + ")\n\n| method |";
  for (double v : values) md += " " + column(v) + " |";
  md += "\n|---|";
  for (size_t i = 0; i < values.size(); ++i) md += "---|";
  md += "\n";
  evaluation::LinePlot recall_plot{"Recall (IoU >= 0.5) along the " + s.name + " sweep", s.name + " (" + s.unit + ")",
                                   "recall", {}, values.front(), values.back(), 0, 1};
  evaluation::LinePlot cle_plot{"Mean centre error along the " + s.name + " sweep", s.name + " (" + s.unit + ")",
                                "mean CLE (px)", {}, values.front(), values.back(), 0, 1};
  if (s.name == "sun") {
    recall_plot.x_label = cle_plot.x_label = "point (sun elevation in the table)";
  }
  json sweep_json = json::object();
  for (const auto& [method, by_value] : s.results) {
    md += "| " + method + " |";
    evaluation::Series r{method, {}, {}}, c{method, {}, {}};
    for (double v : values) {
      const auto it = by_value.find(v);
      if (it == by_value.end()) {
        md += " |";
        continue;
      }
      const auto [recall, cle] = it->second;
      md += " " + format_fixed(recall, 2) + " / " + (std::isfinite(cle) ? format_fixed(cle, 1) : std::string("–")) + " |";
      r.x.push_back(v), r.y.push_back(recall);
      c.x.push_back(v), c.y.push_back(cle);
      if (std::isfinite(cle)) cle_plot.y_max = std::max(cle_plot.y_max, std::min(1.1 * cle, 200.0));
      sweep_json[method].push_back({{"value", v}, {"recall", recall}, {"cle_px", std::isfinite(cle) ? json(cle) : json(nullptr)}});
    }
    md += "\n";
    recall_plot.series.push_back(r);
    cle_plot.series.push_back(c);
  }
  md += "\nCells: recall / mean CLE (px).\n";
  if (s.name == "altitude") {
    md += "\nBreaking points: the lowest altitude where recall falls below 0.9 and below 0.5 (– : never, up to " +
          format_fixed(values.back(), 0) + " m).\n\n| method | recall < 0.9 | recall < 0.5 | highest altitude found (recall ≥ 0.5) | its CLE (px) |\n|---|---|---|---|---|\n";
    for (const auto& [method, by_value] : s.results) {
      std::string below90 = "–", below50 = "–", highest = "–", highest_cle = "–";
      for (const auto& [v, rc] : by_value) {
        if (rc.first < 0.9 && below90 == "–") below90 = format_fixed(v, 0) + " m";
        if (rc.first < 0.5 && below50 == "–") below50 = format_fixed(v, 0) + " m";
        if (rc.first >= 0.5) highest = format_fixed(v, 0) + " m", highest_cle = std::isfinite(rc.second) ? format_fixed(rc.second, 2) : "–";
      }
      md += "| " + method + " | " + below90 + " | " + below50 + " | " + highest + " | " + highest_cle + " |\n";
      report["breaking_points"][method] = {{"recall_below_0.9", below90}, {"recall_below_0.5", below50},
                                           {"highest_found", highest}};
    }
  }
  md += "\n![recall](" + s.name + "_recall.png)\n![CLE](" + s.name + "_cle.png)\n";
  evaluation::write_plot(recall_plot, (fs::path(out_dir) / (s.name + "_recall.png")).string());
  evaluation::write_plot(cle_plot, (fs::path(out_dir) / (s.name + "_cle.png")).string());
  report["sweeps"][s.name] = sweep_json;
}

}  // namespace ldy::evaluation
