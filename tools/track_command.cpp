#include "tools/track_command.h"

#include "tools/limits.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "annotations/atomic_file.h"
#include "tools/overlay_writer.h"
#include "annotations/frame_record.h"
#include "tracker/cost_model.h"
#include "tracker/frame_source.h"
#include "tracker/methods.h"
#include "tracker/overlay.h"
#include "tracker/realtime_clock.h"

namespace ldy::tools {

namespace fs = std::filesystem;

std::string default_model_path() {
  const char* relative = "models/lightdenseyolo.onnx";
  if (fs::exists(relative)) return relative;
  return std::string(LDY_SOURCE_DIR) + "/" + relative;
}

std::string truth_summary_text(const evaluation::TrackSummary& summary) {
  char text[512];
  std::snprintf(text, sizeof text, "recall (IoU >= 0.5) %.3f of %d marker frames; centre error mean %.2f px, median %.2f px; ",
                summary.recall(), summary.marker_frames(), summary.mean_center_error_px(),
                summary.median_center_error_px());
  std::string out = text;
  if (summary.direction_errors_deg().empty()) {
    out += "direction not measured on any frame; ";
  } else {
    std::snprintf(text, sizeof text, "direction error mean %.2f deg, median %.2f deg, known on %.0f %% of frames; ",
                  summary.mean_direction_error_deg(), summary.median_direction_error_deg(),
                  100.0 * summary.direction_known_share());
    out += text;
  }
  return out + std::to_string(summary.false_outputs()) + " false outputs";
}

void TrackOptions::check() const {
  const tracker::MethodInfo* info = tracker::find_method(method);
  if (!info) throw std::invalid_argument("--method must be one of " + tracker::method_names() + "; not '" + method + "'");
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("--threads must be from 1 to " + std::to_string(kMaxThreads));
  if (!(fps > 0.0 && fps <= 10000.0))  // NaN and inf fail too (inf made every time_s 0)
    throw std::invalid_argument("--fps must be a frame rate above 0 and at most 10000");
  if (!(slowdown > 0.0 && slowdown <= 1000.0)) throw std::invalid_argument("--slowdown must be in (0, 1000]");
  if (latency != "clock" && latency != "model")
    throw std::invalid_argument("--latency must be clock or model, not '" + latency + "'");
  if (latency == "model" && info->family != tracker::MethodFamily::kLdy)
    throw std::invalid_argument("--latency model: the cost model covers the ldy methods only, not " + method);
}

int run_track(const TrackOptions& options, evaluation::TrackSummary* summary_out) {
  try {
    options.check();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ldy track: error: %s\n", e.what());
    return 2;
  }
  try {
    const tracker::MethodInfo* method = tracker::find_method(options.method);
    const bool ldy_method = method->family == tracker::MethodFamily::kLdy;
    const bool latency_model = options.latency == "model";
    const tracker::TrackerCostTable cost_table;
    cv::setNumThreads(options.threads);
    auto source = tracker::open_frame_source(options.input, options.fps);
    if (method->family == tracker::MethodFamily::kBoxTracker && !source->has_truth())
      throw std::runtime_error("--method " + options.method + " starts from the first frame's ground-truth box: " +
                               options.input + " has no groundtruth.jsonl");
    tracker::MethodSettings settings;
    settings.model_path = options.model.empty() ? default_model_path() : options.model;
    settings.full_frame = options.full_frame;
    settings.tag_id = options.tag_id;
    settings.threads = options.threads;
    const std::unique_ptr<tracker::FrameTracker> frame_tracker = tracker::make_frame_tracker(options.method, settings);
    std::unique_ptr<OverlayWriter> overlay;
    if (!options.overlay.empty()) overlay = std::make_unique<OverlayWriter>(options.overlay, options.fps);

    std::string lines;
    evaluation::TrackSummary summary;
    tracker::RealtimeClock clock;
    auto read = [&](tracker::Frame& f, double& ms) {
      const auto start = std::chrono::steady_clock::now();
      const bool ok = source->next(f);
      ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      return ok;
    };
    // One frame of look-ahead: real time needs the next frame's arrival.
    tracker::Frame frame, next;
    double read_ms = 0.0, next_read_ms = 0.0;
    bool have = read(frame, read_ms);
    if (have) frame_tracker->prepare(frame.bgr.size());
    while (have) {
      const bool have_next = read(next, next_read_ms);
      const bool last_of_stream = !have_next || next.starts_sequence;
      if (frame.starts_sequence) clock.restart();
      const double next_arrival = last_of_stream ? std::numeric_limits<double>::infinity() : next.time_s;
      const bool skip = options.realtime && !clock.takes(frame.time_s, next_arrival);
      tracker::TrackResult r;
      if (!skip) {
        r = frame_tracker->track(frame);
        const double cost_ms = latency_model ? tracker::frame_cost_ms(cost_table, r.work) : r.times.total_ms;
        clock.processed(frame.time_s, options.slowdown * cost_ms / 1000.0);
      }
      annotations::TrackRecord line;
      line.image = frame.image;
      line.frame = frame.frame;
      line.time_s = frame.time_s;
      if (!frame.sequence.empty()) line.sequence = frame.sequence;
      line.center_px = r.center_px;
      line.direction_deg = r.direction_deg;
      line.direction_confidence = r.direction_confidence;
      line.bbox_px = r.bbox_px;
      line.confidence = r.confidence;
      line.state = skip ? std::string("skipped") : tracker::to_string(r.state);
      line.method = options.method + (options.full_frame && ldy_method ? "-full" : "");
      line.full_frame = r.used_full_frame;
      line.refined = r.refined;
      line.direction_measured = r.direction_measured;
      line.direction_gated = r.direction_gated;
      line.timing_ms = {read_ms, r.times.preprocess_ms, r.times.detect_ms, r.times.profile_ms, r.times.kalman_ms,
                        r.times.total_ms, std::nullopt};
      if (ldy_method && !skip) line.timing_ms.modelled = tracker::frame_cost_ms(cost_table, r.work);
      lines += annotations::to_json(line).dump() + "\n";
      summary.add(frame.truth, {r.center_px, r.direction_deg, r.bbox_px}, r.times.total_ms,
                  skip);
      if (overlay) {
        cv::Mat drawn = frame.bgr.clone();
        tracker::draw_overlay(drawn, r);
        overlay->write(drawn, frame.image);
      }
      if (!have_next) break;
      std::swap(frame, next);
      read_ms = next_read_ms;
    }
    if (overlay) overlay->finish();
    annotations::write_text_atomically(options.out, lines);
    if (!options.quiet) {
      std::printf("ldy track: %d frames of %s, %.1f frames/s (tracker only, %s)\n", summary.frames,
                  source->description().c_str(), summary.fps(), options.method.c_str());
      if (options.realtime)
        std::printf("ldy track: real time (%s latency, slowdown %g): %d of %d frames skipped (%.1f %%), each counted a miss\n",
                    latency_model ? "modelled" : "measured", options.slowdown, summary.skipped, summary.frames,
                    summary.frames ? 100.0 * summary.skipped / summary.frames : 0.0);
      if (source->has_truth()) std::printf("ldy track: %s\n", truth_summary_text(summary).c_str());
    }
    if (summary_out) *summary_out = summary;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy track: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ldy::tools
