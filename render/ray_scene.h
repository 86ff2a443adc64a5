// The Embree scene of one sequence: ground (plane or height field), the marker
// sheet and boxes, with what shading needs to know about each hit.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <embree3/rtcore.h>

#include "render/ground_texture.h"
#include "render/marker_pattern.h"
#include "render/scene_description.h"

namespace ldy::render {

// The ground lies this far below the marker plane (z = 0) so the sheet, lying
// on it, never z-fights; 3 mm is invisible from the drone.
constexpr double kGroundBelowMarker_m = 0.003;

class RayScene {
 public:
  // Throws std::runtime_error on an Embree error or an unreadable ground image.
  explicit RayScene(const SceneDescription& description);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RTCScene handle() const { return scene_; }
  // Everything that can block sunlight: all geometry but a flat plane ground,
  // which no ray leaving a surface toward a sun above the horizon can meet.
  // Shadow rays go here (the same result, fewer tests); null when empty.
  RTCScene shadow_handle() const { return shadow_casters_ > 0 ? shadow_scene_ : nullptr; }
  // The shadow casters' bounding box, enlarged by 1 mm or 0.1 % of its size:
  // a shadow ray that misses it cannot be blocked. Empty without casters.
  const Eigen::AlignedBox3f& shadow_casters_box() const { return shadow_casters_box_; }
  unsigned ground_geometry() const { return ground_id_; }
  unsigned marker_geometry() const { return marker_id_; }
  unsigned boxes_geometry() const { return boxes_id_; }
  unsigned decals_geometry() const { return decals_id_; }
  // Reflectance of decal `index` at world (x, y), or -1 outside its shape.
  double decal_albedo(unsigned index, double x, double y) const;

  const GroundTexture& ground_texture() const { return *ground_texture_; }
  const MarkerPattern& marker_pattern() const { return marker_pattern_; }
  const SceneDescription& description() const { return description_; }

  // Height of the ground surface (before the marker offset) at world (x, y).
  double terrain_height(double x, double y) const;

  // Marker frame: world_from_marker maps sheet coordinates in metres to world.
  Eigen::Vector3d marker_centre_world() const;
  Eigen::Matrix3d world_from_marker_rotation() const;

 private:
  void add_plane_ground();
  void add_height_field_ground();
  void add_marker();
  void add_boxes();
  void add_decals();
  // Attaches to the scene, and to the shadow scene if it can cast shadows.
  unsigned attach_quads(const std::vector<float>& xyz, const std::vector<unsigned>& quads, bool casts_shadows);

  SceneDescription description_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  RTCScene shadow_scene_ = nullptr;
  int shadow_casters_ = 0;
  Eigen::AlignedBox3f shadow_casters_box_;
  unsigned ground_id_ = RTC_INVALID_GEOMETRY_ID;
  unsigned skirt_id_ = RTC_INVALID_GEOMETRY_ID;
  unsigned marker_id_ = RTC_INVALID_GEOMETRY_ID;
  unsigned boxes_id_ = RTC_INVALID_GEOMETRY_ID;
  unsigned decals_id_ = RTC_INVALID_GEOMETRY_ID;
  std::unique_ptr<GroundTexture> ground_texture_;
  MarkerPattern marker_pattern_;
  MarkerPattern decoy_pattern_;
  uint32_t terrain_seed_ = 0;
  std::string embree_error_;
};

}  // namespace ldy::render
