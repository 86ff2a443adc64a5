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

// Footprint vectors: the ground-plane offsets (metres) between neighbouring samples.
struct Footprint {
  Eigen::Vector2d dx = Eigen::Vector2d::Zero();
  Eigen::Vector2d dy = Eigen::Vector2d::Zero();
  double width() const { return std::max(dx.norm(), dy.norm()); }
};

class GroundTexture {
 public:
  virtual ~GroundTexture() = default;
  // Linear RGB reflectance at world (x, y), filtered over the footprint.
  virtual Eigen::Array3f albedo(double x, double y, const Footprint& footprint) const = 0;
};

// Throws std::runtime_error (naming the image file) if an image cannot be read.
std::unique_ptr<GroundTexture> make_ground_texture(const GroundTextureSpec& spec, uint64_t seed);

}  // namespace ldy::render
