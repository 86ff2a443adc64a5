// The landing drone: its velocity loop's lag, its limits, wind and drag, the
// gimbal's share of the tilt, and its sensors' seeded errors.
#include "landing/drone.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace ldy::landing {
namespace {

DroneState hovering_at(double height) {
  DroneState s;
  s.position_m = {0.0, 0.0, height};
  return s;
}

void fly(DroneSimulator& drone, double seconds) {
  for (int i = 0; i < int(std::lround(seconds / DroneSimulator::kStep)); ++i) drone.step();
}

TEST(Drone, InCalmAirTheVelocityFollowsTheCommandThroughAFirstOrderLag) {
  const DroneLimits limits;
  DroneSimulator drone(limits, render::WindSpec{}, 1, hovering_at(20.0));
  drone.set_command({{2.0, 0.0, 0.0}, 0.0});
  fly(drone, limits.velocity_lag_s);
  // One time constant: 1 - 1/e of the step (Euler at 10 ms: within 1 %).
  EXPECT_NEAR(drone.state().velocity_mps.x(), 2.0 * (1.0 - std::exp(-1.0)), 0.02);
  EXPECT_NEAR(drone.state().velocity_mps.y(), 0.0, 1e-12);
  fly(drone, 10 * limits.velocity_lag_s);
  EXPECT_NEAR(drone.state().velocity_mps.x(), 2.0, 1e-3);
  EXPECT_NEAR(drone.state().position_m.z(), 20.0, 1e-12);
}

TEST(Drone, SpeedTiltAndDescentStayWithinTheLimits) {
  const DroneLimits limits;
  DroneSimulator drone(limits, render::WindSpec{}, 1, hovering_at(50.0));
  drone.set_command({{30.0, -30.0, -20.0}, 500.0});
  double max_tilt = 0.0, max_yaw_rate = 0.0;
  for (int i = 0; i < 500; ++i) {
    drone.step();
    max_tilt = std::max(max_tilt, drone.state().tilt_deg());
    max_yaw_rate = std::max(max_yaw_rate, std::abs(drone.state().yaw_rate_dps));
  }
  EXPECT_LE(max_tilt, limits.max_tilt_deg + 1e-9);
  EXPECT_NEAR(max_tilt, limits.max_tilt_deg, 1e-6);  // a 42 m/s step saturates it
  EXPECT_NEAR(drone.state().velocity_mps.head<2>().norm(), limits.max_horizontal_speed_mps, 0.05);
  EXPECT_NEAR(drone.state().velocity_mps.z(), -limits.max_descent_mps, 0.01);
  EXPECT_LE(max_yaw_rate, limits.max_yaw_rate_dps + 1e-9);
}

TEST(Drone, TouchesDownAtItsCameraHeightAndStays) {
  const DroneLimits limits;
  DroneSimulator drone(limits, render::WindSpec{}, 1, hovering_at(2.0));
  drone.set_command({{0.0, 0.0, -1.0}, 0.0});
  fly(drone, 3.0);
  EXPECT_TRUE(drone.state().on_ground);
  EXPECT_DOUBLE_EQ(drone.state().position_m.z(), limits.camera_height_on_ground_m);
  const Eigen::Vector3d rested = drone.state().position_m;
  drone.set_command({{1.0, 0.0, 1.0}, 0.0});
  fly(drone, 1.0);
  EXPECT_EQ(drone.state().position_m, rested);
}

TEST(Drone, SteadyWindIsCancelledAndGustsPushIt) {
  const DroneLimits limits;
  render::WindSpec steady;
  steady.mean_mps = 7.0;
  steady.gust_mps = 0.0;
  DroneSimulator calm(limits, steady, 3, hovering_at(20.0));
  fly(calm, 20.0);
  // The controller has settled on the mean wind: no drift, and the airframe
  // leans into it: atan((7 / drag_time) / g).
  EXPECT_LT(calm.state().position_m.head<2>().norm(), 1e-9);
  EXPECT_NEAR(calm.state().tilt_deg(), std::atan(7.0 / limits.drag_time_s / 9.81) * 180 / M_PI, 1e-6);
  render::WindSpec gusty = steady;
  gusty.gust_mps = -1.0;  // 0.15 x mean + 0.1 = 1.15 m/s RMS
  DroneSimulator pushed(limits, gusty, 3, hovering_at(20.0));
  double furthest = 0.0;
  for (int i = 0; i < 2000; ++i) {
    pushed.step();
    furthest = std::max(furthest, pushed.state().velocity_mps.head<2>().norm());
  }
  EXPECT_GT(furthest, 0.01);  // without a position loop the gusts move it
  EXPECT_LT(furthest, 2.0);
}

TEST(Drone, TheGimbalLetsItsShareOfTheTiltThroughToTheCamera) {
  const DroneLimits limits;
  render::WindSpec wind;
  wind.gimbal_stabilization = 0.9;
  DroneSimulator drone(limits, wind, 1, hovering_at(20.0));
  DroneState s = hovering_at(20.0);
  s.thrust_mps2 = {0.0, 9.81 * std::tan(10.0 * M_PI / 180)};  // 10 deg toward world +y: the image's top at yaw 0
  const render::CameraPose pose = drone.camera_pose(s);
  const Eigen::Vector3d axis = pose.world_from_cam.col(2);  // the optical axis
  // 1 deg of the 10 reaches the camera, and the axis tilts away from the
  // thrust (toward the image's bottom, world -y).
  EXPECT_NEAR(std::atan2(-axis.y(), -axis.z()) * 180 / M_PI, 1.0, 1e-9);
  EXPECT_NEAR(axis.x(), 0.0, 1e-12);
}

TEST(NavigationSensors, ErrorsAreSeededAndOfTheirStatedSize) {
  const NavigationOptions options;
  NavigationSensors a(options, 5), b(options, 5), c(options, 6);
  const DroneState low = hovering_at(2.0);
  std::vector<double> errors;
  bool differs = false;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector2d tilt(0.3, -0.2);
    const NavigationReading ra = a.read(low, tilt), rb = b.read(low, tilt), rc = c.read(low, tilt);
    EXPECT_EQ(ra.height_m, rb.height_m);
    EXPECT_EQ(ra.velocity_mps, rb.velocity_mps);
    differs = differs || ra.height_m != rc.height_m;
    errors.push_back(ra.height_m - 2.0);
  }
  EXPECT_TRUE(differs);
  double sum2 = 0.0;
  for (double e : errors) sum2 += e * e;
  // The rangefinder at 2 m: 0.01 + 0.005 x 2 = 0.02 m RMS.
  EXPECT_NEAR(std::sqrt(sum2 / errors.size()), 0.02, 0.002);
}

}  // namespace
}  // namespace ldy::landing
