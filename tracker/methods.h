// Every method `ldy track` and `ldy stress` run, in one table, and the one
// interface they all implement: a frame in, a TrackResult out. The ldy
// methods (lightDenseYOLO, the pattern fit, Profile Checker v1/v2, Kalman
// filters), the box trackers of the paper's comparison (started from the
// first frame's ground-truth box) and the fiducial detectors.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tracker/frame_source.h"
#include "tracker/marker_tracker.h"

namespace ldy::tracker {

enum class MethodFamily {
  kLdy,         // the detector, refinement and filters (tracker/marker_tracker.h)
  kBoxTracker,  // tracker/baseline_trackers.h: needs the first frame's true box
  kFiducial,    // tracker/fiducial_detectors.h: a tag searched on each frame
};

struct MethodInfo {
  const char* name;
  MethodFamily family;
  const char* summary;    // for --help
  bool in_stress_default; // one of `ldy stress`'s default methods
};

// In the order --help lists them.
const std::vector<MethodInfo>& methods();
// The method of this name, or null.
const MethodInfo* find_method(const std::string& name);
// "ldy, ldy-pc2, ..., aruco", for messages.
std::string method_names();
std::vector<std::string> stress_default_methods();

struct MethodSettings {
  std::string model_path;   // the ONNX model of the ldy methods
  bool full_frame = false;  // ldy methods: the full 320 x 320 network on every frame
  int tag_id = 0;           // fiducials: the tag to find
  int threads = 2;          // fiducials: detector threads
};

class FrameTracker {
 public:
  virtual ~FrameTracker() = default;
  // Before the first frame, with the frames' size (changes no result).
  virtual void prepare(const cv::Size& /*frame_size*/) {}
  // One frame; a frame that starts a sequence starts a fresh track. The
  // result's times.total_ms is the method's time on the frame.
  virtual TrackResult track(const Frame& frame) = 0;
  // ldy methods only: the cost model applies (tracker/cost_model.h).
  virtual bool reports_work() const { return false; }
};

// Throws std::invalid_argument naming the known methods for another name,
// and what the detector throws for a bad model.
std::unique_ptr<FrameTracker> make_frame_tracker(const std::string& method, const MethodSettings& settings);

}  // namespace ldy::tracker
