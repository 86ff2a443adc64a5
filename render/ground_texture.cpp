#include "render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

namespace ldy::render {

namespace {

using Rgbf = Eigen::Array3f;

inline uint32_t mix32(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

inline uint32_t hash2(int32_t ix, int32_t iy, uint32_t seed) {
  return mix32(uint32_t(ix) * 0x9E3779B1U ^ mix32(uint32_t(iy) * 0x85EBCA77U ^ seed));
}

inline float hash_unit(int32_t ix, int32_t iy, uint32_t seed) {
  return float(hash2(ix, iy, seed) >> 8) * (1.0f / 16777216.0f);
}

inline float smootherstep(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// 2-D gradient noise in about [-1, 1], period-free (hash of the lattice cell).
float gradient_noise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int32_t ix = int32_t(fx), iy = int32_t(fy);
  const float tx = x - fx, ty = y - fy;
  auto corner = [&](int32_t cx, int32_t cy, float dx, float dy) {
    const uint32_t h = hash2(ix + cx, iy + cy, seed);
    // Eight unit gradient directions.
    static const float kGx[8] = {1, -1, 0, 0, 0.7071f, -0.7071f, 0.7071f, -0.7071f};
    static const float kGy[8] = {0, 0, 1, -1, 0.7071f, 0.7071f, -0.7071f, -0.7071f};
    return kGx[h & 7] * dx + kGy[h & 7] * dy;
  };
  const float n00 = corner(0, 0, tx, ty), n10 = corner(1, 0, tx - 1, ty);
  const float n01 = corner(0, 1, tx, ty - 1), n11 = corner(1, 1, tx - 1, ty - 1);
  const float u = smootherstep(tx), v = smootherstep(ty);
  const float a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
  return 1.4142f * (a + v * (b - a));
}

// Weight of a feature of the given wavelength seen through a footprint: 1 when
// well resolved, fading to 0 (its mean) as it nears the sampling limit.
inline float band_limit(float wavelength, float footprint) {
  const float ratio = wavelength / std::max(footprint, 1e-6f);
  return std::clamp((ratio - 2.0f) * 0.5f, 0.0f, 1.0f);
}

// Band-limited fractal noise from wavelength_max down to wavelength_min.
float fbm(float x, float y, float wavelength_max, float wavelength_min, float footprint,
          uint32_t seed, float gain = 0.5f) {
  float sum = 0.0f, amplitude = 1.0f, norm = 0.0f;
  // Rotate each octave to hide lattice alignment.
  float c = 1.0f, s = 0.0f;
  constexpr float kRc = 0.8f, kRs = 0.6f;
  for (float w = wavelength_max; w >= wavelength_min; w *= 0.5f) {
    norm += amplitude;
    const float weight = band_limit(w, footprint);
    if (weight <= 0.0f) break;
    const float inv = 1.0f / w;
    const float rx = (c * x - s * y) * inv, ry = (s * x + c * y) * inv;
    sum += amplitude * weight * gradient_noise(rx, ry, seed);
    seed = mix32(seed + 0x68E31DA4U);
    amplitude *= gain;
    const float nc = c * kRc - s * kRs;
    s = s * kRc + c * kRs;
    c = nc;
  }
  return norm > 0.0f ? sum / norm : 0.0f;
}

// Worley (cellular) noise: distance to the nearest feature point and its cell hash.
struct Cell {
  float f1;
  uint32_t id;
};
Cell cellular(float x, float y, uint32_t seed) {
  const int32_t ix = int32_t(std::floor(x)), iy = int32_t(std::floor(y));
  Cell best{1e9f, 0};
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const uint32_t h = hash2(ix + dx, iy + dy, seed);
      const float px = float(ix + dx) + float(h & 0xFFFF) / 65536.0f;
      const float py = float(iy + dy) + float(h >> 16) / 65536.0f;
      const float d = std::hypot(px - x, py - y);
      if (d < best.f1) best = {d, h};
    }
  return best;
}

inline Rgbf lerp(const Rgbf& a, const Rgbf& b, float t) { return a + (b - a) * t; }

class ProceduralGround final : public GroundTexture {
 public:
  ProceduralGround(GroundFamily family, double scale, uint64_t seed)
      : family_(family), inv_scale_(float(1.0 / scale)),
        seed_(mix32(uint32_t(seed) ^ mix32(uint32_t(seed >> 32) + 0x1234567U))) {}

  Rgbf albedo(double xd, double yd, const Footprint& fp) const override {
    const float x = float(xd) * inv_scale_, y = float(yd) * inv_scale_;
    const float f = float(fp.width()) * inv_scale_;
    switch (family_) {
      case GroundFamily::kGrass: return grass(x, y, f);
      case GroundFamily::kAsphalt: return asphalt(x, y, f);
      case GroundFamily::kConcrete: return concrete(x, y, f);
      case GroundFamily::kSoil: return soil(x, y, f);
      case GroundFamily::kGravel: return gravel(x, y, f);
      default: return Rgbf(0.3f, 0.3f, 0.3f);
    }
  }

 private:
  Rgbf grass(float x, float y, float f) const {
    const float patches = fbm(x, y, 12.0f, 1.5f, f, seed_);           // dry and lush areas
    const float detail = fbm(x + 311.0f, y - 97.0f, 0.8f, 0.01f, f, seed_ ^ 0xA5A5U, 0.6f);
    const Rgbf lush(0.055f, 0.110f, 0.030f), dry(0.150f, 0.140f, 0.060f);
    Rgbf c = lerp(lush, dry, std::clamp(0.45f + 0.9f * patches, 0.0f, 1.0f));
    return c * (1.0f + 0.55f * detail);
  }
  Rgbf asphalt(float x, float y, float f) const {
    const float stains = fbm(x, y, 10.0f, 0.5f, f, seed_);
    const float grain = fbm(x, y, 0.04f, 0.004f, f, seed_ ^ 0x5EEDU, 0.8f);
    const Rgbf base(0.075f, 0.075f, 0.080f);
    return base * (1.0f + 0.25f * stains) * (1.0f + 0.6f * grain);
  }
  Rgbf concrete(float x, float y, float f) const {
    // Slabs 4 m x 3 m with joints, each slab its own shade.
    constexpr float kSlabX = 4.0f, kSlabY = 3.0f, kJointWidth = 0.012f;
    const float sx = std::floor(x / kSlabX), sy = std::floor(y / kSlabY);
    const float slab_shade = 0.92f + 0.16f * hash_unit(int32_t(sx), int32_t(sy), seed_);
    const float stains = fbm(x, y, 6.0f, 0.2f, f, seed_ ^ 0xC0FFEEU);
    const float grain = fbm(x, y, 0.05f, 0.003f, f, seed_ ^ 0xBEEFU, 0.7f);
    const Rgbf base(0.42f, 0.41f, 0.38f);
    Rgbf c = base * slab_shade * (1.0f + 0.18f * stains) * (1.0f + 0.25f * grain);
    // Joint coverage, area-filtered over the footprint.
    const float dx = std::abs(x - (sx + 0.5f) * kSlabX) - 0.5f * kSlabX;
    const float dy = std::abs(y - (sy + 0.5f) * kSlabY) - 0.5f * kSlabY;
    const float d = std::min(std::abs(dx), std::abs(dy));
    const float half = 0.5f * std::max(f, kJointWidth);
    const float coverage = std::clamp((half - d) / half, 0.0f, 1.0f) * std::min(1.0f, kJointWidth / std::max(f, 1e-6f));
    return lerp(c, c * 0.35f, coverage);
  }
  Rgbf soil(float x, float y, float f) const {
    const float moisture = fbm(x, y, 15.0f, 1.0f, f, seed_);
    const float clods = fbm(x, y, 0.6f, 0.005f, f, seed_ ^ 0x50F7U, 0.65f);
    const Rgbf dry(0.22f, 0.16f, 0.105f), wet(0.11f, 0.075f, 0.05f);
    Rgbf c = lerp(dry, wet, std::clamp(0.4f + 0.8f * moisture, 0.0f, 1.0f));
    return c * (1.0f + 0.5f * clods);
  }
  Rgbf gravel(float x, float y, float f) const {
    constexpr float kStone = 0.03f;  // metres
    const float tint = fbm(x, y, 8.0f, 1.0f, f, seed_);
    const Rgbf mean(0.26f, 0.25f, 0.23f);
    if (f > 1.5f * kStone) return mean * (1.0f + 0.2f * tint);
    const Cell c = cellular(x / kStone, y / kStone, seed_ ^ 0x6A7EU);
    const float shade = 0.6f + 0.8f * float(c.id & 0xFF) / 255.0f;
    const float warm = float((c.id >> 8) & 0xFF) / 255.0f;
    Rgbf stone = Rgbf(0.25f + 0.05f * warm, 0.245f + 0.02f * warm, 0.235f - 0.03f * warm) * shade;
    const float gap = std::clamp((c.f1 - 0.55f) * 4.0f, 0.0f, 1.0f);
    Rgbf detail = lerp(stone, Rgbf(0.06f, 0.055f, 0.05f), gap) * (1.0f + 0.2f * tint);
    // Blend toward the mean as the stones approach the sampling limit.
    const float resolved = band_limit(kStone, f);
    return lerp(mean * (1.0f + 0.2f * tint), detail, resolved);
  }

  GroundFamily family_;
  float inv_scale_;
  uint32_t seed_;
};

class UniformGround final : public GroundTexture {
 public:
  explicit UniformGround(const Eigen::Vector3d& albedo) : albedo_(albedo.cast<float>().array()) {}
  Rgbf albedo(double, double, const Footprint&) const override { return albedo_; }

 private:
  Rgbf albedo_;
};

// An image laid on the ground at a real-world scale, repeated; lookups go
// through a shared TextureSystem that MIP-maps untiled files on the fly.
class ImageGround final : public GroundTexture {
 public:
  ImageGround(const std::string& path, double metres_per_pixel)
      : filename_(path), metres_per_pixel_(metres_per_pixel) {
    auto input = OIIO::ImageInput::open(path);
    if (!input) throw std::runtime_error(path + ": cannot read ground image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = input->spec();
    width_m_ = spec.width * metres_per_pixel;
    height_m_ = spec.height * metres_per_pixel;
    channels_ = std::min(spec.nchannels, 3);
    input->close();
    system_ = OIIO::TextureSystem::create(true);
    system_->attribute("automip", 1);
    system_->attribute("gray_to_rgb", 1);
    handle_ = system_->get_texture_handle(filename_);
    if (!handle_ || !system_->good(handle_))
      throw std::runtime_error(path + ": not usable as a texture: " + system_->geterror());
  }

  Rgbf albedo(double x, double y, const Footprint& fp) const override {
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    const float s = float(x / width_m_), t = float(-y / height_m_);
    const float dsdx = float(fp.dx.x() / width_m_), dtdx = float(-fp.dx.y() / height_m_);
    const float dsdy = float(fp.dy.x() / width_m_), dtdy = float(-fp.dy.y() / height_m_);
    float rgb[3] = {0, 0, 0};
    OIIO::TextureSystem::Perthread* thread_info = system_->get_perthread_info();

    if (!system_->texture(handle_, thread_info, opt, s, t, dsdx, dtdx, dsdy, dtdy, 3, rgb))
      return Rgbf(0.0f, 0.0f, 0.0f);
    // Image files hold sRGB-encoded values; the renderer works in linear light.
    auto linear = [](float v) {
      return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    return Rgbf(linear(rgb[0]), linear(rgb[1]), linear(rgb[2]));
  }

 private:
  OIIO::ustring filename_;
  double metres_per_pixel_;
  double width_m_ = 1.0, height_m_ = 1.0;
  int channels_ = 3;
  OIIO::TextureSystem* system_ = nullptr;
  OIIO::TextureSystem::TextureHandle* handle_ = nullptr;
};

}  // namespace

std::optional<GroundFamily> parse_ground_family(const std::string& name) {
  if (name == "grass") return GroundFamily::kGrass;
  if (name == "asphalt") return GroundFamily::kAsphalt;
  if (name == "concrete") return GroundFamily::kConcrete;
  if (name == "soil") return GroundFamily::kSoil;
  if (name == "gravel") return GroundFamily::kGravel;
  if (name == "uniform") return GroundFamily::kUniform;
  if (name == "image") return GroundFamily::kImage;
  return std::nullopt;
}

const char* ground_family_name(GroundFamily family) {
  switch (family) {
    case GroundFamily::kGrass: return "grass";
    case GroundFamily::kAsphalt: return "asphalt";
    case GroundFamily::kConcrete: return "concrete";
    case GroundFamily::kSoil: return "soil";
    case GroundFamily::kGravel: return "gravel";
    case GroundFamily::kUniform: return "uniform";
    case GroundFamily::kImage: return "image";
  }
  return "grass";
}

std::unique_ptr<GroundTexture> make_ground_texture(const GroundTextureSpec& spec, uint64_t seed) {
  switch (spec.family) {
    case GroundFamily::kUniform: return std::make_unique<UniformGround>(spec.uniform_albedo);
    case GroundFamily::kImage:
      return std::make_unique<ImageGround>(spec.image_path, spec.image_metres_per_pixel);
    default: return std::make_unique<ProceduralGround>(spec.family, spec.scale, seed);
  }
}

}  // namespace ldy::render
