#include "training/curriculum.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "render/random.h"
#include "tracker/yolo_decode.h"

namespace ldy::training {

std::vector<CurriculumPhase> parse_curriculum(const std::string& text) {
  std::vector<CurriculumPhase> phases;
  std::stringstream all(text);
  std::string item;
  double total = 0.0;
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument("--curriculum '" + text + "': " + why);
  };
  while (std::getline(all, item, ';')) {
    CurriculumPhase phase;
    const size_t at = item.find('@');
    if (at == std::string::npos) bad("phase '" + item + "' needs SIZES@SHARE");
    std::stringstream sizes(item.substr(0, at));
    std::string size;
    while (std::getline(sizes, size, ',')) {
      try {
        size_t used = 0;
        const int value = std::stoi(size, &used);
        if (used != size.size()) throw std::invalid_argument(size);
        if (value < 32 || value % 32) bad("input size " + size + " is not a positive multiple of 32");
        phase.sizes.push_back(value);
      } catch (const std::logic_error&) {
        bad("input size '" + size + "' is not an integer");
      }
    }
    if (phase.sizes.empty()) bad("phase '" + item + "' has no input size");
    std::string rest = item.substr(at + 1);
    const size_t slash = rest.find('/');
    try {
      phase.share = std::stod(rest.substr(0, slash));
      if (slash != std::string::npos) phase.frame_share = std::stod(rest.substr(slash + 1));
    } catch (const std::logic_error&) {
      bad("phase '" + item + "' has a share that is not a number");
    }
    if (!(phase.share > 0.0 && phase.share <= 1.0)) bad("shares must be in (0, 1]");
    if (slash != std::string::npos && !(phase.frame_share >= 0.0 && phase.frame_share <= 1.0))
      bad("frame shares must be in [0, 1]");
    total += phase.share;
    phases.push_back(phase);
  }
  if (phases.empty()) bad("no phase");
  if (std::abs(total - 1.0) > 1e-6) bad("the shares sum to " + std::to_string(total) + ", not 1");
  return phases;
}

int64_t total_steps(const TrainOptions& options) { return (options.images + options.batch - 1) / options.batch; }

StepPlan plan_step(const TrainOptions& options, const std::vector<CurriculumPhase>& phases, int64_t step) {
  const double progress = static_cast<double>(step) / std::max<int64_t>(1, total_steps(options));
  StepPlan plan;
  double end = 0.0;
  plan.phase = static_cast<int>(phases.size()) - 1;
  for (size_t p = 0; p < phases.size(); ++p) {
    end += phases[p].share;
    if (progress < end - 1e-12) {
      plan.phase = static_cast<int>(p);
      break;
    }
  }
  const CurriculumPhase& phase = phases[plan.phase];
  // YOLO v2 changes the input size every 10 batches.
  const int64_t block = step / 10;
  const uint32_t draw = render::philox_u32(options.seed, render::RandomStream::kTrainingOrder,
                                           static_cast<uint32_t>(block), static_cast<uint32_t>(block >> 32),
                                           0xffffffffu);
  plan.input_size = phase.sizes[draw % phase.sizes.size()];
  plan.sampler = options.sampler;
  if (phase.frame_share >= 0.0) {
    // The frame share wins; zoom, native and hard-negative windows, in that
    // order, give up what no longer fits.
    SamplerOptions& s = plan.sampler;
    s.frame_share = phase.frame_share;
    double left = 1.0 - s.frame_share;
    for (double* share : {&s.zoom_share, &s.native_share, &s.hard_negative_share}) {
      *share = std::min(*share, left);
      left -= *share;
    }
  }
  return plan;
}

std::vector<tracker::Anchor> sample_box_shapes(const TrainOptions& options, const std::vector<LabeledImage>& images,
                                               int samples) {
  const auto phases = parse_curriculum(options.curriculum);
  const int64_t steps = total_steps(options);
  std::vector<tracker::Anchor> shapes;
  for (int k = 0; k < samples; ++k) {
    const int64_t step = static_cast<int64_t>(static_cast<double>(k) / samples * steps);
    const StepPlan plan = plan_step(options, phases, step);
    const Sampler sampler(images, plan.sampler, options.seed);
    const SampleGeometry g = sampler.geometry(step, static_cast<uint32_t>(k % options.batch), plan.input_size);
    for (const auto& b : g.boxes)
      shapes.push_back({(b[2] - b[0]) / tracker::NetworkSpec::kStride, (b[3] - b[1]) / tracker::NetworkSpec::kStride});
  }
  return shapes;
}

std::vector<tracker::Anchor> compute_kmeans_anchors(const TrainOptions& options, int samples, double* mean_iou) {
  const auto images = load_voc_split(options.data_dir, options.train_split);
  const auto shapes = sample_box_shapes(options, images, samples);
  return tracker::kmeans_anchors(shapes, static_cast<int>(options.network.anchors.size()), mean_iou);
}

double anchor_mean_iou(const TrainOptions& options, int samples, const std::vector<tracker::Anchor>& anchors) {
  const auto images = load_voc_split(options.data_dir, options.train_split);
  const auto shapes = sample_box_shapes(options, images, samples);
  if (shapes.empty()) return 0.0;
  double total = 0.0;
  for (const auto& s : shapes) {
    double best = 0.0;
    for (const auto& a : anchors) {
      const double inter = std::min(s.width_cells, a.width_cells) * std::min(s.height_cells, a.height_cells);
      best = std::max(best, inter / (s.width_cells * s.height_cells + a.width_cells * a.height_cells - inter));
    }
    total += best;
  }
  return total / shapes.size();
}

}  // namespace ldy::training
