#include "render/scene_description.h"

#include <algorithm>
#include <cmath>

namespace ldy::render {

int Trajectory::frame_count() const {
  const double drop = start_altitude_m - end_altitude_m;
  if (drop <= 0.0 || descent_speed_mps <= 0.0) return 1;
  // Frames at t = 0, 1/fps, ... while the altitude has not passed the end.
  return int(std::floor(drop / descent_speed_mps * fps + 1e-9)) + 1;
}

double Trajectory::altitude_at(double time) const {
  return std::max(end_altitude_m, start_altitude_m - descent_speed_mps * time);
}

CameraPose SceneDescription::camera_pose_at(double time) const {
  const Trajectory& t = trajectory;
  const double altitude = t.altitude_at(time);
  const double span = t.start_altitude_m - t.end_altitude_m;
  const double progress = span > 0.0 ? (t.start_altitude_m - altitude) / span : 0.0;
  const Eigen::Vector2d offset = t.offset_start_m + (t.offset_end_m - t.offset_start_m) * progress;
  CameraPose pose;
  const Eigen::Vector2d drift = t.velocity_mps * time;
  pose.position_world = Eigen::Vector3d(marker.x_m + offset.x() + drift.x(), marker.y_m + offset.y() + drift.y(), altitude);
  pose.world_from_cam = nadir_world_from_cam(t.yaw_deg, t.gimbal_pitch_deg, t.gimbal_roll_deg);
  return pose;
}

SkyLight SceneDescription::sky_light() const {
  const SolarPosition sun =
      solar_position(lighting.time, lighting.latitude_deg, lighting.longitude_deg);
  return make_sky_light(sun, lighting.turbidity, lighting.cloud_cover);
}

}  // namespace ldy::render
