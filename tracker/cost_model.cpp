#include "tracker/cost_model.h"

#include <algorithm>
#include <stdexcept>

namespace ldy::tracker {

double detector_cost_ms(const TrackerCostTable& table, int input_side) {
  const auto& rows = table.detector_ms;
  if (rows.empty() || input_side <= 0) throw std::invalid_argument("detector cost: empty table or input side <= 0");
  const double pixels = double(input_side) * input_side;
  auto pixels_of = [](int side) { return double(side) * side; };
  if (input_side <= rows.front().first) return rows.front().second * pixels / pixels_of(rows.front().first);
  for (size_t i = 1; i < rows.size(); ++i)
    if (input_side <= rows[i].first) {
      const double p0 = pixels_of(rows[i - 1].first), p1 = pixels_of(rows[i].first);
      return rows[i - 1].second + (rows[i].second - rows[i - 1].second) * (pixels - p0) / (p1 - p0);
    }
  return rows.back().second * pixels / pixels_of(rows.back().first);
}

namespace {

double fit_cost_ms(const TrackerCostTable& table, double box_px) {
  const auto& rows = table.fit_ms;
  if (rows.empty()) return 0.0;
  if (box_px <= rows.front().first) return rows.front().second;
  for (size_t i = 1; i < rows.size(); ++i)
    if (box_px <= rows[i].first)
      return rows[i - 1].second +
             (rows[i].second - rows[i - 1].second) * (box_px - rows[i - 1].first) / (rows[i].first - rows[i - 1].first);
  return rows.back().second;
}

}  // namespace

double frame_cost_ms(const TrackerCostTable& table, const TrackerWork& work) {
  double ms = table.frame_ms + table.ring_search_ms * work.ring_searches + table.profile_check_ms * work.profile_checks +
              table.wedge_profile_ms * work.wedge_profiles;
  for (int side : work.detector_inputs) ms += detector_cost_ms(table, side);
  for (double box : work.fit_boxes_px) ms += fit_cost_ms(table, box);
  return ms;
}

}  // namespace ldy::tracker
