// The tracker's latency cost model: the table's rows, interpolation between
// them, and a frame's sum.
#include "tracker/cost_model.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace ldy::tracker {
namespace {

TEST(CostModel, DetectorCostIsTheTableAtItsRowsAndLinearInPixelsBetween) {
  const TrackerCostTable table;
  EXPECT_DOUBLE_EQ(detector_cost_ms(table, 96), 13.9);
  EXPECT_DOUBLE_EQ(detector_cost_ms(table, 128), 25.1);
  EXPECT_DOUBLE_EQ(detector_cost_ms(table, 320), 149.0);
  // 112 px: (112^2 - 96^2) / (128^2 - 96^2) = 0.4643 of the way.
  EXPECT_NEAR(detector_cost_ms(table, 112), 13.9 + (25.1 - 13.9) * (112.0 * 112 - 96 * 96) / (128.0 * 128 - 96 * 96),
              1e-12);
  // Outside the table: proportional to the pixel count.
  EXPECT_NEAR(detector_cost_ms(table, 640), 4 * 149.0, 1e-9);
  EXPECT_NEAR(detector_cost_ms(table, 48), 13.9 / 4, 1e-9);
  EXPECT_THROW(detector_cost_ms(table, 0), std::invalid_argument);
}

TEST(CostModel, AFramesCostSumsItsStages) {
  const TrackerCostTable table;
  TrackerWork work;
  EXPECT_DOUBLE_EQ(frame_cost_ms(table, work), table.frame_ms);
  work.detector_inputs = {128};
  work.fit_boxes_px = {40.0, 400.0};  // 400 px: clamped to the last row
  EXPECT_NEAR(frame_cost_ms(table, work), table.frame_ms + 25.1 + 1.60 + 3.13, 1e-12);
  work.ring_searches = 1;
  work.profile_checks = 2;
  work.fit_boxes_px = {30.0};  // halfway between 20 and 40
  EXPECT_NEAR(frame_cost_ms(table, work),
              table.frame_ms + 25.1 + (0.55 + 1.60) / 2 + table.ring_search_ms + 2 * table.profile_check_ms, 1e-12);
  work.wedge_profiles = 3;
  EXPECT_NEAR(frame_cost_ms(table, work),
              table.frame_ms + 25.1 + (0.55 + 1.60) / 2 + table.ring_search_ms + 2 * table.profile_check_ms +
                  3 * table.wedge_profile_ms,
              1e-12);
}

}  // namespace
}  // namespace ldy::tracker
