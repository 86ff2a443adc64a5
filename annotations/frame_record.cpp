#include "annotations/frame_record.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "annotations/atomic_file.h"

namespace ldy::annotations {

using nlohmann::json;

namespace {

template <typename T>
void put(json& j, const char* key, const std::optional<T>& value) {
  j[key] = value ? json(*value) : json(nullptr);
}

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& what) {
  throw std::runtime_error(where + ": field '" + field + "': " + what);
}

double number(const json& j, const std::string& where, const std::string& field) {
  if (!j.is_number()) fail(where, field, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  // 1e309 parses as infinity; every field here is a finite measurement.
  if (!std::isfinite(v)) fail(where, field, "not a finite number");
  return v;
}

template <size_t N>
std::optional<std::array<double, N>> optional_array(const json& obj, const char* key,
                                                    const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  if (!it->is_array() || it->size() != N)
    fail(where, key, "expected an array of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = number((*it)[i], where, key);
  return out;
}

std::optional<double> optional_number(const json& obj, const char* key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  return number(*it, where, key);
}

std::optional<int> optional_int(const json& obj, const char* key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  if (!it->is_number_integer()) fail(where, key, "expected an integer");
  return it->get<int>();
}

}  // namespace

json to_json(const TrackRecord& r) {
  json timing = {{"read", r.timing_ms.read},       {"preprocess", r.timing_ms.preprocess},
                 {"detect", r.timing_ms.detect},   {"profile", r.timing_ms.profile},
                 {"kalman", r.timing_ms.kalman},   {"track", r.timing_ms.track}};
  if (r.timing_ms.modelled) timing["modelled"] = *r.timing_ms.modelled;
  json j = {{"image", r.image},
            {"frame", r.frame},
            {"time_s", r.time_s},
            {"direction_confidence", r.direction_confidence},
            {"confidence", r.confidence},
            {"state", r.state},
            {"method", r.method},
            {"full_frame", r.full_frame},
            {"refined", r.refined},
            {"direction_measured", r.direction_measured},
            {"direction_gated", r.direction_gated},
            {"timing_ms", timing}};
  put(j, "center_px", r.center_px);
  put(j, "direction_deg", r.direction_deg);
  put(j, "bbox_px", r.bbox_px);
  if (r.sequence) j["sequence"] = *r.sequence;
  return j;
}

json to_json(const FrameRecord& r) {
  json j;
  j["image"] = r.image;
  j["frame"] = r.frame;
  j["time_s"] = r.time_s;
  put(j, "center_px", r.center_px);
  put(j, "direction_deg", r.direction_deg);
  put(j, "bbox_px", r.bbox_px);
  j["visible_fraction"] = r.visible_fraction;
  if (r.bbox_unclipped_px) j["bbox_unclipped_px"] = *r.bbox_unclipped_px;
  if (r.marker_width_px) j["marker_width_px"] = *r.marker_width_px;
  if (r.altitude_m) j["altitude_m"] = *r.altitude_m;
  if (r.cam_from_world) j["cam_from_world"] = *r.cam_from_world;
  if (r.intrinsics) j["intrinsics"] = *r.intrinsics;
  if (r.sun_elevation_deg) j["sun_elevation_deg"] = *r.sun_elevation_deg;
  if (r.sun_azimuth_deg) j["sun_azimuth_deg"] = *r.sun_azimuth_deg;
  if (r.image_width) j["image_width"] = *r.image_width;
  if (r.image_height) j["image_height"] = *r.image_height;
  if (r.sequence) j["sequence"] = *r.sequence;
  if (!r.conditions.is_null()) j["conditions"] = r.conditions;
  return j;
}

FrameRecord from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw std::runtime_error(where + ": expected a JSON object");
  FrameRecord r;
  auto image = j.find("image");
  if (image == j.end() || !image->is_string()) fail(where, "image", "missing or not a string");
  r.image = image->get<std::string>();
  if (auto f = optional_int(j, "frame", where)) r.frame = *f;
  if (auto t = optional_number(j, "time_s", where)) r.time_s = *t;
  r.center_px = optional_array<2>(j, "center_px", where);
  r.direction_deg = optional_number(j, "direction_deg", where);
  // An angle in degrees, either convention ([0, 360) or (-180, 180]); 1e300
  // used to be taken as a 0 deg error.
  if (r.direction_deg && std::abs(*r.direction_deg) > 360.0)
    fail(where, "direction_deg", std::to_string(*r.direction_deg) + " is not an angle in degrees (-360 to 360)");
  r.bbox_px = optional_array<4>(j, "bbox_px", where);
  if (auto v = optional_number(j, "visible_fraction", where)) {
    if (*v < 0.0 || *v > 1.0) fail(where, "visible_fraction", "must lie in [0, 1]");
    r.visible_fraction = *v;
  }
  if (r.bbox_px && ((*r.bbox_px)[2] < (*r.bbox_px)[0] || (*r.bbox_px)[3] < (*r.bbox_px)[1]))
    fail(where, "bbox_px", "xmax < xmin or ymax < ymin");
  r.bbox_unclipped_px = optional_array<4>(j, "bbox_unclipped_px", where);
  r.marker_width_px = optional_number(j, "marker_width_px", where);
  r.altitude_m = optional_number(j, "altitude_m", where);
  r.cam_from_world = optional_array<12>(j, "cam_from_world", where);
  r.intrinsics = optional_array<4>(j, "intrinsics", where);
  r.sun_elevation_deg = optional_number(j, "sun_elevation_deg", where);
  r.sun_azimuth_deg = optional_number(j, "sun_azimuth_deg", where);
  r.image_width = optional_int(j, "image_width", where);
  r.image_height = optional_int(j, "image_height", where);
  if (auto it = j.find("sequence"); it != j.end() && !it->is_null()) {
    if (!it->is_string()) fail(where, "sequence", "expected a string");
    r.sequence = it->get<std::string>();
  }
  if (auto it = j.find("conditions"); it != j.end() && !it->is_null()) {
    if (!it->is_object()) fail(where, "conditions", "expected an object");
    r.conditions = *it;
  }
  return r;
}

std::vector<FrameRecord> read_records(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<FrameRecord> records;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e309
      throw std::runtime_error(where + ": not valid JSON: " + e.what());
    }
    records.push_back(from_json(j, where));
  }
  return records;
}

void write_records(const std::string& path, const std::vector<FrameRecord>& records) {
  std::ostringstream out;
  for (const auto& r : records) out << to_json(r).dump() << '\n';
  write_text_atomically(path, out.str());
}

}  // namespace ldy::annotations
