#include "render/intrinsics.h"  // first: Eigen's AVX-512 packets use them
#include "render/marker_pattern.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace ldy::render {

double MarkerPattern::albedo(double x, double y) const {
  if (std::abs(x) > 0.5 || std::abs(y) > 0.5) return -1.0;
  if (tag_.cells > 0) {
    const int n = tag_.cells;
    const int column = std::clamp(static_cast<int>((x + 0.5) * n), 0, n - 1);
    const int row = std::clamp(static_cast<int>((0.5 - y) * n), 0, n - 1);
    return tag_.white[static_cast<size_t>(row) * n + column] ? inks_.white : inks_.black;
  }
  switch (annotations::marker_ink(x, y, with_wedge_)) {
    case annotations::MarkerInk::kWhite: return inks_.white;
    case annotations::MarkerInk::kBlack: return inks_.black;
    case annotations::MarkerInk::kDarkGrey: return inks_.dark_grey;
  }
  return inks_.black;
}

double MarkerPattern::filtered_albedo(double x, double y, double du_x, double du_y, double dv_x,
                                      double dv_y) const {
  // Sub-sample spacing must resolve the spoke width (Nyquist on 0.015 W).
  // Plain roots, not std::hypot (a slow libm call): footprints cannot overflow.
  const double extent = std::sqrt(std::max(du_x * du_x + du_y * du_y, dv_x * dv_x + dv_y * dv_y));
  const int n = std::clamp(int(std::ceil(extent / MarkerGeometry::kSpokeHalfWidth)), 1, 6);
  if (n == 1) {
    const double a = albedo(x, y);
    return a >= 0.0 ? a : albedo(std::clamp(x, -0.5, 0.5), std::clamp(y, -0.5, 0.5));
  }
  double sum = 0.0;
  int count = 0;
  for (int j = 0; j < n; ++j) {
    const double b = (j + 0.5) / n - 0.5;
    for (int i = 0; i < n; ++i) {
      const double a = (i + 0.5) / n - 0.5;
      const double v = albedo(x + a * du_x + b * dv_x, y + a * du_y + b * dv_y);
      if (v >= 0.0) {
        sum += v;
        ++count;
      }
    }
  }
  if (count == 0) return albedo(std::clamp(x, -0.5, 0.5), std::clamp(y, -0.5, 0.5));
  return sum / count;
}

void MarkerPattern::filtered_albedo_lanes(const float* x, const float* y, const float* du_x, const float* du_y,
                                          const float* dv_x, const float* dv_y, float* out) const {
  // Eigen's packet arithmetic, not the compiler's vectoriser, which gives up
  // on these selects.
  using Lanes = Eigen::Array<double, kMarkerLanes, 1>;
  using Mask = Eigen::Array<bool, kMarkerLanes, 1>;
  auto load = [](const float* v) { return Eigen::Map<const Eigen::Array<float, kMarkerLanes, 1>>(v).cast<double>(); };
  constexpr double kHalf = MarkerGeometry::kSpokeHalfWidth, kInvSqrt2 = 0.70710678118654752;
  constexpr double kC = MarkerGeometry::kCentreDiscRadius, kR = MarkerGeometry::kRingOuterRadius;
  constexpr double kO = MarkerGeometry::kOuterDiscRadius;
  const Lanes x0 = load(x), y0 = load(y), ux = load(du_x), uy = load(du_y), vx = load(dv_x), vy = load(dv_y);
  // Where filtered_albedo takes one point (n == 1), its value is albedo() at
  // the point clamped onto the sheet (clamping changes nothing on it):
  // albedo()'s comparisons, as selects.
  const Lanes extent = (ux * ux + uy * uy).max(vx * vx + vy * vy).sqrt();
  const Mask fine = (extent / kHalf).ceil() <= 1.0 && x0.isFinite() && y0.isFinite();
  const Lanes px = x0.max(-0.5).min(0.5), py = y0.max(-0.5).min(0.5);
  const Lanes r2 = px * px + py * py;
  const Mask wedge = with_wedge_ ? Mask(px >= 0.0 && py > px) : Mask::Constant(false);
  const Mask spoke = py.abs() < kHalf || px.abs() < kHalf || (px - py).abs() * kInvSqrt2 < kHalf ||
                     (px + py).abs() * kInvSqrt2 < kHalf;
  const Mask white = ((r2 < kC * kC || r2 >= kR * kR) != wedge) != spoke;  // each inverts
  const Lanes inner = white.select(Lanes::Constant(inks_.white), Lanes::Constant(inks_.black));
  const Lanes outer = wedge.select(Lanes::Constant(inks_.white), Lanes::Constant(inks_.dark_grey));
  const Lanes value = (r2 >= kO * kO).select(outer, inner);
  for (int k = 0; k < kMarkerLanes; ++k)
    out[k] = float(fine[k] && tag_.cells == 0 ? value[k]
                                             : filtered_albedo(x[k], y[k], du_x[k], du_y[k], dv_x[k], dv_y[k]));
}

double MarkerPattern::mean_albedo() const {
  constexpr int kN = 2000;
  double sum = 0.0;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) sum += albedo((i + 0.5) / kN - 0.5, (j + 0.5) / kN - 0.5);
  return sum / (double(kN) * kN);
}

}  // namespace ldy::render
