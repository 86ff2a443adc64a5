// Training samples as a pure function of (seed, step, slot): which image,
// which window of it, and which augmentation, so a run is reproducible and
// resumable at any step, whichever thread decodes it.
//
// Three kinds of window (the curriculum of docs/training.md):
//  - frame: the whole image, jittered by up to +-jitter of each side and
//    squashed to the square input, as the tracker sees a frame when it
//    acquires (the paper's 1280 x 720 -> 320 x 320);
//  - zoom: a window around a marker, sized so the marker spans a random
//    share of it, as the tracker sees its crop around the prediction;
//  - native: a square around a marker of the side the tracker crops,
//    max(96 px, 3 x the marker), give or take a fifth, so that far markers
//    reach the network at (nearly) native resolution as in acquisition;
//  - hard negative: the same square around a ring proposal that is not the
//    marker (a white disc, a ring, a decoy, a texture blob: what the
//    tracker's first stage finds and the network must reject);
//  - random: a window anywhere, mostly negatives.
// Then YOLO v2's photometric augmentation (exposure, saturation, hue) and a
// horizontal flip.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "training/voc_dataset.h"

namespace ldy::training {

struct SamplerOptions {
  double frame_share = 0.25;     // shares of the three window kinds; the rest is random
  double zoom_share = 0.55;
  double native_share = 0.0;     // native and hard-negative windows (0 in runs before they existed)
  double hard_negative_share = 0.0;
  double native_min_px = 96.0;   // the tracker's smallest crop side (TrackerOptions::min_crop_px)
  double native_factor = 3.0;    // its crop side / marker side (TrackerOptions::crop_factor)
  double jitter = 0.2;           // YOLO v2's crop jitter for frame windows
  double zoom_min_share = 0.04;  // marker side / window side in zoom windows
  double zoom_max_share = 0.6;
  double max_aspect_log = 0.25;  // zoom and random windows: aspect in e^[-x, x]
  double exposure = 1.5;         // YOLO v2: value scale in [1/x, x]
  double saturation = 1.5;       // YOLO v2: saturation scale in [1/x, x]
  double hue = 0.05;             // YOLO v2: hue shift in [-x, x] of a turn
  bool flip = true;
  double min_box_input_px = 1.5; // boxes smaller than this in the input are dropped
  double min_visible_share = 0.3;// boxes cut by the window to less than this share are dropped

  // Throws std::invalid_argument naming the field.
  void check() const;
};

enum class WindowKind { kFrame, kZoom, kNative, kHardNegative, kRandom };

struct SampleGeometry {
  size_t image_index = 0;
  WindowKind kind = WindowKind::kFrame;
  cv::Rect window;
  bool flip = false;
  double exposure = 1.0, saturation = 1.0, hue = 0.0;
  // Marker boxes in input pixels (edge convention), after clipping and flip.
  std::vector<std::array<double, 4>> boxes;
};

class Sampler {
 public:
  Sampler(const std::vector<LabeledImage>& images, SamplerOptions options, uint64_t seed);

  SampleGeometry geometry(uint64_t step, uint32_t slot, int input_size) const;

  // Decodes the image and writes 3 x size x size floats (CHW) to `chw`.
  // Throws std::runtime_error naming an unreadable image.
  void render(const SampleGeometry& geometry, int input_size, bool gray, float* chw) const;

  const std::vector<LabeledImage>& images() const { return images_; }

 private:
  const std::vector<LabeledImage>& images_;
  SamplerOptions options_;
  uint64_t seed_;
};

// Fills each image's hard_negatives with its best ring proposals
// (tracker/ring_proposals.h) that are not a marker: at most `per_image`,
// none closer to a marker box than its size. Reads every image once; throws
// std::runtime_error naming an unreadable one.
void find_hard_negatives(std::vector<LabeledImage>& images, int per_image);

// Reads an image as 8-bit BGR; throws std::runtime_error naming it.
cv::Mat read_image_bgr(const std::string& path);

// Applies exposure, saturation and hue to an 8-bit BGR image in place.
void adjust_hsv(cv::Mat& bgr, double exposure, double saturation, double hue);

}  // namespace ldy::training
