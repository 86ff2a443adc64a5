// The landing controller on hand-made measurements: where it places the
// marker (latency, yaw), its commands, and its stages when the track is
// held, lost and never found.
#include "landing/controller.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ldy::landing {
namespace {

const CameraCalibration kCamera{684.7, 639.5, 359.5};

// The image of a marker at world offset (dx, dy) from a camera at `height`
// with yaw `yaw_deg` (image right = (cos, sin), image up = (-sin, cos)).
MarkerMeasurement seen_at(double time_s, double dx, double dy, double height, double yaw_deg = 0.0) {
  const double a = yaw_deg * M_PI / 180;
  const double right = dx * std::cos(a) + dy * std::sin(a), up = -dx * std::sin(a) + dy * std::cos(a);
  MarkerMeasurement m;
  m.frame_time_s = time_s;
  m.detected = true;
  m.center_px = {kCamera.cx + right / height * kCamera.focal_px, kCamera.cy - up / height * kCamera.focal_px};
  return m;
}

NavigationReading at_height(double h, Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), double yaw = 0.0) {
  NavigationReading r;
  r.height_m = h;
  r.velocity_mps = velocity;
  r.yaw_deg = yaw;
  return r;
}

TEST(LandingController, CentresBeforeItDescendsAndDescendsInsideTheCone) {
  const ControllerOptions options;
  LandingController c(options, kCamera);
  double t = 0.0;
  c.tick(t, at_height(10.0));
  EXPECT_EQ(c.stage(), Stage::kAcquire);
  VelocityCommand cmd;
  for (int i = 0; i < options.acquire_detections; ++i) {
    c.measure(seen_at(t, 2.0, 1.0, 10.0));
    cmd = c.tick(t += 0.02, at_height(10.0));
  }
  EXPECT_EQ(c.stage(), Stage::kCentre);  // 2.24 m off: outside the 0.3 + 0.15 x 10 m cone
  EXPECT_NEAR(cmd.velocity_mps.x(), options.position_gain * 2.0, 1e-9);
  EXPECT_NEAR(cmd.velocity_mps.y(), options.position_gain * 1.0, 1e-9);
  EXPECT_EQ(cmd.velocity_mps.z(), 0.0);
  // A marker 0.5 m off: inside; 0.3 / s x 10 m = 3 m/s down.
  LandingController d(options, kCamera);
  for (int i = 0; i < options.acquire_detections + 1; ++i) {
    d.measure(seen_at(t, 0.5, 0.0, 10.0));
    cmd = d.tick(t += 0.02, at_height(10.0));
  }
  EXPECT_EQ(d.stage(), Stage::kDescend);
  EXPECT_NEAR(cmd.velocity_mps.z(), -3.0, 1e-9);
}

TEST(LandingController, PlacesALateMeasurementWhereTheDroneWasAtItsExposure) {
  LandingController c(ControllerOptions{}, kCamera);
  // The drone flies +x at 1 m/s; the frame exposed at 0.5 s shows the
  // marker 2 m ahead; the result arrives at 1.0 s.
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  double t = 0.0;
  c.tick(t, at_height(10.0, v));
  while (t < 1.0 - 1e-9) c.tick(t += 0.02, at_height(10.0, v));
  c.measure(seen_at(0.5, 2.0, 0.0, 10.0));
  ASSERT_TRUE(c.estimated_offset_m());
  // The odometry was 0.5 m at the exposure and is 1.0 m now: the marker,
  // at 2.5 m, is 1.5 m ahead.
  EXPECT_NEAR(c.estimated_offset_m()->x(), 1.5, 1e-9);
  EXPECT_NEAR(c.estimated_offset_m()->y(), 0.0, 1e-9);
}

TEST(LandingController, TurnsImageOffsetsAndTheWedgeByTheCompass) {
  ControllerOptions options;
  LandingController c(options, kCamera);
  c.tick(0.0, at_height(5.0, Eigen::Vector3d::Zero(), 30.0));
  MarkerMeasurement m = seen_at(0.0, 1.0, -0.5, 5.0, 30.0);
  m.direction_deg = 110.0;  // the wedge 20 deg left of the image's top
  c.measure(m);
  ASSERT_TRUE(c.estimated_offset_m());
  EXPECT_NEAR(c.estimated_offset_m()->x(), 1.0, 1e-9);
  EXPECT_NEAR(c.estimated_offset_m()->y(), -0.5, 1e-9);
  ASSERT_TRUE(c.heading_error_deg());
  EXPECT_NEAR(*c.heading_error_deg(), 20.0, 1e-9);  // turn CCW by 20 deg
}

TEST(LandingController, HoldsThenClimbsThenGivesUpWhenTheTrackIsLost) {
  const ControllerOptions options;
  LandingController c(options, kCamera);
  double t = 0.0;
  c.tick(t, at_height(15.0));
  for (int i = 0; i < options.acquire_detections; ++i) {
    c.measure(seen_at(t, 0.1, 0.0, 15.0));
    c.tick(t += 0.02, at_height(15.0));
  }
  ASSERT_EQ(c.stage(), Stage::kDescend);
  const double last = t;
  VelocityCommand cmd;
  while (t < last + options.lost_after_s + 0.05) cmd = c.tick(t += 0.02, at_height(15.0));
  EXPECT_EQ(c.stage(), Stage::kHold);
  EXPECT_EQ(cmd.velocity_mps.z(), 0.0);
  EXPECT_EQ(c.lost_events(), 1);
  while (t < last + options.lost_after_s + options.climb_after_s + 0.1) cmd = c.tick(t += 0.02, at_height(15.0));
  EXPECT_EQ(c.stage(), Stage::kClimb);
  EXPECT_EQ(cmd.velocity_mps.z(), options.climb_mps);
  // Reacquired: back to the descent.
  c.measure(seen_at(t, 0.1, 0.0, 16.0));
  c.tick(t += 0.02, at_height(16.0));
  EXPECT_EQ(c.stage(), Stage::kDescend);
  EXPECT_EQ(c.lost_events(), 1);
  // Lost again, for good.
  const double second = t;
  while (t < second + options.lost_after_s + options.give_up_after_s + 0.1) c.tick(t += 0.02, at_height(16.0));
  EXPECT_EQ(c.stage(), Stage::kGaveUp);
  EXPECT_EQ(c.lost_events(), 2);
}

TEST(LandingController, GivesUpWhenTheMarkerIsNeverFound) {
  const ControllerOptions options;
  LandingController c(options, kCamera);
  double t = 0.0;
  VelocityCommand cmd;
  while (t < options.give_up_after_s - 0.1) cmd = c.tick(t += 0.02, at_height(30.0));
  EXPECT_EQ(c.stage(), Stage::kAcquire);
  EXPECT_EQ(cmd.velocity_mps.norm(), 0.0);
  while (t < options.give_up_after_s + 0.1) c.tick(t += 0.02, at_height(30.0));
  EXPECT_EQ(c.stage(), Stage::kGaveUp);
}

TEST(LandingController, TurnsThePixelsRayByTheGimbalsReportedTilt) {
  // The camera tilted 2 deg toward the image's top at 10 m: the marker under
  // the image centre is 10 tan(2 deg) = 0.349 m ahead (world +y at yaw 0).
  LandingController c(ControllerOptions{}, kCamera);
  NavigationReading nav = at_height(10.0);
  nav.camera_pitch_deg = 2.0;
  c.tick(0.0, nav);
  MarkerMeasurement m;
  m.detected = true;
  m.center_px = {kCamera.cx, kCamera.cy};
  c.measure(m);
  ASSERT_TRUE(c.estimated_offset_m());
  EXPECT_NEAR(c.estimated_offset_m()->x(), 0.0, 1e-9);
  EXPECT_NEAR(c.estimated_offset_m()->y(), 10.0 * std::tan(2.0 * M_PI / 180), 1e-9);
}

TEST(LandingController, AnOutlierIsIgnoredAndThreeInARowRestartTheEstimate) {
  const ControllerOptions options;
  LandingController c(options, kCamera);
  double t = 0.0;
  c.tick(t, at_height(10.0));
  c.measure(seen_at(t, 0.2, 0.0, 10.0));
  c.tick(t += 0.02, at_height(10.0));
  c.measure(seen_at(t, 5.0, 0.0, 10.0));  // 4.8 m away: gate max(1, 2.5) m
  EXPECT_NEAR(c.estimated_offset_m()->x(), 0.2, 1e-9);
  c.measure(seen_at(t, 5.0, 0.0, 10.0));
  c.measure(seen_at(t, 5.0, 0.0, 10.0));
  EXPECT_NEAR(c.estimated_offset_m()->x(), 5.0, 1e-9);
}

}  // namespace
}  // namespace ldy::landing
