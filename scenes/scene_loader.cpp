#include "scenes/scene_loader.h"

#include "scenes/tag_grid.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "render/random.h"

namespace ldy::scenes {

namespace {

using render::RandomStream;

// Explicit lists in a scene file (docs/scenes.md).
constexpr size_t kMaxBoxes = 10000;
constexpr size_t kMaxDecals = 10000;

uint32_t fnv1a(const std::string& s) {
  uint32_t h = 2166136261u;
  for (unsigned char c : s) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

// Reads one YAML map, remembering which keys were used, so that leftovers can
// be reported as unknown (pbrt's ReportUnused).
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& file, YAML::Node resolved,
          uint64_t seed, uint32_t sequence)
      : node_(node), path_(std::move(path)), file_(file), resolved_(resolved), seed_(seed),
        sequence_(sequence) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(node_, path_, "expected a mapping of keys");
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    std::ostringstream msg;
    msg << file_;
    if (at && at.Mark().line >= 0) msg << ':' << at.Mark().line + 1 << ':' << at.Mark().column + 1;
    msg << ": " << key << ": " << what;
    throw SceneError(msg.str());
  }

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node get(const std::string& key) {
    used_.insert(key);
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map = node_;  // const lookup: never inserts the key
    return map[key];
  }
  // The node under key, or an undefined node; does not mark the key used.
  YAML::Node raw(const std::string& key) const {
    const YAML::Node& map = node_;
    if (!map || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return map[key];
  }

  bool has(const std::string& key) const {
    const YAML::Node& map = node_;
    return map && map.IsMap() && map[key];
  }

  double number(const std::string& key, double fallback, double lo, double hi) {
    const YAML::Node n = get(key);
    const double v = n ? draw_number(n, key_path(key)) : fallback;
    check_range(n, key, v, lo, hi);
    resolved_[key] = v;
    return v;
  }

  int integer(const std::string& key, int fallback, int lo, int hi) {
    const YAML::Node n = get(key);
    double v = n ? draw_number(n, key_path(key)) : fallback;
    // {uniform: [a, b]} on an integer field draws a whole number in a..b.
    if (n && n.IsMap() && n["uniform"]) {
      const double a = std::ceil(n["uniform"][0].as<double>()), b = std::floor(n["uniform"][1].as<double>());
      v = std::min(b, a + std::floor((b - a + 1.0) * uniforms(key_path(key))[0]));
    }
    if (n && v != std::floor(v)) fail(n, key_path(key), "expected an integer, got " + format(v));
    check_range(n, key, v, lo, hi);
    resolved_[key] = int(v);
    return int(v);
  }

  bool boolean(const std::string& key, bool fallback) {
    const YAML::Node n = get(key);
    bool v = fallback;
    if (n) {
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
        fail(n, key_path(key), "expected true or false");
    }
    resolved_[key] = v;
    return v;
  }

  std::string text(const std::string& key, const std::string& fallback) {
    const YAML::Node n = get(key);
    std::string v = fallback;
    if (n) {
      const YAML::Node chosen = draw_scalar(n, key_path(key));
      if (!chosen.IsScalar()) fail(n, key_path(key), "expected a string");
      v = chosen.as<std::string>();
    }
    resolved_[key] = v;
    return v;
  }

  // A string from a fixed set; the error lists the choices.
  std::string option(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) {
    const YAML::Node n = get(key);
    const std::string v = text(key, fallback);
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) fail(n, key_path(key), "must be one of " + list + ", got '" + v + "'");
    return v;
  }

  // A fixed-length list of numbers, each of which may be a distribution.
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& key, const Eigen::Matrix<double, N, 1>& fallback,
                                     double lo, double hi) {
    const YAML::Node n = get(key);
    Eigen::Matrix<double, N, 1> v = fallback;
    if (n) {
      if (!n.IsSequence() || int(n.size()) != N)
        fail(n, key_path(key), "expected a list of " + std::to_string(N) + " numbers");
      for (int i = 0; i < N; ++i) {
        v[i] = draw_number(n[i], key_path(key) + "[" + std::to_string(i) + "]");
        if (v[i] < lo || v[i] > hi)
          fail(n[i], key_path(key), "each value must lie in [" + format(lo) + ", " + format(hi) +
                                        "], got " + format(v[i]));
      }
    }
    YAML::Node out(YAML::NodeType::Sequence);
    for (int i = 0; i < N; ++i) out.push_back(v[i]);
    out.SetStyle(YAML::EmitterStyle::Flow);
    resolved_[key] = out;
    return v;
  }

  Section child(const std::string& key) {
    const YAML::Node n = get(key);
    YAML::Node sub = resolved_[key];
    if (!sub.IsMap()) sub = YAML::Node(YAML::NodeType::Map);
    resolved_[key] = sub;
    return Section(n, key_path(key), file_, sub, seed_, sequence_);
  }

  // Throws for the first key that no one asked for, or that appears twice
  // (yaml-cpp keeps both and a lookup takes the first: the second was
  // silently ignored).
  void reject_unused() const {
    if (!node_ || !node_.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      // A key that is itself a list or a mapping (YAML's "? " form) threw
      // yaml-cpp's bare "bad conversion" (the recipe fuzzer found it there;
      // scene files read keys the same way).
      if (!kv.first.IsScalar()) fail(kv.first, key_path("?"), "expected a plain key, not a list or a mapping");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) fail(kv.first, key_path(key), "appears twice in this mapping");
      if (!used_.count(key)) fail(kv.first, key_path(key), "unknown key");
    }
  }

  // A uniform number in [0, 1) for a named draw, from the same Philox stream
  // as the distributions (for generated placements).
  double uniform_for(const std::string& field) const { return uniforms(field)[0]; }

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  uint64_t seed() const { return seed_; }
  uint32_t sequence() const { return sequence_; }
  YAML::Node resolved() const { return resolved_; }

 private:
  static std::string format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  void check_range(const YAML::Node& n, const std::string& key, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi))
      fail(n, key_path(key), "must lie in [" + format(lo) + ", " + format(hi) + "], got " + format(v));
  }

  std::array<double, 4> uniforms(const std::string& field) const {
    return render::philox_uniform4(seed_, RandomStream::kSceneDistribution, fnv1a(field), sequence_, 0);
  }

  // A plain scalar, or the member chosen by {choice: [...]}.
  YAML::Node draw_scalar(const YAML::Node& n, const std::string& field) const {
    if (n.IsMap()) {
      if (n.size() != 1 || !n["choice"])
        fail(n, field, "a string field takes a value or {choice: [...]}");
      const YAML::Node list = n["choice"];
      if (!list.IsSequence() || list.size() == 0) fail(n, field, "choice needs a non-empty list");
      const size_t index = std::min(size_t(uniforms(field)[0] * list.size()), list.size() - 1);
      return list[index];
    }
    return n;
  }

  double scalar_number(const YAML::Node& n, const std::string& field) const {
    double v;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, field, "expected a number");
    return v;
  }

  double draw_number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) return scalar_number(n, field);
    if (n.size() != 1) fail(n, field, "a distribution has exactly one of uniform, normal, choice");
    const auto kv = *n.begin();
    if (!kv.first.IsScalar()) fail(kv.first, field, "expected uniform, normal or choice as the key");
    const std::string kind = kv.first.Scalar();
    const YAML::Node args = kv.second;
    const auto u = uniforms(field);
    if (kind == "choice") {
      if (!args.IsSequence() || args.size() == 0) fail(n, field, "choice needs a non-empty list");
      const size_t index = std::min(size_t(u[0] * args.size()), args.size() - 1);
      return scalar_number(args[index], field);
    }
    if (!args.IsSequence() || args.size() != 2)
      fail(n, field, kind + " takes a list of two numbers");
    const double a = scalar_number(args[0], field), b = scalar_number(args[1], field);
    if (kind == "uniform") {
      if (b < a) fail(n, field, "uniform needs lo <= hi");
      return a + (b - a) * u[0];
    }
    if (kind == "normal") {
      if (b < 0) fail(n, field, "normal needs a standard deviation >= 0");
      // Box-Muller on two independent uniforms; u[0] is in [0, 1), so use 1 - u.
      const double g = std::sqrt(-2.0 * std::log(1.0 - u[0])) * std::cos(2.0 * M_PI * u[1]);
      return a + b * g;
    }
    fail(n, field, "unknown distribution '" + kind + "' (uniform, normal or choice)");
  }

  YAML::Node node_;
  std::string path_;
  std::string file_;
  YAML::Node resolved_;
  uint64_t seed_;
  uint32_t sequence_;
  std::set<std::string> used_;
};

// Paths inside a scene (ground images) are relative to the scene file.
std::string relative_to(const std::string& file, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(file).parent_path() / path).lexically_normal().string();
}

render::SceneDescription parse(const YAML::Node& root, const std::string& file, uint64_t seed,
                               uint32_t sequence, YAML::Node resolved) {
  using namespace render;
  SceneDescription d;
  Section top(root, "", file, resolved, seed, sequence);
  top.get("seed");  // consumed by the caller
  resolved["seed"] = seed;
  d.seed = seed;
  d.name = top.text("name", std::filesystem::path(file).stem().string());

  {
    Section s = top.child("camera");
    d.camera.width = s.integer("width", d.camera.width, 16, 8192);
    d.camera.height = s.integer("height", d.camera.height, 16, 8192);
    d.camera.fov_deg = s.number("fov_deg", d.camera.fov_deg, 1.0, 170.0);
    d.camera.fov_axis = *parse_fov_axis(s.option("fov_axis", "diagonal", {"diagonal", "horizontal", "vertical"}));
    Section k = s.child("distortion");
    d.camera.distortion.k1 = k.number("k1", d.camera.distortion.k1, -1.0, 1.0);
    d.camera.distortion.k2 = k.number("k2", d.camera.distortion.k2, -1.0, 1.0);
    d.camera.distortion.p1 = k.number("p1", d.camera.distortion.p1, -0.1, 0.1);
    d.camera.distortion.p2 = k.number("p2", d.camera.distortion.p2, -0.1, 0.1);
    k.reject_unused();
    s.reject_unused();
  }
  {
    Section s = top.child("trajectory");
    Trajectory& t = d.trajectory;
    t.start_altitude_m = s.number("start_altitude_m", t.start_altitude_m, 0.2, 1000.0);
    t.end_altitude_m = s.number("end_altitude_m", t.end_altitude_m, 0.2, 1000.0);
    if (t.end_altitude_m > t.start_altitude_m)
      s.fail(s.raw("end_altitude_m"), s.key_path("end_altitude_m"),
             "must not exceed start_altitude_m (" + std::to_string(t.start_altitude_m) + ")");
    t.descent_speed_mps = s.number("descent_speed_mps", t.descent_speed_mps, 0.01, 50.0);
    t.fps = s.number("fps", t.fps, 0.1, 1000.0);
    t.offset_start_m = s.vector<2>("offset_start_m", t.offset_start_m, -500.0, 500.0);
    t.offset_end_m = s.vector<2>("offset_end_m", t.offset_end_m, -500.0, 500.0);
    t.velocity_mps = s.vector<2>("velocity_mps", t.velocity_mps, -30.0, 30.0);
    t.yaw_deg = s.number("yaw_deg", t.yaw_deg, -3600.0, 3600.0);
    t.gimbal_pitch_deg = s.number("gimbal_pitch_deg", t.gimbal_pitch_deg, -30.0, 30.0);
    t.gimbal_roll_deg = s.number("gimbal_roll_deg", t.gimbal_roll_deg, -30.0, 30.0);
    s.reject_unused();
  }
  {
    Section s = top.child("marker");
    MarkerPlacement& m = d.marker;
    m.enabled = s.boolean("enabled", m.enabled);
    m.x_m = s.number("x_m", m.x_m, -1000.0, 1000.0);
    m.y_m = s.number("y_m", m.y_m, -1000.0, 1000.0);
    m.yaw_deg = s.number("yaw_deg", m.yaw_deg, -3600.0, 3600.0);
    m.size_m = s.number("size_m", m.size_m, 0.05, 20.0);
    const std::string type = s.option("type", "landing", {"landing", "apriltag", "aruco"});
    m.type = type == "landing" ? MarkerType::kLanding : type == "apriltag" ? MarkerType::kAprilTag : MarkerType::kAruco;
    m.tag_id = s.integer("tag_id", m.tag_id, 0, 586);
    if (m.type != MarkerType::kLanding) {
      try {
        m.tag = make_tag_grid(type, m.tag_id);
      } catch (const std::invalid_argument& e) {
        s.fail(s.node(), s.key_path("tag_id"), e.what());
      }
    }
    s.reject_unused();
  }
  {
    Section s = top.child("ground");
    GroundSpec& g = d.ground;
    g.shape = s.option("shape", "plane", {"plane", "heightfield"}) == "plane" ? GroundShape::kPlane
                                                                              : GroundShape::kHeightField;
    g.extent_m = s.number("extent_m", g.extent_m, 10.0, 100000.0);
    const std::string family = s.option(
        "texture", ground_family_name(g.texture.family), {"grass", "asphalt", "concrete", "soil", "gravel", "uniform", "image"});
    g.texture.family = *parse_ground_family(family);
    g.texture.scale = s.number("texture_scale", g.texture.scale, 0.01, 100.0);
    g.texture.uniform_albedo = s.vector<3>("albedo", g.texture.uniform_albedo, 0.0, 1.0);
    const YAML::Node image_node = s.raw("image");
    g.texture.image_path = relative_to(file, s.text("image", ""));
    g.texture.image_metres_per_pixel = s.number("image_m_per_px", g.texture.image_metres_per_pixel, 1e-5, 10.0);
    if (g.texture.family == GroundFamily::kImage) {
      if (g.texture.image_path.empty())
        s.fail(s.node(), s.key_path("image"), "texture 'image' needs an image file");
      if (!std::filesystem::is_regular_file(g.texture.image_path))
        s.fail(image_node, s.key_path("image"), "no such file: " + g.texture.image_path);
    }
    Section h = s.child("heightfield");
    g.heightfield_extent_m = h.number("extent_m", g.heightfield_extent_m, 4.0, 5000.0);
    g.heightfield_cell_m = h.number("cell_m", g.heightfield_cell_m, 0.05, 50.0);
    if (g.heightfield_extent_m / g.heightfield_cell_m > 4096)
      h.fail(h.node(), h.key_path("cell_m"), "more than 4096 cells per side");
    g.heightfield_amplitude_m = h.number("amplitude_m", g.heightfield_amplitude_m, 0.0, 50.0);
    g.heightfield_wavelength_m = h.number("wavelength_m", g.heightfield_wavelength_m, 0.1, 1000.0);
    g.flat_radius_m = h.number("flat_radius_m", g.flat_radius_m, 0.0, 100.0);
    h.reject_unused();
    s.reject_unused();
  }
  {
    const YAML::Node list = top.get("boxes");
    YAML::Node out(YAML::NodeType::Sequence);
    if (list && !list.IsNull()) {
      if (!list.IsSequence()) top.fail(list, "boxes", "expected a list of boxes");
      // Each box is Embree geometry and a shadow caster: 20,000 took 3.9 s
      // and 490 MB to build, 198,000 over 60 s and 3.5 GB.
      if (list.size() > kMaxBoxes)
        top.fail(list, "boxes",
                 std::to_string(list.size()) + " boxes; at most " + std::to_string(kMaxBoxes) + " are allowed");
      for (size_t i = 0; i < list.size(); ++i) {
        YAML::Node item_resolved(YAML::NodeType::Map);
        Section b(list[i], "boxes[" + std::to_string(i) + "]", file, item_resolved, seed, sequence);
        BoxObject box;
        box.centre_m.x() = b.number("x_m", box.centre_m.x(), -1000.0, 1000.0);
        box.centre_m.y() = b.number("y_m", box.centre_m.y(), -1000.0, 1000.0);
        box.size_m = b.vector<3>("size_m", box.size_m, 0.001, 100.0);
        box.yaw_deg = b.number("yaw_deg", box.yaw_deg, -3600.0, 3600.0);
        box.albedo = b.vector<3>("albedo", box.albedo, 0.0, 1.0);
        b.reject_unused();
        d.boxes.push_back(box);
        out.push_back(item_resolved);
      }
    }
    resolved["boxes"] = out;
  }
  d.drone_shadow = top.boolean("drone_shadow", d.drone_shadow);
  {
    const YAML::Node list = top.get("decals");
    YAML::Node out(YAML::NodeType::Sequence);
    if (list && !list.IsNull()) {
      if (!list.IsSequence()) top.fail(list, "decals", "expected a list of decals");
      if (list.size() > kMaxDecals)
        top.fail(list, "decals",
                 std::to_string(list.size()) + " decals; at most " + std::to_string(kMaxDecals) + " are allowed");
      for (size_t i = 0; i < list.size(); ++i) {
        YAML::Node item_resolved(YAML::NodeType::Map);
        Section c(list[i], "decals[" + std::to_string(i) + "]", file, item_resolved, seed, sequence);
        Decal decal;
        const std::string kind = c.option("kind", "disc", {"disc", "ring", "decoy"});
        decal.kind = kind == "disc" ? DecalKind::kDisc : kind == "ring" ? DecalKind::kRing : DecalKind::kDecoy;
        decal.centre_m.x() = c.number("x_m", decal.centre_m.x(), -1000.0, 1000.0);
        decal.centre_m.y() = c.number("y_m", decal.centre_m.y(), -1000.0, 1000.0);
        decal.radius_m = c.number("radius_m", decal.radius_m, 0.01, 20.0);
        decal.inner_ratio = c.number("inner_ratio", decal.inner_ratio, 0.0, 0.99);
        decal.yaw_deg = c.number("yaw_deg", decal.yaw_deg, -3600.0, 3600.0);
        decal.albedo = c.number("albedo", decal.albedo, 0.0, 1.0);
        c.reject_unused();
        d.decals.push_back(decal);
        out.push_back(item_resolved);
      }
    }
    resolved["decals"] = out;
  }
  {
    // Randomised clutter, expanded here into explicit boxes and decals (the
    // resolved scene lists them, so that it reloads to the same scene).
    Section s = top.child("distractors");
    const int discs = s.integer("discs", 0, 0, 100), rings = s.integer("rings", 0, 0, 100);
    const int decoys = s.integer("decoys", 0, 0, 100), poles = s.integer("poles", 0, 0, 100);
    const int lines = s.integer("paint_lines", 0, 0, 100), covers = s.integer("covers", 0, 0, 10);
    const double area = s.number("area_radius_m", 15.0, 1.0, 500.0);
    const double clearance = s.number("clearance_m", 1.2, 0.0, 100.0);
    if (clearance >= area) s.fail(s.raw("clearance_m"), s.key_path("clearance_m"), "must be less than area_radius_m");
    s.reject_unused();
    auto u = [&](const std::string& what, int i) { return s.uniform_for("distractors." + what + "." + std::to_string(i)); };
    // A point of the annulus clearance..area around the marker, uniform in area.
    auto place = [&](const std::string& what, int i) {
      const double r = std::sqrt(clearance * clearance + (area * area - clearance * clearance) * u(what + ".r", i));
      const double a = 2.0 * M_PI * u(what + ".a", i);
      return Eigen::Vector2d(d.marker.x_m + r * std::cos(a), d.marker.y_m + r * std::sin(a));
    };
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    YAML::Node boxes_out = resolved["boxes"], decals_out = resolved["decals"];
    auto record_decal = [&](const Decal& c, const char* kind) {
      d.decals.push_back(c);
      YAML::Node n(YAML::NodeType::Map);
      n["kind"] = kind;
      n["x_m"] = c.centre_m.x();
      n["y_m"] = c.centre_m.y();
      n["radius_m"] = c.radius_m;
      n["inner_ratio"] = c.inner_ratio;
      n["yaw_deg"] = c.yaw_deg;
      n["albedo"] = c.albedo;
      decals_out.push_back(n);
    };
    auto record_box = [&](const BoxObject& b) {
      d.boxes.push_back(b);
      YAML::Node n(YAML::NodeType::Map);
      n["x_m"] = b.centre_m.x();
      n["y_m"] = b.centre_m.y();
      YAML::Node size(YAML::NodeType::Sequence), albedo(YAML::NodeType::Sequence);
      for (int k = 0; k < 3; ++k) {
        size.push_back(b.size_m[k]);
        albedo.push_back(b.albedo[k]);
      }
      size.SetStyle(YAML::EmitterStyle::Flow);
      albedo.SetStyle(YAML::EmitterStyle::Flow);
      n["size_m"] = size;
      n["yaw_deg"] = b.yaw_deg;
      n["albedo"] = albedo;
      boxes_out.push_back(n);
    };
    for (int i = 0; i < discs; ++i) {
      Decal c;
      c.centre_m = place("disc", i);
      c.radius_m = lerp(0.3, 0.8, u("disc.size", i));
      record_decal(c, "disc");
    }
    for (int i = 0; i < rings; ++i) {
      Decal c;
      c.kind = DecalKind::kRing;
      c.centre_m = place("ring", i);
      c.radius_m = lerp(0.4, 0.8, u("ring.size", i));
      c.inner_ratio = lerp(0.5, 0.75, u("ring.inner", i));
      record_decal(c, "ring");
    }
    for (int i = 0; i < decoys; ++i) {
      Decal c;
      c.kind = DecalKind::kDecoy;
      c.centre_m = place("decoy", i);
      c.radius_m = 0.5 * d.marker.size_m;
      c.yaw_deg = 360.0 * u("decoy.yaw", i);
      record_decal(c, "decoy");
    }
    for (int i = 0; i < poles; ++i) {
      BoxObject b;
      b.centre_m = place("pole", i);
      const double side = lerp(0.12, 0.2, u("pole.side", i));
      b.size_m = Eigen::Vector3d(side, side, lerp(2.0, 5.0, u("pole.height", i)));
      b.albedo = Eigen::Vector3d(0.4, 0.4, 0.42);
      record_box(b);
    }
    for (int i = 0; i < lines; ++i) {
      BoxObject b;
      b.centre_m = place("line", i);
      b.size_m = Eigen::Vector3d(lerp(3.0, 10.0, u("line.length", i)), lerp(0.1, 0.15, u("line.width", i)), 0.002);
      b.yaw_deg = 180.0 * u("line.yaw", i);
      b.albedo = Eigen::Vector3d(0.8, 0.8, 0.75);
      record_box(b);
    }
    for (int i = 0; i < covers; ++i) {
      // An object lying across the sheet's edge: it hides part of the marker.
      BoxObject b;
      const double r = lerp(0.45, 0.7, u("cover.r", i)) * d.marker.size_m, a = 2.0 * M_PI * u("cover.a", i);
      b.centre_m = Eigen::Vector2d(d.marker.x_m + r * std::cos(a), d.marker.y_m + r * std::sin(a));
      b.size_m = Eigen::Vector3d(lerp(0.3, 0.6, u("cover.x", i)), lerp(0.3, 0.6, u("cover.y", i)), lerp(0.1, 0.3, u("cover.z", i)));
      b.yaw_deg = 90.0 * u("cover.yaw", i);
      b.albedo = Eigen::Vector3d(0.35, 0.25, 0.15);
      record_box(b);
    }
    resolved.remove("distractors");
  }
  {
    Section s = top.child("lighting");
    LightingSpec& l = d.lighting;
    const YAML::Node tod_node = s.raw("time_of_day");
    const std::string tod = s.option("time_of_day", "afternoon", {"morning", "afternoon", "evening"});
    const std::string preset_clock = tod == "morning" ? "10:00" : tod == "evening" ? "18:00" : "14:00";
    if (tod_node && s.has("local_time"))
      s.fail(s.raw("local_time"), s.key_path("local_time"), "give time_of_day or local_time, not both");
    const std::string clock = s.text("local_time", preset_clock);
    // The resolved scene keeps the clock time only, so that it reloads.
    s.resolved().remove("time_of_day");
    if (std::string e = parse_clock(clock, l.time.hours); !e.empty())
      s.fail(s.raw("local_time"), s.key_path("local_time"), e);
    const std::string date = s.text("date", "2017-09-20");
    if (std::string e = parse_date(date, l.time); !e.empty())
      s.fail(s.raw("date"), s.key_path("date"), e);
    l.time.utc_offset_h = s.number("utc_offset_h", l.time.utc_offset_h, -14.0, 14.0);
    l.latitude_deg = s.number("latitude_deg", l.latitude_deg, -90.0, 90.0);
    l.longitude_deg = s.number("longitude_deg", l.longitude_deg, -180.0, 180.0);
    l.turbidity = s.number("turbidity", l.turbidity, 1.7, 10.0);
    l.cloud_cover = s.number("cloud_cover", l.cloud_cover, 0.0, 1.0);
    l.shadows = s.boolean("shadows", l.shadows);
    s.reject_unused();
  }
  {
    Section s = top.child("wind");
    d.wind.mean_mps = s.number("mean_mps", d.wind.mean_mps, 0.0, 10.0);
    d.wind.direction_deg = s.number("direction_deg", d.wind.direction_deg, -3600.0, 3600.0);
    d.wind.gust_mps = s.number("gust_mps", d.wind.gust_mps, -1.0, 10.0);
    d.wind.gimbal_stabilization = s.number("gimbal_stabilization", d.wind.gimbal_stabilization, 0.0, 1.0);
    s.reject_unused();
  }
  {
    Section s = top.child("exposure");
    const std::string mode = s.option("mode", "key", {"key", "auto", "manual"});
    d.exposure.mode = mode == "key" ? ExposureMode::kKey : mode == "auto" ? ExposureMode::kAuto : ExposureMode::kManual;
    d.exposure.aperture_f = s.number("aperture_f", d.exposure.aperture_f, 1.0, 22.0);
    d.exposure.shutter_s = s.number("shutter_s", d.exposure.shutter_s, 0.0, 8.0);
    if (d.exposure.mode == ExposureMode::kManual && d.exposure.shutter_s < 1.0 / 8000.0)
      s.fail(s.raw("shutter_s"), s.key_path("shutter_s"), "manual exposure needs a shutter of 1/8000 s to 8 s");
    d.exposure.iso = s.number("iso", d.exposure.iso, 100.0, 3200.0);
    d.exposure.rolling_shutter_s = s.number("rolling_shutter_s", d.exposure.rolling_shutter_s, 0.0, 0.1);
    d.exposure.max_shutter_s = s.number("max_shutter_s", d.exposure.max_shutter_s, 1.0 / 8000.0, 8.0);
    d.exposure.ae_time_constant_s = s.number("ae_time_constant_s", d.exposure.ae_time_constant_s, 0.001, 10.0);
    d.exposure.ae_initial_error_ev = s.number("ae_initial_error_ev", d.exposure.ae_initial_error_ev, -5.0, 5.0);
    d.exposure.vignetting = s.number("vignetting", d.exposure.vignetting, 0.0, 1.0);
    s.reject_unused();
  }
  {
    Section s = top.child("atmosphere");
    d.atmosphere.fog_visibility_m = s.number("fog_visibility_m", d.atmosphere.fog_visibility_m, 0.0, 1e6);
    if (d.atmosphere.fog_visibility_m > 0.0 && d.atmosphere.fog_visibility_m < 10.0)
      s.fail(s.raw("fog_visibility_m"), s.key_path("fog_visibility_m"), "must be 0 (no fog) or at least 10 m");
    s.reject_unused();
  }
  {
    Section s = top.child("sensor");
    d.sensor.noise = s.boolean("noise", d.sensor.noise);
    d.sensor.iso = s.number("iso", d.sensor.iso, 100.0, 3200.0);
    d.sensor.full_well_e = s.number("full_well_e", d.sensor.full_well_e, 100.0, 1e6);
    d.sensor.read_noise_e = s.number("read_noise_e", d.sensor.read_noise_e, 0.0, 100.0);
    s.reject_unused();
  }
  {
    Section s = top.child("render");
    RenderSettings& r = d.render;
    r.samples_per_pixel = s.integer("samples_per_pixel", r.samples_per_pixel, 1, 1024);
    r.filter_radius_px = s.number("filter_radius_px", r.filter_radius_px, 0.0, 4.0);
    r.tile_size_px = s.integer("tile_size_px", r.tile_size_px, 4, 512);
    if (r.tile_size_px % 4 != 0)
      s.fail(s.raw("tile_size_px"), s.key_path("tile_size_px"), "must be a multiple of 4");
    r.exposure_key = s.number("exposure_key", r.exposure_key, 0.01, 10.0);
    r.exposure_ev = s.number("exposure_ev", r.exposure_ev, -10.0, 10.0);
    r.white_balance = s.option("white_balance", "auto", {"auto", "daylight"}) == "auto"
                          ? WhiteBalance::kAuto
                          : WhiteBalance::kDaylight;
    s.reject_unused();
  }
  {
    Section s = top.child("output");
    d.output.format = s.option("format", "jpg", {"png", "jpg"}) == "png" ? ImageFormat::kPng
                                                                        : ImageFormat::kJpeg;
    d.output.jpeg_quality = s.integer("jpeg_quality", d.output.jpeg_quality, 1, 100);
    s.reject_unused();
  }
  top.reject_unused();
  return d;
}

LoadedScene load(const YAML::Node& root, const std::string& name, const LoadOptions& options) {
  if (root && !root.IsNull() && !root.IsMap())
    throw SceneError(name + ":1:1: expected a mapping of sections at the top level");
  uint64_t seed = 1;
  if (root && root.IsMap() && root["seed"]) {
    const YAML::Node n = root["seed"];
    uint64_t v;
    if (!n.IsScalar() || !YAML::convert<uint64_t>::decode(n, v))
      throw SceneError(name + ":" + std::to_string(n.Mark().line + 1) + ":" +
                       std::to_string(n.Mark().column + 1) + ": seed: expected a non-negative integer");
    seed = v;
  }
  if (options.seed) seed = *options.seed;
  YAML::Node resolved(YAML::NodeType::Map);
  LoadedScene out;
  out.description = parse(root, name, seed, options.sequence, resolved);
  out.source_path = name;
  YAML::Emitter emitter;
  emitter << resolved;
  out.resolved_yaml = std::string("# Resolved scene: every field with the value used.\n") +
                      emitter.c_str() + "\n";
  return out;
}

}  // namespace

LoadedScene load_scene_text(const std::string& yaml, const std::string& source_name,
                            const LoadOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw SceneError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  return load(root, source_name, options);
}

LoadedScene load_scene_file(const std::string& path, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  return load_scene_text(text.str(), path, options);
}

}  // namespace ldy::scenes
