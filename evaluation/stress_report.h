// ldy stress's report (docs/evaluation.md): per sweep a table of recall and
// mean centre error by method and point, the altitude sweep's breaking
// points, the numbers as JSON and two line plots.
#pragma once

#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace ldy::evaluation {

struct StressSweep {
  std::string name, unit;
  // method -> swept value -> (recall at IoU 0.5, mean centre error px, NaN without outputs)
  std::map<std::string, std::map<double, std::pair<double, double>>> results;
  std::map<double, double> sun_elevation;  // the sun sweep: value -> the frames' sun elevation, degrees
};

// `v` with `digits` decimals ("12.5"), as the tables and folder names write it.
std::string format_fixed(double v, int digits);

// The report's opening paragraph.
std::string stress_report_header(int frames, const std::string& ground, unsigned seed);

// Appends the sweep's tables to `md` and its numbers to `report` (sweeps.<name>,
// and breaking_points for the altitude sweep), and writes <name>_recall.png
// and <name>_cle.png into out_dir.
void add_stress_sweep(const StressSweep& sweep, const std::string& out_dir, std::string& md, nlohmann::json& report);

}  // namespace ldy::evaluation
