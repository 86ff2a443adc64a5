// ldy train, ldy export, ldy anchors: thin wrappers over training/ that turn
// errors into a message and an exit status.
#pragma once

#include "training/train.h"

namespace ldy::tools {

int run_train_command(const training::TrainOptions& options);
int run_export_command(const training::ExportOptions& options);
// Prints k-means anchors for the run `options` describes, and the mean IoU of
// those and of the YOLO v2 priors on the same boxes.
int run_anchors_command(const training::TrainOptions& options, int samples);

}  // namespace ldy::tools
