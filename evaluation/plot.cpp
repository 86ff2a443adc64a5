#include "evaluation/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotations/atomic_file.h"

namespace ldy::evaluation {

namespace {

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

std::string tick_text(double v) {
  char buffer[32];
  if (std::abs(v) >= 100 || v == std::round(v))
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  else
    std::snprintf(buffer, sizeof buffer, "%.2g", v);
  return buffer;
}

double nice_step(double range) {
  const double raw = range / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * power) return m * power;
  return 10 * power;
}

}  // namespace

Series cdf_series(const std::string& name, std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  std::sort(values.begin(), values.end());
  Series s{name, {}, {}};
  for (size_t i = 0; i < values.size(); ++i) {
    s.x.push_back(values[i]);
    s.y.push_back(static_cast<double>(i + 1) / values.size());
  }
  return s;
}

void write_plot(const LinePlot& plot, const std::string& path) {
  const int width = 900, height = 560, left = 80, right = 210, top = 50, bottom = 70;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = width - left - right, ph = height - top - bottom;
  double x_min = plot.x_min, x_max = plot.x_max, y_min = plot.y_min, y_max = plot.y_max;
  if (plot.equal_scale && x_max > x_min && y_max > y_min) {
    const double per_px = std::max((x_max - x_min) / pw, (y_max - y_min) / ph);
    const double xc = 0.5 * (x_min + x_max), yc = 0.5 * (y_min + y_max);
    x_min = xc - 0.5 * per_px * pw, x_max = xc + 0.5 * per_px * pw;
    y_min = yc - 0.5 * per_px * ph, y_max = yc + 0.5 * per_px * ph;
  }
  const double x_range = x_max - x_min > 0 ? x_max - x_min : 1.0;
  const double y_range = y_max - y_min > 0 ? y_max - y_min : 1.0;
  auto to_px = [&](double x, double y) {
    return cv::Point2d(left + (x - x_min) / x_range * pw, top + ph - (y - y_min) / y_range * ph);
  };
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid, ticks and numbers.
  const double xs = nice_step(x_range), ys = nice_step(y_range);
  for (double x = std::ceil(x_min / xs) * xs; x <= x_max + 1e-9; x += xs) {
    const cv::Point2d p = to_px(x, y_min);
    cv::line(image, {static_cast<int>(p.x), top}, {static_cast<int>(p.x), top + ph}, grid, 1);
    cv::line(image, p, p + cv::Point2d(0, 5), ink, 1);
    cv::putText(image, tick_text(x), p + cv::Point2d(-10, 22), font, 0.45, ink, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-9; y += ys) {
    const cv::Point2d p = to_px(x_min, y);
    cv::line(image, {left, static_cast<int>(p.y)}, {left + pw, static_cast<int>(p.y)}, grid, 1);
    cv::line(image, p, p - cv::Point2d(5, 0), ink, 1);
    cv::putText(image, tick_text(y), p + cv::Point2d(-44, 5), font, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {left, top}, {left + pw, top + ph}, ink, 1);
  // Title and axis labels.
  cv::putText(image, plot.title, {left, 32}, font, 0.7, ink, 2, cv::LINE_AA);
  cv::putText(image, plot.x_label, {left + pw / 2 - 60, height - 20}, font, 0.55, ink, 1, cv::LINE_AA);
  cv::Mat label(26, ph, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, plot.y_label, {std::max(0, ph / 2 - 80), 20}, font, 0.55, ink, 1, cv::LINE_AA);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(image(cv::Rect(4, top, 26, ph)));
  // Series, clipped to the plot area.
  cv::Mat area = image(cv::Rect(left, top, pw, ph));
  for (size_t s = 0; s < plot.series.size(); ++s) {
    const Series& series = plot.series[s];
    const cv::Scalar colour = kPalette[s % (sizeof kPalette / sizeof kPalette[0])];
    for (size_t i = 0; i < series.x.size(); ++i) {
      if (!std::isfinite(series.y[i]) || !std::isfinite(series.x[i])) continue;
      const cv::Point2d p = to_px(series.x[i], series.y[i]) - cv::Point2d(left, top);
      if (series.lines && i > 0 && std::isfinite(series.y[i - 1]) && std::isfinite(series.x[i - 1]))
        cv::line(area, to_px(series.x[i - 1], series.y[i - 1]) - cv::Point2d(left, top), p, colour, 2, cv::LINE_AA);
      if (plot.markers) cv::circle(area, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    // Legend.
    const int ly = top + 14 + static_cast<int>(s) * 22;
    cv::line(image, {left + pw + 15, ly - 4}, {left + pw + 40, ly - 4}, colour, 3, cv::LINE_AA);
    cv::putText(image, series.name, {left + pw + 48, ly}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error(path + ": cannot encode the plot");
  annotations::write_text_atomically(path, std::string(png.begin(), png.end()));
}

}  // namespace ldy::evaluation
