#include "tracker/methods.h"

#include <chrono>
#include <stdexcept>

#include "tracker/baseline_trackers.h"
#include "tracker/detector.h"
#include "tracker/fiducial_detectors.h"

namespace ldy::tracker {

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> table = {
      {"ldy", MethodFamily::kLdy, "the pattern fit, Profile Checker v2 where it fails", true},
      {"ldy-pc2", MethodFamily::kLdy, "the paper's: Profile Checker v2 on boxes of 150 px and more only", false},
      {"ldy-pc1", MethodFamily::kLdy, "Profile Checker v1", true},
      {"ldy-nopc", MethodFamily::kLdy, "no refinement: box centres", true},
      {"kcf", MethodFamily::kBoxTracker, "OpenCV KCF", true},
      {"csrt", MethodFamily::kBoxTracker, "OpenCV CSRT", true},
      {"mil", MethodFamily::kBoxTracker, "OpenCV MIL", true},
      {"tld", MethodFamily::kBoxTracker, "OpenCV legacy TLD", true},
      {"medianflow", MethodFamily::kBoxTracker, "OpenCV legacy MedianFlow", true},
      {"atm", MethodFamily::kBoxTracker, "adaptive template matching", true},
      {"apriltag", MethodFamily::kFiducial, "AprilTag 36h11 (marker type apriltag)", true},
      {"aruco", MethodFamily::kFiducial, "ArUco DICT_4X4_50 (marker type aruco)", true},
  };
  return table;
}

const MethodInfo* find_method(const std::string& name) {
  for (const MethodInfo& m : methods())
    if (name == m.name) return &m;
  return nullptr;
}

std::string method_names() {
  std::string names;
  for (const MethodInfo& m : methods()) names += (names.empty() ? "" : ", ") + std::string(m.name);
  return names;
}

std::vector<std::string> stress_default_methods() {
  std::vector<std::string> names;
  for (const MethodInfo& m : methods())
    if (m.in_stress_default) names.push_back(m.name);
  return names;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

class LdyFrameTracker : public FrameTracker {
 public:
  LdyFrameTracker(const std::string& model_path, const TrackerOptions& options)
      : detector_(model_path), tracker_(detector_, options) {}
  void prepare(const cv::Size& frame_size) override { tracker_.prepare(frame_size); }
  TrackResult track(const Frame& frame) override {
    if (frame.starts_sequence) tracker_.reset();
    return tracker_.process(frame.bgr, frame.time_s);
  }
  bool reports_work() const override { return true; }

 private:
  Detector detector_;
  MarkerTracker tracker_;
};

// A box tracker starts on its sequence's first frame with a visible marker,
// from the true box; centre = box centre, direction unknown.
class BoxFrameTracker : public FrameTracker {
 public:
  explicit BoxFrameTracker(const std::string& name) : tracker_(make_box_tracker(name)) {}
  TrackResult track(const Frame& frame) override {
    TrackResult r;
    const auto start = std::chrono::steady_clock::now();
    if (frame.starts_sequence) started_ = false;
    if (!started_) {
      if (frame.truth && frame.truth->bbox_px && frame.truth->visible_fraction > 0.0) {
        tracker_->start(frame.bgr, *frame.truth->bbox_px);
        started_ = true;
        r.bbox_px = frame.truth->bbox_px;
      }
    } else {
      r.bbox_px = tracker_->update(frame.bgr);
    }
    if (r.bbox_px) {
      const auto& b = *r.bbox_px;
      r.center_px = std::array<double, 2>{(b[0] + b[2]) / 2, (b[1] + b[3]) / 2};
      r.state = TrackState::kDetected;
    }
    r.times.total_ms = ms_since(start);
    return r;
  }

 private:
  std::unique_ptr<BoxTracker> tracker_;
  bool started_ = false;
};

class FiducialFrameTracker : public FrameTracker {
 public:
  FiducialFrameTracker(const std::string& name, int tag_id, int threads)
      : detector_(make_fiducial_detector(name, threads)), tag_id_(tag_id) {}
  TrackResult track(const Frame& frame) override {
    TrackResult r;
    const auto start = std::chrono::steady_clock::now();
    if (const auto d = detector_->detect(frame.bgr, tag_id_)) {
      r.center_px = d->center_px;
      r.bbox_px = d->bbox_px;
      r.state = TrackState::kDetected;
    }
    r.times.total_ms = ms_since(start);
    return r;
  }

 private:
  std::unique_ptr<FiducialDetector> detector_;
  int tag_id_;
};

}  // namespace

std::unique_ptr<FrameTracker> make_frame_tracker(const std::string& method, const MethodSettings& settings) {
  const MethodInfo* info = find_method(method);
  if (!info) throw std::invalid_argument("--method must be one of " + method_names() + "; not '" + method + "'");
  switch (info->family) {
    case MethodFamily::kLdy: {
      TrackerOptions options = *tracker_options_for_method(method);
      options.full_frame_every_frame = settings.full_frame;
      return std::make_unique<LdyFrameTracker>(settings.model_path, options);
    }
    case MethodFamily::kBoxTracker:
      return std::make_unique<BoxFrameTracker>(method);
    case MethodFamily::kFiducial:
      return std::make_unique<FiducialFrameTracker>(method, settings.tag_id, settings.threads);
  }
  throw std::logic_error("make_frame_tracker: method family not handled");
}

}  // namespace ldy::tracker
