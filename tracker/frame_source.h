// Where the tracker's frames come from: a video (OpenCV VideoCapture), a
// folder of images (sorted by name), or a folder with a groundtruth.jsonl
// (ldy render's output, or a dataset of ldy generate, whose sequences are
// tracked one after another, each from a fresh start).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "annotations/frame_record.h"

namespace ldy::tracker {

struct Frame {
  cv::Mat bgr;                // 8-bit BGR
  std::string image;          // as the ground truth names it (or file name / video:index)
  int frame = 0;              // index in its sequence
  std::string sequence;       // empty for a video or a plain folder
  double time_s = 0.0;
  bool starts_sequence = false;
  const annotations::FrameRecord* truth = nullptr;  // when the input has ground truth
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // False at the end. Throws std::runtime_error naming the input and the
  // frame for an unreadable frame, or one whose size differs from the first.
  virtual bool next(Frame& frame) = 0;
  virtual std::string description() const = 0;
  virtual bool has_truth() const { return false; }
};

// Opens `path`; `fps` is the frame rate of an image folder (and of a video
// whose container gives none). Throws std::runtime_error for a missing,
// unreadable or empty input.
std::unique_ptr<FrameSource> open_frame_source(const std::string& path, double fps = 30.0);

}  // namespace ldy::tracker
