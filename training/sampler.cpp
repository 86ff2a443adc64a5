#include "training/sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/random.h"
#include "tracker/network_input.h"
#include "tracker/ring_proposals.h"

namespace ldy::training {

using render::RandomStream;

void SamplerOptions::check() const {
  auto in_unit = [](double v, const char* field) {
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument(std::string("sampler: ") + field + " must be in [0, 1]");
  };
  in_unit(frame_share, "frame_share");
  in_unit(zoom_share, "zoom_share");
  in_unit(native_share, "native_share");
  in_unit(hard_negative_share, "hard_negative_share");
  if (frame_share + zoom_share + native_share + hard_negative_share > 1.0 + 1e-12)
    throw std::invalid_argument("sampler: frame, zoom, native and hard-negative shares must not sum above 1");
  if (!(native_min_px >= 16.0 && native_factor >= 1.0))
    throw std::invalid_argument("sampler: need native_min_px >= 16 and native_factor >= 1");
  in_unit(jitter, "jitter");
  if (!(zoom_min_share > 0.0 && zoom_min_share <= zoom_max_share && zoom_max_share <= 1.0))
    throw std::invalid_argument("sampler: need 0 < zoom_min_share <= zoom_max_share <= 1");
  if (!(exposure >= 1.0) || !(saturation >= 1.0))
    throw std::invalid_argument("sampler: exposure and saturation must be >= 1");
  if (!(hue >= 0.0 && hue <= 0.5)) throw std::invalid_argument("sampler: hue must be in [0, 0.5]");
}

Sampler::Sampler(const std::vector<LabeledImage>& images, SamplerOptions options, uint64_t seed)
    : images_(images), options_(options), seed_(seed) {
  options_.check();
  if (images_.empty()) throw std::invalid_argument("sampler: no images");
}

namespace {

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

SampleGeometry Sampler::geometry(uint64_t step, uint32_t slot, int input_size) const {
  const uint32_t step_lo = static_cast<uint32_t>(step), step_hi = static_cast<uint32_t>(step >> 32);
  SampleGeometry g;
  g.image_index = render::philox_u32(seed_, RandomStream::kTrainingOrder, step_lo, step_hi, slot) % images_.size();
  const LabeledImage& image = images_[g.image_index];
  const auto u0 = render::philox_uniform4(seed_, RandomStream::kTrainingSample, step_lo, step_hi, slot * 4 + 0);
  const auto u1 = render::philox_uniform4(seed_, RandomStream::kTrainingSample, step_lo, step_hi, slot * 4 + 1);
  const auto u2 = render::philox_uniform4(seed_, RandomStream::kTrainingSample, step_lo, step_hi, slot * 4 + 2);
  const double W = image.width, H = image.height;

  double x0 = 0, y0 = 0, w = W, h = H;
  const double zoom_end = options_.frame_share + options_.zoom_share;
  const double native_end = zoom_end + options_.native_share;
  const double hard_end = native_end + options_.hard_negative_share;
  if (u0[0] < options_.frame_share) {
    g.kind = WindowKind::kFrame;
  } else if (u0[0] < zoom_end && !image.boxes.empty()) {
    g.kind = WindowKind::kZoom;
  } else if (u0[0] >= zoom_end && u0[0] < native_end && !image.boxes.empty()) {
    g.kind = WindowKind::kNative;
  } else if (u0[0] >= native_end && u0[0] < hard_end && !image.hard_negatives.empty()) {
    g.kind = WindowKind::kHardNegative;
  } else {
    g.kind = WindowKind::kRandom;
  }
  // The tracker's crop around a centre of a given size: square, its side
  // jittered by up to a fifth either way, the centre off by up to `shift`
  // of the side.
  auto tracker_crop = [&](double cx, double cy, double size, double shift) {
    const double side = std::max(options_.native_min_px, options_.native_factor * size) *
                        std::exp(lerp(-0.2, 0.2, u0[2]));
    w = h = side;
    x0 = cx + lerp(-shift, shift, u1[0]) * side - side / 2;
    y0 = cy + lerp(-shift, shift, u1[1]) * side - side / 2;
  };
  const double aspect = std::exp(lerp(-options_.max_aspect_log, options_.max_aspect_log, u0[1]));
  if (g.kind == WindowKind::kFrame) {
    const double j = options_.jitter;
    const double left = lerp(-j, j, u1[0]) * W, right = lerp(-j, j, u1[1]) * W;
    const double top = lerp(-j, j, u1[2]) * H, bottom = lerp(-j, j, u1[3]) * H;
    x0 = left;
    y0 = top;
    w = W - left - right;
    h = H - top - bottom;
  } else if (g.kind == WindowKind::kZoom) {
    const auto& box = image.boxes[0];
    const double side = std::max(box[2] - box[0], box[3] - box[1]);
    const double share = std::exp(lerp(std::log(options_.zoom_min_share), std::log(options_.zoom_max_share), u0[2]));
    const double length = std::clamp(side / share, 32.0, 1.2 * std::max(W, H));
    w = length * aspect;
    h = length / aspect;
    const double cx = 0.5 * (box[0] + box[2]) + 0.5 + lerp(-0.45, 0.45, u1[0]) * w;
    const double cy = 0.5 * (box[1] + box[3]) + 0.5 + lerp(-0.45, 0.45, u1[1]) * h;
    x0 = cx - w / 2;
    y0 = cy - h / 2;
  } else if (g.kind == WindowKind::kNative) {
    const auto& box = image.boxes[0];
    tracker_crop(0.5 * (box[0] + box[2]) + 0.5, 0.5 * (box[1] + box[3]) + 0.5,
                 std::max(box[2] - box[0], box[3] - box[1]), 0.3);
  } else if (g.kind == WindowKind::kHardNegative) {
    const size_t pick = static_cast<size_t>(u1[2] * image.hard_negatives.size()) % image.hard_negatives.size();
    const auto& n = image.hard_negatives[pick];
    tracker_crop(n[0] + 0.5, n[1] + 0.5, n[2], 0.15);
  } else {
    const double length = std::exp(lerp(std::log(64.0), std::log(std::max(65.0, std::min(W, H))), u0[2]));
    w = std::min(W, length * aspect);
    h = std::min(H, length / aspect);
    x0 = u1[0] * (W - w);
    y0 = u1[1] * (H - h);
  }
  g.window = cv::Rect(static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y0)),
                      std::max(8, static_cast<int>(std::lround(w))), std::max(8, static_cast<int>(std::lround(h))));
  g.flip = options_.flip && u0[3] < 0.5;
  g.exposure = std::exp(lerp(-1.0, 1.0, u2[0]) * std::log(options_.exposure));
  g.saturation = std::exp(lerp(-1.0, 1.0, u2[1]) * std::log(options_.saturation));
  g.hue = lerp(-options_.hue, options_.hue, u2[2]);

  const double s = input_size;
  for (const auto& image_box : image.boxes) {
    const auto b = tracker::input_box_from_image(image_box, g.window, input_size);
    const double area = (b[2] - b[0]) * (b[3] - b[1]);
    std::array<double, 4> c = {std::clamp(b[0], 0.0, s), std::clamp(b[1], 0.0, s), std::clamp(b[2], 0.0, s),
                               std::clamp(b[3], 0.0, s)};
    const double cw = c[2] - c[0], ch = c[3] - c[1];
    if (cw < options_.min_box_input_px || ch < options_.min_box_input_px) continue;
    if (area <= 0.0 || cw * ch < options_.min_visible_share * area) continue;
    if (g.flip) c = {s - c[2], c[1], s - c[0], c[3]};
    g.boxes.push_back(c);
  }
  return g;
}

void find_hard_negatives(std::vector<LabeledImage>& images, int per_image) {
  tracker::RingProposer proposer;
  cv::Mat gray;
  for (LabeledImage& image : images) {
    image.hard_negatives.clear();
    const cv::Mat bgr = read_image_bgr(image.image_path);
    cv::transform(bgr, gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));  // the tracker's gray
    for (const tracker::RingProposal& p : proposer.find(gray)) {
      const bool on_marker = std::any_of(image.boxes.begin(), image.boxes.end(), [&](const auto& b) {
        const double size = std::max({b[2] - b[0], b[3] - b[1], p.width_px});
        return std::hypot(p.center_px[0] - 0.5 * (b[0] + b[2]), p.center_px[1] - 0.5 * (b[1] + b[3])) < size;
      });
      if (on_marker) continue;
      image.hard_negatives.push_back({p.center_px[0], p.center_px[1], p.width_px});
      if (static_cast<int>(image.hard_negatives.size()) >= per_image) break;
    }
  }
}

cv::Mat read_image_bgr(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw std::runtime_error(path + ": cannot read the image (missing or corrupt)");
  return image;
}

void adjust_hsv(cv::Mat& bgr, double exposure, double saturation, double hue) {
  if (exposure == 1.0 && saturation == 1.0 && hue == 0.0) return;
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  const int hue_shift = static_cast<int>(std::lround(hue * 256.0));
  for (int y = 0; y < hsv.rows; ++y) {
    uint8_t* row = hsv.ptr<uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      row[3 * x] = static_cast<uint8_t>((row[3 * x] + hue_shift + 256) & 255);
      row[3 * x + 1] = cv::saturate_cast<uint8_t>(row[3 * x + 1] * saturation);
      row[3 * x + 2] = cv::saturate_cast<uint8_t>(row[3 * x + 2] * exposure);
    }
  }
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR_FULL);
}

void Sampler::render(const SampleGeometry& g, int input_size, bool gray, float* chw) const {
  const LabeledImage& image = images_[g.image_index];
  const cv::Mat source = read_image_bgr(image.image_path);
  if (source.cols != image.width || source.rows != image.height)
    throw std::runtime_error(image.image_path + ": image is " + std::to_string(source.cols) + "x" +
                             std::to_string(source.rows) + " but its annotation says " +
                             std::to_string(image.width) + "x" + std::to_string(image.height));
  cv::Mat input = tracker::resize_window(source, g.window, input_size).clone();
  adjust_hsv(input, g.exposure, g.saturation, g.hue);
  if (g.flip) cv::flip(input, input, 1);
  tracker::fill_network_input(input, cv::Rect(0, 0, input_size, input_size), input_size, gray, chw);
}

}  // namespace ldy::training
