#include "tools/train_command.h"

#include <cstdio>
#include <exception>

namespace ldy::tools {

int run_train_command(const training::TrainOptions& options) {
  try {
    training::run_train(options);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy train: error: %s\n", e.what());
    return 1;
  }
}

int run_export_command(const training::ExportOptions& options) {
  try {
    training::run_export(options);
    std::printf("ldy export: wrote %s (opset %d, input 1x3x%dx%d)\n", options.out_path.c_str(), options.opset,
                options.input_size, options.input_size);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy export: error: %s\n", e.what());
    return 1;
  }
}

int run_anchors_command(const training::TrainOptions& options, int samples) {
  try {
    double mean_iou = 0.0;
    const auto anchors = training::compute_kmeans_anchors(options, samples, &mean_iou);
    std::printf("k-means anchors (grid cells of %d px), mean IoU %.3f on %d samples' boxes:\n",
                tracker::NetworkSpec::kStride, mean_iou, samples);
    for (const auto& a : anchors) std::printf("  %.4f x %.4f\n", a.width_cells, a.height_cells);
    const auto priors = tracker::yolo_v2_voc_anchors();
    std::printf("YOLO v2 VOC priors (rescaled to the 20 x 20 grid), mean IoU %.3f:\n",
                training::anchor_mean_iou(options, samples, priors));
    for (const auto& a : priors) std::printf("  %.4f x %.4f\n", a.width_cells, a.height_cells);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldy anchors: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ldy::tools
