// The Kalman filter: it follows constant motion, predicts through gaps and
// its gate separates the marker from a target elsewhere.
#include "tracker/kalman.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ldy::tracker {
namespace {

TEST(Kalman, LearnsAConstantVelocityAndPredictsThroughAGap) {
  MarkerKalman filter;
  const double dt = 1.0 / 30;
  const Eigen::Vector2d start(100, 200), velocity(60, -30);  // px/s
  for (int i = 0; i < 30; ++i) {
    filter.predict(dt);
    filter.update(start + velocity * (i * dt), 40.0, 1.0);
  }
  EXPECT_NEAR(filter.velocity().x(), 60.0, 3.0);
  EXPECT_NEAR(filter.velocity().y(), -30.0, 3.0);
  // Ten frames without a measurement (an occlusion).
  for (int i = 30; i < 40; ++i) filter.predict(dt);
  const Eigen::Vector2d expected = start + velocity * (39 * dt);
  EXPECT_LT((filter.centre() - expected).norm(), 2.0);
  EXPECT_NEAR(filter.size(), 40.0, 1.0);
}

TEST(Kalman, UncertaintyGrowsWhilePredictingAndTheGateRejectsFarTargets) {
  MarkerKalman filter;
  filter.initialise({300, 300}, 30.0);
  for (int i = 0; i < 10; ++i) {
    filter.predict(1.0 / 30);
    filter.update({300, 300}, 30.0, 1.0);
  }
  const double settled = filter.centre_sigma_px();
  for (int i = 0; i < 10; ++i) filter.predict(1.0 / 30);
  EXPECT_GT(filter.centre_sigma_px(), settled);
  EXPECT_LT(filter.centre_distance2({302, 301}, 1.0), 13.8);   // the marker, a little further on
  EXPECT_GT(filter.centre_distance2({380, 300}, 1.0), 13.8);   // a decoy 80 px away
}

TEST(Kalman, TheFrameRateMatters) {
  // The same motion sampled at 30 and at 10 frames per second: the filter
  // uses dt, so both predict the same place after the same time.
  auto track = [](double fps) {
    MarkerKalman filter;
    for (int i = 0; i <= fps; ++i) {
      filter.predict(1.0 / fps);
      filter.update({100 + 50.0 * i / fps, 100}, 20.0, 0.5);
    }
    filter.predict(0.5);
    return filter.centre();
  };
  EXPECT_LT((track(30) - track(10)).norm(), 2.0);
  EXPECT_NEAR(track(30).x(), 100 + 50 * 1.5, 2.0);
}

// The heading filter: one measurement turned by 180 degrees (the wedge found
// on the wrong side) is rejected and the heading does not move; four that
// agree mean the filter was wrong, and it restarts there.
TEST(HeadingKalman, AFlippedMeasurementIsGatedOut) {
  HeadingKalman filter;
  for (int i = 0; i < 30; ++i) {
    filter.predict(1.0 / 30);
    EXPECT_TRUE(filter.update(40.0 + (i % 3 - 1) * 0.8, 1.0));
  }
  EXPECT_NEAR(filter.heading_deg(), 40.0, 0.5);
  filter.predict(1.0 / 30);
  EXPECT_FALSE(filter.update(220.0, 1.0)) << "the flip must be rejected";
  EXPECT_NEAR(filter.heading_deg(), 40.0, 0.5);
  filter.predict(1.0 / 30);
  EXPECT_TRUE(filter.update(40.3, 1.0)) << "and the next true one accepted";
  // Three flips in a row are still rejected; the fourth restarts the filter.
  for (int i = 0; i < 3; ++i) {
    filter.predict(1.0 / 30);
    EXPECT_FALSE(filter.update(221.0, 1.0)) << i;
  }
  filter.predict(1.0 / 30);
  EXPECT_TRUE(filter.update(221.0, 1.0));
  EXPECT_NEAR(filter.heading_deg(), 221.0, 1e-9);
  // Rejected measurements that disagree with each other restart nothing.
  HeadingKalman other;
  other.update(10.0, 1.0);
  for (double wrong : {100.0, 200.0, 300.0, 150.0, 250.0}) {
    other.predict(1.0 / 30);
    EXPECT_FALSE(other.update(wrong, 1.0)) << wrong;
  }
  EXPECT_NEAR(other.heading_deg(), 10.0, 0.5);
}

TEST(HeadingKalman, TurnsThroughNorthWithoutAJump) {
  // A steady turn of 30 degrees a second from 350 through 0 to 20.
  HeadingKalman filter;
  double worst = 0.0;
  for (int i = 0; i <= 30; ++i) {
    filter.predict(1.0 / 30);
    const double truth = std::fmod(350.0 + i + 360.0, 360.0);
    filter.update(truth, 0.5);
    double error = std::abs(filter.heading_deg() - truth);
    worst = std::max(worst, std::min(error, 360.0 - error));
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_NEAR(filter.rate_deg_s(), 30.0, 5.0);
  EXPECT_GE(filter.heading_deg(), 0.0);
  EXPECT_LT(filter.heading_deg(), 360.0);
}

}  // namespace
}  // namespace ldy::tracker
