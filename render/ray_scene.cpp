#include "render/ray_scene.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "render/random.h"

namespace ldy::render {

namespace {

// Embree calls this from C code, so it records instead of throwing.
void embree_error(void* user, RTCError code, const char* message) {
  auto* log = static_cast<std::string*>(user);
  if (log->empty())
    *log = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}

// Smooth lattice noise for the relief (double precision: heights are geometry).
double lattice(int64_t ix, int64_t iy, uint32_t seed) {
  return philox_uniform4(seed, RandomStream::kHeightField, uint32_t(ix), uint32_t(iy), 0)[0] * 2.0 - 1.0;
}

double value_noise(double x, double y, uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = int64_t(fx), iy = int64_t(fy);
  const double tx = x - fx, ty = y - fy;
  const double u = tx * tx * (3 - 2 * tx), v = ty * ty * (3 - 2 * ty);
  const double a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const double c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

// The scenes and the device, once.
void release_embree(RTCDevice& device, RTCScene& scene, RTCScene& shadow_scene) {
  if (shadow_scene) rtcReleaseScene(shadow_scene);
  if (scene) rtcReleaseScene(scene);
  if (device) rtcReleaseDevice(device);
  shadow_scene = nullptr, scene = nullptr, device = nullptr;
}

}  // namespace

RayScene::RayScene(const SceneDescription& description)
    : description_(description), marker_pattern_(description.marker.inks, true, description.marker.tag),
      decoy_pattern_(description.marker.inks, false) {
  // No thread count here: Embree would install a process-wide TBB limit. Its
  // BVH builders are deterministic, which tests/render checks across --threads.
  device_ = rtcNewDevice("set_affinity=0");
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  // A constructor that throws runs no destructor: a bad ground image (or an
  // Embree error) must release the device and scenes here (the sanitizer
  // suite found the leak).
  try {
    rtcSetDeviceErrorFunction(device_, embree_error, &embree_error_);
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    shadow_scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(shadow_scene_, RTC_BUILD_QUALITY_HIGH);
    terrain_seed_ = philox_u32(description.seed, RandomStream::kHeightField, 0, 0, 0);

    ground_texture_ = make_ground_texture(description.ground.texture, description.seed);
    if (description.ground.shape == GroundShape::kPlane)
      add_plane_ground();
    else
      add_height_field_ground();
    if (description.marker.enabled) add_marker();
    if (!description.boxes.empty()) add_boxes();
    if (!description.decals.empty()) add_decals();
    rtcCommitScene(scene_);
    rtcCommitScene(shadow_scene_);
    if (shadow_casters_ > 0) {
      RTCBounds bounds;
      rtcGetSceneBounds(shadow_scene_, &bounds);
      const Eigen::Vector3f lo(bounds.lower_x, bounds.lower_y, bounds.lower_z);
      const Eigen::Vector3f hi(bounds.upper_x, bounds.upper_y, bounds.upper_z);
      const Eigen::Vector3f margin = (1e-3f * (hi - lo)).cwiseMax(1e-3f);
      shadow_casters_box_ = Eigen::AlignedBox3f(lo - margin, hi + margin);
    }
    if (!embree_error_.empty()) throw std::runtime_error(embree_error_);
  } catch (...) {
    release_embree(device_, scene_, shadow_scene_);
    throw;
  }
}

RayScene::~RayScene() {
  release_embree(device_, scene_, shadow_scene_);
}

unsigned RayScene::attach_quads(const std::vector<float>& xyz, const std::vector<unsigned>& quads,
                                bool casts_shadows) {
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_QUAD);
  const size_t vertex_count = xyz.size() / 3;
  // Embree reads vertices as 16 bytes: allocate one padding float.
  float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertex_count + 1));
  std::copy(xyz.begin(), xyz.end(), vertices);
  vertices[3 * vertex_count] = vertices[3 * vertex_count + 1] = vertices[3 * vertex_count + 2] = 0.f;
  unsigned* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), quads.size() / 4));
  std::copy(quads.begin(), quads.end(), indices);
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  if (casts_shadows) {
    rtcAttachGeometryByID(shadow_scene_, geom, id);
    ++shadow_casters_;
  }
  rtcReleaseGeometry(geom);
  return id;
}

Eigen::Vector3d RayScene::marker_centre_world() const {
  return Eigen::Vector3d(description_.marker.x_m, description_.marker.y_m, 0.0);
}

Eigen::Matrix3d RayScene::world_from_marker_rotation() const {
  const double yaw = description_.marker.yaw_deg * M_PI / 180.0;
  Eigen::Matrix3d r;
  r << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  return r;
}

void RayScene::add_plane_ground() {
  const double h = 0.5 * description_.ground.extent_m;
  const double cx = description_.marker.x_m, cy = description_.marker.y_m;
  const float z = float(-kGroundBelowMarker_m);
  // Counter-clockwise from above, so the geometric normal points up.
  const std::vector<float> xyz = {float(cx - h), float(cy - h), z, float(cx + h), float(cy - h), z,
                                  float(cx + h), float(cy + h), z, float(cx - h), float(cy + h), z};
  ground_id_ = attach_quads(xyz, {0, 1, 2, 3}, false);
}

double RayScene::terrain_height(double x, double y) const {
  const GroundSpec& g = description_.ground;
  if (g.shape == GroundShape::kPlane) return 0.0;
  const double dx = x - description_.marker.x_m, dy = y - description_.marker.y_m;
  const double half = 0.5 * g.heightfield_extent_m;
  if (std::abs(dx) >= half || std::abs(dy) >= half) return 0.0;
  // Fractal relief, three octaves, from the seeded lattice.
  double h = 0.0, amplitude = 1.0, wavelength = g.heightfield_wavelength_m;
  for (int octave = 0; octave < 3; ++octave) {
    h += amplitude * value_noise(x / wavelength, y / wavelength, terrain_seed_ + octave);
    amplitude *= 0.5;
    wavelength *= 0.5;
  }
  h *= g.heightfield_amplitude_m;
  // Flat pad under the marker, smooth rim, and a taper to 0 at the edges.
  const double r = std::hypot(dx, dy);
  const double rim = std::max(g.flat_radius_m, 0.0);
  const double pad = std::clamp((r - rim) / std::max(rim, 1.0), 0.0, 1.0);
  const double edge = std::clamp((half - std::max(std::abs(dx), std::abs(dy))) / (0.1 * half), 0.0, 1.0);
  return h * pad * pad * (3 - 2 * pad) * edge;
}

void RayScene::add_height_field_ground() {
  const GroundSpec& g = description_.ground;
  const int n = std::max(2, int(std::ceil(g.heightfield_extent_m / g.heightfield_cell_m)));
  const double half = 0.5 * g.heightfield_extent_m;
  const double step = g.heightfield_extent_m / n;
  const double cx = description_.marker.x_m, cy = description_.marker.y_m;
  std::vector<float> xyz;
  xyz.reserve(size_t(n + 1) * (n + 1) * 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = cx - half + i * step, y = cy - half + j * step;
      xyz.insert(xyz.end(), {float(x), float(y), float(terrain_height(x, y) - kGroundBelowMarker_m)});
    }
  std::vector<unsigned> quads;
  quads.reserve(size_t(n) * n * 4);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = unsigned(j * (n + 1) + i);
      quads.insert(quads.end(), {a, a + 1, a + 1 + unsigned(n + 1), a + unsigned(n + 1)});
    }
  ground_id_ = attach_quads(xyz, quads, true);

  // Flat skirt around the relief out to the full ground extent: four quads.
  const double outer = std::max(0.5 * g.extent_m, half + 1.0);
  const float z = float(-kGroundBelowMarker_m);
  auto p = [&](double x, double y) { return std::vector<float>{float(cx + x), float(cy + y), z}; };
  std::vector<float> ring;
  for (auto v : {p(-outer, -outer), p(outer, -outer), p(outer, outer), p(-outer, outer),
                 p(-half, -half), p(half, -half), p(half, half), p(-half, half)})
    ring.insert(ring.end(), v.begin(), v.end());
  // The relief can dip below the skirt, whose rim may then shade a valley.
  skirt_id_ = attach_quads(ring, {0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7}, true);
}

void RayScene::add_marker() {
  const double h = 0.5 * description_.marker.size_m;
  const Eigen::Matrix3d r = world_from_marker_rotation();
  const Eigen::Vector3d c = marker_centre_world();
  std::vector<float> xyz;
  for (const auto& corner : {Eigen::Vector3d(-h, -h, 0), Eigen::Vector3d(h, -h, 0),
                             Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0)}) {
    const Eigen::Vector3d w = c + r * corner;
    xyz.insert(xyz.end(), {float(w.x()), float(w.y()), float(w.z())});
  }
  marker_id_ = attach_quads(xyz, {0, 1, 2, 3}, true);  // 3 mm above the ground
}

void RayScene::add_boxes() {
  std::vector<float> xyz;
  std::vector<unsigned> quads;
  for (const BoxObject& box : description_.boxes) {
    const double yaw = box.yaw_deg * M_PI / 180.0;
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double base = terrain_height(box.centre_m.x(), box.centre_m.y()) - kGroundBelowMarker_m;
    const unsigned first = unsigned(xyz.size() / 3);
    for (int k = 0; k < 8; ++k) {
      const double lx = ((k & 1) ? 0.5 : -0.5) * box.size_m.x();
      const double ly = ((k & 2) ? 0.5 : -0.5) * box.size_m.y();
      const double z = base + ((k & 4) ? box.size_m.z() : 0.0);
      xyz.insert(xyz.end(), {float(box.centre_m.x() + c * lx - s * ly),
                             float(box.centre_m.y() + s * lx + c * ly), float(z)});
    }
    // Six faces, outward-facing (counter-clockwise seen from outside).
    const unsigned faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces)
      for (unsigned v : f) quads.push_back(first + v);
  }
  boxes_id_ = attach_quads(xyz, quads, true);
}

// Decals lie 1 mm above the ground, below the marker plane (z = 0).
void RayScene::add_decals() {
  std::vector<float> xyz;
  std::vector<unsigned> quads;
  for (const Decal& d : description_.decals) {
    const double h = d.radius_m;
    const double z = terrain_height(d.centre_m.x(), d.centre_m.y()) - kGroundBelowMarker_m + 0.001;
    const unsigned first = unsigned(xyz.size() / 3);
    for (const auto& c : {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h), Eigen::Vector2d(h, h), Eigen::Vector2d(-h, h)})
      xyz.insert(xyz.end(), {float(d.centre_m.x() + c.x()), float(d.centre_m.y() + c.y()), float(z)});
    quads.insert(quads.end(), {first, first + 1, first + 2, first + 3});
  }
  decals_id_ = attach_quads(xyz, quads, true);
}

double RayScene::decal_albedo(unsigned index, double x, double y) const {
  const Decal& d = description_.decals[index];
  const double dx = x - d.centre_m.x(), dy = y - d.centre_m.y();
  const double r = std::hypot(dx, dy) / d.radius_m;
  switch (d.kind) {
    case DecalKind::kDisc: return r < 1.0 ? d.albedo : -1.0;
    case DecalKind::kRing: return (r < 1.0 && r >= d.inner_ratio) ? d.albedo : -1.0;
    case DecalKind::kDecoy: {
      const double yaw = d.yaw_deg * M_PI / 180.0, c = std::cos(yaw), s = std::sin(yaw);
      // Sheet coordinates in units of its width 2 * radius.
      const double sx = (c * dx + s * dy) / (2.0 * d.radius_m), sy = (-s * dx + c * dy) / (2.0 * d.radius_m);
      return decoy_pattern_.albedo(sx, sy);
    }
  }
  return -1.0;
}

}  // namespace ldy::render
