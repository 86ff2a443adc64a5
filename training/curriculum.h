// Which input size and sampler settings a training step uses: a pure
// function of the options, the seed and the step.
#pragma once

#include <cstdint>
#include <vector>

#include "training/sampler.h"
#include "training/train.h"

namespace ldy::training {

struct StepPlan {
  int phase = 0;
  int input_size = 160;
  SamplerOptions sampler;
};

StepPlan plan_step(const TrainOptions& options, const std::vector<CurriculumPhase>& phases, int64_t step);

int64_t total_steps(const TrainOptions& options);

// The boxes (w, h in grid cells) of `samples` samples spread over the run.
std::vector<tracker::Anchor> sample_box_shapes(const TrainOptions& options, const std::vector<LabeledImage>& images,
                                               int samples);

}  // namespace ldy::training
