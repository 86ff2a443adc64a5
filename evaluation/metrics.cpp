#include "evaluation/metrics.h"

#include "tracker/yolo_decode.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace ldy::evaluation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

const std::vector<double>& iou_thresholds() {
  static const std::vector<double> t = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  return t;
}

size_t threshold_index(double iou) {
  const auto& t = iou_thresholds();
  for (size_t k = 0; k < t.size(); ++k)
    if (std::abs(t[k] - iou) < 1e-9) return k;
  throw std::invalid_argument("IoU " + std::to_string(iou) + " is not one of the thresholds 0.1, 0.2, ..., 0.9");
}

bool is_match(double iou, double threshold) { return iou >= threshold; }

double wrapped_angle_difference_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

double stddev_of(const std::vector<double>& v) {
  if (v.size() < 2) return v.empty() ? kNaN : 0.0;
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<Prediction> read_predictions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the predictions");
  std::vector<Prediction> predictions;
  std::set<std::string> seen;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e309
      throw std::runtime_error(where + ": not valid JSON (" + std::string(e.what()).substr(0, 80) + ")");
    }
    Prediction p;
    p.record = annotations::from_json(j, where);
    if (!seen.insert(p.record.image).second)
      throw std::runtime_error(where + ": field 'image': '" + p.record.image + "' appears twice");
    if (auto t = j.find("timing_ms"); t != j.end() && t->is_object()) {
      double ms = 0.0;
      bool any = false;
      for (const char* key : {"read", "track"})
        if (auto v = t->find(key); v != t->end()) {
          if (!v->is_number()) throw std::runtime_error(where + ": field 'timing_ms." + key + "': not a number");
          ms += v->get<double>();
          any = true;
        }
      if (any) p.frame_ms = ms;
    }
    if (auto m = j.find("method"); m != j.end() && m->is_string()) p.method = m->get<std::string>();
    predictions.push_back(std::move(p));
  }
  return predictions;
}

GroupMetrics::GroupMetrics() {
  const size_t thresholds = iou_thresholds().size();
  true_positives.assign(thresholds, 0), false_positives.assign(thresholds, 0), false_negatives.assign(thresholds, 0);
  for (const auto& [lo, hi] : width_bands()) {
    WidthBand band;
    band.min_px = lo, band.max_px = hi;
    bands.push_back(band);
  }
}

void GroupMetrics::add(const annotations::FrameRecord& t, const FrameOutput* p, std::optional<double> ms) {
  const bool visible = t.bbox_px.has_value() && t.visible_fraction > 0.0;
  const bool has_box = p && p->bbox_px;
  const double overlap = has_box && visible ? tracker::box_iou(*p->bbox_px, *t.bbox_px) : 0.0;
  ++frames;
  if (ms) frame_ms.push_back(*ms);
  const std::vector<double>& thresholds = iou_thresholds();
  for (size_t k = 0; k < thresholds.size(); ++k) {
    if (!visible) {
      if (has_box) ++false_positives[k];
    } else if (!has_box) {
      ++false_negatives[k];
    } else if (is_match(overlap, thresholds[k])) {
      ++true_positives[k];
    } else {
      ++false_positives[k];  // the box is wrong, and the marker is missed
      ++false_negatives[k];
    }
  }
  if (!visible) {
    if (has_box) ++outputs_without_marker;
    return;
  }
  ++marker_frames;
  if (t.altitude_m) found_by_altitude.emplace_back(*t.altitude_m, has_box && is_match(overlap, 0.5));
  WidthBand* band = nullptr;
  if (t.marker_width_px)
    for (WidthBand& b : bands)
      if (*t.marker_width_px >= b.min_px && *t.marker_width_px < b.max_px) band = &b;
  if (p && p->center_px && t.center_px) {
    const double e = std::hypot((*p->center_px)[0] - (*t.center_px)[0], (*p->center_px)[1] - (*t.center_px)[1]);
    center_errors_px.push_back(e);
    center_error_altitudes_m.push_back(t.altitude_m.value_or(kNaN));
    if (band) band->center_errors_px.push_back(e);
  }
  if (p && p->center_px && t.direction_deg) {
    ++direction_asked;
    if (band) ++band->direction_asked;
    if (p->direction_deg) {
      const double e = wrapped_angle_difference_deg(*p->direction_deg, *t.direction_deg);
      direction_errors_deg.push_back(e);
      if (band) band->direction_errors_deg.push_back(e);
    }
  }
}

void GroupMetrics::merge(const GroupMetrics& o) {
  auto append = [](auto& into, const auto& more) { into.insert(into.end(), more.begin(), more.end()); };
  frames += o.frames;
  marker_frames += o.marker_frames;
  outputs_without_marker += o.outputs_without_marker;
  for (size_t k = 0; k < true_positives.size(); ++k) {
    true_positives[k] += o.true_positives[k];
    false_positives[k] += o.false_positives[k];
    false_negatives[k] += o.false_negatives[k];
  }
  append(center_errors_px, o.center_errors_px);
  append(center_error_altitudes_m, o.center_error_altitudes_m);
  append(direction_errors_deg, o.direction_errors_deg);
  direction_asked += o.direction_asked;
  append(frame_ms, o.frame_ms);
  append(found_by_altitude, o.found_by_altitude);
  for (size_t b = 0; b < bands.size(); ++b) {
    append(bands[b].center_errors_px, o.bands[b].center_errors_px);
    append(bands[b].direction_errors_deg, o.bands[b].direction_errors_deg);
    bands[b].direction_asked += o.bands[b].direction_asked;
  }
}

double GroupMetrics::precision(size_t t) const {
  const int d = true_positives[t] + false_positives[t];
  return d ? static_cast<double>(true_positives[t]) / d : kNaN;
}

double GroupMetrics::recall(size_t t) const {
  const int d = true_positives[t] + false_negatives[t];
  return d ? static_cast<double>(true_positives[t]) / d : kNaN;
}

double GroupMetrics::direction_unknown_share() const {
  return direction_asked ? 1.0 - static_cast<double>(direction_errors_deg.size()) / direction_asked : kNaN;
}

nlohmann::json GroupMetrics::to_json() const {
  auto bands_json = [this] {
    nlohmann::json all = nlohmann::json::array();
    for (const WidthBand& b : bands)
      all.push_back({{"band_px", b.name()},
                     {"cle_px",
                      {{"count", b.center_errors_px.size()},
                       {"mean", number_or_null(mean_of(b.center_errors_px))},
                       {"median", number_or_null(median_of(b.center_errors_px))}}},
                     {"pde_deg",
                      {{"count", b.direction_errors_deg.size()},
                       {"mean", number_or_null(mean_of(b.direction_errors_deg))},
                       {"median", number_or_null(median_of(b.direction_errors_deg))},
                       {"known_share", number_or_null(b.direction_known_share())},
                       {"above_20_deg", b.direction_errors_above(20.0)}}}});
    return all;
  };
  nlohmann::json pr = nlohmann::json::array();
  for (size_t t = 0; t < iou_thresholds().size(); ++t)
    pr.push_back({{"iou", iou_thresholds()[t]},
                  {"precision", number_or_null(precision(t))},
                  {"recall", number_or_null(recall(t))},
                  {"tp", true_positives[t]},
                  {"fp", false_positives[t]},
                  {"fn", false_negatives[t]}});
  const double fps = frame_ms.empty() ? kNaN : 1000.0 / mean_of(frame_ms);
  return {{"frames", frames},
          {"marker_frames", marker_frames},
          {"precision_recall", pr},
          {"cle_px",
           {{"count", center_errors_px.size()},
            {"mean", number_or_null(mean_of(center_errors_px))},
            {"std", number_or_null(stddev_of(center_errors_px))},
            {"median", number_or_null(median_of(center_errors_px))}}},
          {"pde_deg",
           {{"count", direction_errors_deg.size()},
            {"mean", number_or_null(mean_of(direction_errors_deg))},
            {"std", number_or_null(stddev_of(direction_errors_deg))},
            {"median", number_or_null(median_of(direction_errors_deg))},
            {"unknown_share", number_or_null(direction_unknown_share())}}},
          {"fps", number_or_null(fps)},
          {"by_marker_width", bands_json()}};
}

const std::vector<std::pair<double, double>>& width_bands() {
  static const std::vector<std::pair<double, double>> bands = {
      {0, 7}, {7, 20}, {20, 40}, {40, 80}, {80, 150}, {150, std::numeric_limits<double>::infinity()}};
  return bands;
}

std::string WidthBand::name() const {
  auto whole = [](double v) { return std::to_string(static_cast<int>(v)); };
  return std::isinf(max_px) ? whole(min_px) + "+" : whole(min_px) + "-" + whole(max_px);
}

double WidthBand::direction_known_share() const {
  return direction_asked ? static_cast<double>(direction_errors_deg.size()) / direction_asked : kNaN;
}

int WidthBand::direction_errors_above(double deg) const {
  return static_cast<int>(std::count_if(direction_errors_deg.begin(), direction_errors_deg.end(),
                                        [&](double e) { return e > deg; }));
}

std::vector<std::string> groups_of(const annotations::FrameRecord& truth) {
  std::string distance;
  if (truth.conditions.is_object() && truth.conditions.contains("distance") &&
      truth.conditions["distance"].is_string())
    distance = truth.conditions["distance"].get<std::string>();
  else
    distance = truth.altitude_m && *truth.altitude_m > 10.0 ? "far" : "close";
  std::vector<std::string> groups = {"all", distance};
  if (truth.conditions.is_object() && truth.conditions.contains("time_of_day") &&
      truth.conditions["time_of_day"].is_string())
    groups.push_back(truth.conditions["time_of_day"].get<std::string>() + "-" + distance);
  return groups;
}

MethodMetrics evaluate(const std::string& name, const std::vector<annotations::FrameRecord>& truth,
                       const std::vector<Prediction>& predictions, bool missing_as_miss,
                       const std::string& predictions_path) {
  std::unordered_map<std::string, const Prediction*> by_image;
  for (const Prediction& p : predictions) by_image[p.record.image] = &p;
  MethodMetrics metrics;
  metrics.name = name;
  for (const annotations::FrameRecord& t : truth) {
    const auto it = by_image.find(t.image);
    const Prediction* p = it == by_image.end() ? nullptr : it->second;
    if (!p) {
      if (!missing_as_miss)
        throw std::runtime_error(predictions_path + ": no line for image '" + t.image +
                                 "' of the ground truth (use --missing-as-miss to count such frames as misses)");
      ++metrics.missing_frames;
    }
    FrameOutput output;
    if (p) output = {p->record.center_px, p->record.direction_deg, p->record.bbox_px};
    for (const std::string& group : groups_of(t))
      metrics.groups[group].add(t, p ? &output : nullptr, p ? p->frame_ms : std::nullopt);
  }
  return metrics;
}

void TrackSummary::add(const annotations::FrameRecord* truth, const FrameOutput& output, double frame_ms,
                       bool was_skipped) {
  ++frames;
  total_ms += frame_ms;
  skipped += was_skipped ? 1 : 0;
  if (truth) scored.add(*truth, &output, std::nullopt);
}

void TrackSummary::merge(const TrackSummary& o) {
  scored.merge(o.scored);
  frames += o.frames;
  skipped += o.skipped;
  total_ms += o.total_ms;
}

double TrackSummary::recall() const { return scored.marker_frames ? scored.recall_at(0.5) : 0.0; }
double TrackSummary::mean_center_error_px() const { return mean_of(scored.center_errors_px); }
double TrackSummary::median_center_error_px() const { return median_of(scored.center_errors_px); }
double TrackSummary::mean_direction_error_deg() const { return mean_of(scored.direction_errors_deg); }
double TrackSummary::median_direction_error_deg() const { return median_of(scored.direction_errors_deg); }
double TrackSummary::direction_known_share() const {
  return scored.direction_asked ? static_cast<double>(scored.direction_errors_deg.size()) / scored.direction_asked
                                : 0.0;
}

}  // namespace ldy::evaluation
