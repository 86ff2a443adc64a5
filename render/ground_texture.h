// Ground reflectance: procedural families evaluated in world metres (seeded,
// infinite, never tiling) and image textures through OpenImageIO's
// TextureSystem (MIP-mapped, filtered with ray differentials).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace ldy::render {

enum class GroundFamily { kGrass, kAsphalt, kConcrete, kSoil, kGravel, kUniform, kImage };

std::optional<GroundFamily> parse_ground_family(const std::string& name);
const char* ground_family_name(GroundFamily family);

struct GroundTextureSpec {
  GroundFamily family = GroundFamily::kGrass;
  Eigen::Vector3d uniform_albedo{0.3, 0.3, 0.3};  // for kUniform
  std::string image_path;                          // for kImage
  double image_metres_per_pixel = 0.01;            // real-world size of one texel
  double scale = 1.0;                              // stretches procedural features
};

// Up to kMaxGroundLanes ground points looked up together (structure of arrays),
// so that the procedural noise runs in SIMD lanes.
constexpr int kMaxGroundLanes = 16;

struct GroundLookup {
  int count = 0;
  // Lanes past count are read (and their results dropped): zero, not garbage.
  float x[kMaxGroundLanes] = {};   // world position, metres
  float y[kMaxGroundLanes] = {};
  // Footprint: ground-plane offsets (metres) to the neighbouring pixel in
  // image x (dxx, dxy) and image y (dyx, dyy).
  float dxx[kMaxGroundLanes] = {}, dxy[kMaxGroundLanes] = {};
  float dyx[kMaxGroundLanes] = {}, dyy[kMaxGroundLanes] = {};
  float width(int i) const;        // the larger footprint side
};

class GroundTexture {
 public:
  virtual ~GroundTexture() = default;
  // Linear RGB reflectance at each point, filtered over its footprint.
  virtual void albedo(const GroundLookup& in, float* r, float* g, float* b) const = 0;
  // One point (tests, tools): the same filtering as the batched call.
  Eigen::Array3f albedo_at(double x, double y, double footprint_m) const;
};

// Throws std::runtime_error (naming the image file) if an image cannot be read.
std::unique_ptr<GroundTexture> make_ground_texture(const GroundTextureSpec& spec, uint64_t seed);

}  // namespace ldy::render
