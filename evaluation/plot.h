// Line charts drawn with OpenCV, for people to read: axes with ticks and
// numbers, axis labels, a title and a legend.
#pragma once

#include <string>
#include <vector>

namespace ldy::evaluation {

struct Series {
  std::string name;
  std::vector<double> x, y;  // NaN y values leave a gap
  bool lines = true;          // false: points only (a scatter)
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // axis ranges
  bool markers = true;
  bool equal_scale = false;  // widen one axis's range so that a unit is as long on both
};

// Writes a PNG atomically; throws std::runtime_error naming the file.
void write_plot(const LinePlot& plot, const std::string& path);

// The empirical CDF of `values` as a series: x sorted, y = i / n.
Series cdf_series(const std::string& name, std::vector<double> values);

}  // namespace ldy::evaluation
