#include "render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include "annotations/image_file.h"

namespace ldy::render {

namespace {

constexpr int kLanes = kMaxGroundLanes;

inline uint32_t mix32(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

// Lattice hash: cheap enough for SIMD lanes, no visible structure.
inline uint32_t lattice_hash(int32_t ix, int32_t iy, uint32_t seed) {
  uint32_t h = uint32_t(ix) * 0x8da6b343U ^ uint32_t(iy) * 0xd8163841U ^ seed;
  h ^= h >> 15;
  h *= 0x2c1b3c6dU;
  h ^= h >> 12;
  h *= 0x297a2d39U;
  h ^= h >> 15;
  return h;
}

inline float hash_unit(int32_t ix, int32_t iy, uint32_t seed) {
  return float(lattice_hash(ix, iy, seed) >> 8) * (1.0f / 16777216.0f);
}

// floor() as integer plus fraction, written so that it vectorises.
inline int32_t floor_split(float x, float& fraction) {
  int32_t i = int32_t(x);
  i -= (x < float(i)) ? 1 : 0;
  fraction = x - float(i);
  return i;
}

inline float smootherstep(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// 2-D gradient noise in about [-1, 1]: diagonal gradients chosen by a hash of
// each lattice corner; infinite and non-periodic. The per-axis products are
// shared between corners, and the gradient comes from the hash's top bits,
// which one multiply mixes best.
inline float gradient_noise(float x, float y, uint32_t seed) {
  float tx, ty;
  const int32_t ix = floor_split(x, tx), iy = floor_split(y, ty);
  const uint32_t hx0 = uint32_t(ix) * 0x8da6b343U, hx1 = hx0 + 0x8da6b343U;
  const uint32_t row = uint32_t(iy) * 0xd8163841U;
  const uint32_t hy0 = row ^ seed, hy1 = (row + 0xd8163841U) ^ seed;  // (iy + 1) * constant, by an add
  auto corner = [](uint32_t h, float dx, float dy) {
    h ^= h >> 16;
    h *= 0x7feb352dU;
    return ((h & 0x80000000U) ? dx : -dx) + ((h & 0x40000000U) ? dy : -dy);
  };
  const float n00 = corner(hx0 ^ hy0, tx, ty), n10 = corner(hx1 ^ hy0, tx - 1, ty);
  const float n01 = corner(hx0 ^ hy1, tx, ty - 1), n11 = corner(hx1 ^ hy1, tx - 1, ty - 1);
  const float u = smootherstep(tx), v = smootherstep(ty);
  const float a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
  return 0.7071f * (a + v * (b - a));
}

// Weight of a feature of the given wavelength seen through a footprint: 1 from
// three footprints up, fading to 0 (its mean) at 1.5, below the Nyquist limit
// of two samples per wavelength.
inline float band_limit(float wavelength, float footprint) {
  const float ratio = wavelength / std::max(footprint, 1e-6f);
  return std::clamp((ratio - 1.5f) * (1.0f / 1.5f), 0.0f, 1.0f);
}

// The lookups' footprints (metres, in texture units), shared by a family's
// noise layers. Every loop runs over all kLanes lanes, a whole SIMD register
// with no remainder; lanes past the lookup count have an infinite footprint,
// which resolves nothing, and their results are dropped.
struct Footprints {
  float width[kLanes];
  float inverse[kLanes];  // one division per lane, not per octave
  float smallest;         // of all lanes: no octave below it is resolved anywhere
};

// Band-limited fractal noise from wavelength_max down to wavelength_min, for
// every lane; octaves are rotated against each other to hide the lattice.
void fbm(const float* x, const float* y, const Footprints& footprint, float wavelength_max, float wavelength_min,
         uint32_t seed, float gain, float* out) {
  for (int i = 0; i < kLanes; ++i) out[i] = 0.0f;
  // Normalised by the root of the summed squared amplitudes, so the result's
  // spread is that of one octave however many octaves are summed.
  float amplitude = 1.0f, norm = 0.0f, c = 1.0f, s = 0.0f;
  for (float w = wavelength_max; w >= wavelength_min; w *= 0.5f) {
    norm += amplitude * amplitude;
    if (band_limit(w, footprint.smallest) <= 0.0f) break;  // no lane resolves this octave
    const float inv = 1.0f / w;
    for (int i = 0; i < kLanes; ++i) {
      const float rx = (c * x[i] - s * y[i]) * inv, ry = (s * x[i] + c * y[i]) * inv;
      // band_limit, with the footprint's inverse
      const float weight = std::clamp((w * footprint.inverse[i] - 1.5f) * (1.0f / 1.5f), 0.0f, 1.0f);
      out[i] += amplitude * weight * gradient_noise(rx, ry, seed);
    }
    seed = mix32(seed + 0x68E31DA4U);
    amplitude *= gain;
    const float nc = c * 0.8f - s * 0.6f;
    s = s * 0.8f + c * 0.6f;
    c = nc;
  }
  const float inv_norm = norm > 0.0f ? 1.0f / std::sqrt(norm) : 0.0f;
  for (int i = 0; i < kLanes; ++i) out[i] *= inv_norm;
}

inline float lerp(float a, float b, float t) { return a + (b - a) * t; }

class ProceduralGround final : public GroundTexture {
 public:
  ProceduralGround(GroundFamily family, double scale, uint64_t seed)
      : family_(family), inv_scale_(float(1.0 / scale)),
        seed_(mix32(uint32_t(seed) ^ mix32(uint32_t(seed >> 32) + 0x1234567U))) {}

  void albedo(const GroundLookup& in, float* r, float* g, float* b) const override {
    const int n = in.count;
    float x[kLanes], y[kLanes], red[kLanes], green[kLanes], blue[kLanes];
    Footprints f;
    for (int i = 0; i < kLanes; ++i) {
      const float width = in.width(i) * inv_scale_;
      x[i] = in.x[i] * inv_scale_;
      y[i] = in.y[i] * inv_scale_;
      f.width[i] = i < n ? width : std::numeric_limits<float>::infinity();
      f.inverse[i] = 1.0f / std::max(f.width[i], 1e-6f);
    }
    f.smallest = Eigen::Map<const Eigen::Array<float, kLanes, 1>>(f.width).minCoeff();
    switch (family_) {
      case GroundFamily::kGrass: grass(x, y, f, red, green, blue); break;
      case GroundFamily::kAsphalt: asphalt(x, y, f, red, green, blue); break;
      case GroundFamily::kConcrete: concrete(x, y, f, red, green, blue); break;
      case GroundFamily::kSoil: soil(x, y, f, red, green, blue); break;
      default: gravel(x, y, f, red, green, blue); break;
    }
    for (int i = 0; i < n; ++i) {
      r[i] = red[i];
      g[i] = green[i];
      b[i] = blue[i];
    }
  }

 private:
  static void offset(const float* v, float d, float* out) {
    for (int i = 0; i < kLanes; ++i) out[i] = v[i] + d;
  }

  void grass(const float* x, const float* y, const Footprints& f, float* r, float* g, float* b) const {
    float patches[kLanes], detail[kLanes], xo[kLanes] = {}, yo[kLanes] = {};
    fbm(x, y, f, 12.0f, 1.5f, seed_, 0.5f, patches);  // lush and dry areas
    offset(x, 311.0f, xo);
    offset(y, -97.0f, yo);
    fbm(xo, yo, f, 0.25f, 0.008f, seed_ ^ 0xA5A5U, 0.85f, detail);  // tufts and blades
    for (int i = 0; i < kLanes; ++i) {
      const float t = std::clamp(0.45f + 0.9f * patches[i], 0.0f, 1.0f);
      const float k = std::max(0.2f, 1.0f + 1.1f * detail[i]);
      r[i] = lerp(0.055f, 0.150f, t) * k;
      g[i] = lerp(0.110f, 0.140f, t) * k;
      b[i] = lerp(0.030f, 0.060f, t) * k;
    }
  }

  void asphalt(const float* x, const float* y, const Footprints& f, float* r, float* g, float* b) const {
    float stains[kLanes], grain[kLanes];
    fbm(x, y, f, 10.0f, 0.5f, seed_, 0.5f, stains);
    fbm(x, y, f, 0.04f, 0.004f, seed_ ^ 0x5EEDU, 0.8f, grain);  // aggregate
    for (int i = 0; i < kLanes; ++i) {
      const float k = (1.0f + 0.25f * stains[i]) * (1.0f + 0.6f * grain[i]);
      r[i] = 0.075f * k;
      g[i] = 0.075f * k;
      b[i] = 0.080f * k;
    }
  }

  void concrete(const float* x, const float* y, const Footprints& f, float* r, float* g, float* b) const {
    // Slabs 4 m x 3 m with 12 mm joints, each slab its own shade.
    constexpr float kSlabX = 4.0f, kSlabY = 3.0f, kJoint = 0.012f;
    float stains[kLanes], grain[kLanes];
    fbm(x, y, f, 6.0f, 0.2f, seed_ ^ 0xC0FFEEU, 0.5f, stains);
    fbm(x, y, f, 0.05f, 0.003f, seed_ ^ 0xBEEFU, 0.7f, grain);
    for (int i = 0; i < kLanes; ++i) {
      float fx, fy;
      const int32_t sx = floor_split(x[i] / kSlabX, fx), sy = floor_split(y[i] / kSlabY, fy);
      const float shade = 0.92f + 0.16f * hash_unit(sx, sy, seed_);
      const float k = shade * (1.0f + 0.18f * stains[i]) * (1.0f + 0.25f * grain[i]);
      // Distance to the nearest joint, and the joint's share of the footprint.
      const float d = std::min(std::min(fx, 1.0f - fx) * kSlabX, std::min(fy, 1.0f - fy) * kSlabY);
      const float half = 0.5f * std::max(f.width[i], kJoint);
      const float coverage = std::clamp((half - d) / half, 0.0f, 1.0f) * std::min(1.0f, kJoint / std::max(f.width[i], 1e-6f));
      const float joint = 1.0f - 0.65f * coverage;
      r[i] = 0.42f * k * joint;
      g[i] = 0.41f * k * joint;
      b[i] = 0.38f * k * joint;
    }
  }

  void soil(const float* x, const float* y, const Footprints& f, float* r, float* g, float* b) const {
    float moisture[kLanes], clods[kLanes];
    fbm(x, y, f, 15.0f, 1.0f, seed_, 0.5f, moisture);
    fbm(x, y, f, 0.6f, 0.005f, seed_ ^ 0x50F7U, 0.65f, clods);
    for (int i = 0; i < kLanes; ++i) {
      const float t = std::clamp(0.4f + 0.8f * moisture[i], 0.0f, 1.0f);
      const float k = 1.0f + 0.5f * clods[i];
      r[i] = lerp(0.22f, 0.11f, t) * k;
      g[i] = lerp(0.16f, 0.075f, t) * k;
      b[i] = lerp(0.105f, 0.05f, t) * k;
    }
  }

  void gravel(const float* x, const float* y, const Footprints& f, float* r, float* g, float* b) const {
    constexpr float kStone = 0.03f;  // metres
    float tint[kLanes];
    fbm(x, y, f, 8.0f, 1.0f, seed_, 0.5f, tint);
    for (int i = 0; i < kLanes; ++i) {
      const float k = 1.0f + 0.2f * tint[i];
      float mr = 0.26f * k, mg = 0.25f * k, mb = 0.23f * k;
      const float resolved = band_limit(kStone, f.width[i]);
      if (resolved > 0.0f) {
        // Worley cells: the nearest stone centre decides the stone's shade.
        float tx, ty;
        const int32_t ix = floor_split(x[i] / kStone, tx), iy = floor_split(y[i] / kStone, ty);
        float best = 1e9f;
        uint32_t id = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const uint32_t h = lattice_hash(ix + dx, iy + dy, seed_ ^ 0x6A7EU);
            const float px = float(dx) + float(h & 0xFFFF) / 65536.0f - tx;
            const float py = float(dy) + float(h >> 16) / 65536.0f - ty;
            const float d2 = px * px + py * py;
            if (d2 < best) {
              best = d2;
              id = h;
            }
          }
        const float shade = 0.6f + 0.8f * float(mix32(id) & 0xFF) / 255.0f;
        const float warm = float((mix32(id) >> 8) & 0xFF) / 255.0f;
        const float gap = std::clamp((std::sqrt(best) - 0.55f) * 4.0f, 0.0f, 1.0f);
        const float sr = lerp((0.25f + 0.05f * warm) * shade, 0.06f, gap) * k;
        const float sg = lerp((0.245f + 0.02f * warm) * shade, 0.055f, gap) * k;
        const float sb = lerp((0.235f - 0.03f * warm) * shade, 0.05f, gap) * k;
        mr = lerp(mr, sr, resolved);
        mg = lerp(mg, sg, resolved);
        mb = lerp(mb, sb, resolved);
      }
      r[i] = mr;
      g[i] = mg;
      b[i] = mb;
    }
  }

  GroundFamily family_;
  float inv_scale_;
  uint32_t seed_;
};

class UniformGround final : public GroundTexture {
 public:
  explicit UniformGround(const Eigen::Vector3d& albedo) : albedo_(albedo.cast<float>()) {}
  void albedo(const GroundLookup& in, float* r, float* g, float* b) const override {
    for (int i = 0; i < in.count; ++i) {
      r[i] = albedo_.x();
      g[i] = albedo_.y();
      b[i] = albedo_.z();
    }
  }

 private:
  Eigen::Vector3f albedo_;
};

// An image laid on the ground at a real-world scale, repeated; lookups go
// through a shared TextureSystem that MIP-maps untiled files on the fly.
class ImageGround final : public GroundTexture {
 public:
  ImageGround(const std::string& path, double metres_per_pixel)
      : filename_(path), metres_per_pixel_(metres_per_pixel) {
    // A cut-off PNG rendered black ground with exit 0 (libpng's error was
    // printed and ignored): check that the file is whole first.
    if (const auto why = annotations::image_truncation(path))
      throw std::runtime_error(path + ": ground image " + *why);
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

  void albedo(const GroundLookup& in, float* r, float* g, float* b) const override {
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    OIIO::TextureSystem::Perthread* thread_info = system_->get_perthread_info();
    // Image files hold sRGB-encoded values; the renderer works in linear light.
    auto linear = [](float v) {
      return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    const float inv_w = float(1.0 / width_m_), inv_h = float(1.0 / height_m_);
    for (int i = 0; i < in.count; ++i) {
      float rgb[3] = {0, 0, 0};
      // Image rows run down the image while world y runs north: t = -y.
      if (!system_->texture(handle_, thread_info, opt, in.x[i] * inv_w, -in.y[i] * inv_h,
                            in.dxx[i] * inv_w, -in.dxy[i] * inv_h, in.dyx[i] * inv_w,
                            -in.dyy[i] * inv_h, 3, rgb))
        rgb[0] = rgb[1] = rgb[2] = 0.0f;
      r[i] = linear(rgb[0]);
      g[i] = linear(rgb[1]);
      b[i] = linear(rgb[2]);
    }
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

float GroundLookup::width(int i) const {
  return std::sqrt(std::max(dxx[i] * dxx[i] + dxy[i] * dxy[i], dyx[i] * dyx[i] + dyy[i] * dyy[i]));
}

Eigen::Array3f GroundTexture::albedo_at(double x, double y, double footprint_m) const {
  GroundLookup one;
  one.count = 1;
  one.x[0] = float(x);
  one.y[0] = float(y);
  one.dxx[0] = one.dyy[0] = float(footprint_m);
  one.dxy[0] = one.dyx[0] = 0.0f;
  float r, g, b;
  albedo(one, &r, &g, &b);
  return Eigen::Array3f(r, g, b);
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
