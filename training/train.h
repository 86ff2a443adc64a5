// ldy train, ldy export and ldy anchors: the public face of training/.
// No libtorch type appears here; tools/ links this library and nothing else
// of libtorch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tracker/network_spec.h"
#include "training/sampler.h"

namespace ldy::training {

// One curriculum phase: input sizes (one per batch, changing every 10
// batches, as YOLO v2's multi-scale training) for a share of the images.
struct CurriculumPhase {
  std::vector<int> sizes;
  double share = 1.0;
  double frame_share = -1.0;  // overrides the sampler's frame share; < 0 keeps it
};

// "128,160@0.8;320@0.2/0.5": phases separated by ';', each SIZES@SHARE with an
// optional /FRAME_SHARE. Shares must sum to 1. Throws std::invalid_argument.
std::vector<CurriculumPhase> parse_curriculum(const std::string& text);

struct TrainOptions {
  std::string data_dir;                 // VOC layout (ImageSets/Main, Annotations, JPEGImages)
  std::string out_dir;                  // the run folder: checkpoint.pt, state.json, log.jsonl
  std::string train_split = "train";
  std::string val_split = "val";
  bool resume = false;                  // continue the run in out_dir
  // Start from another run's weights (its checkpoint.pt) and network, anchors
  // included, instead of random ones: a fine-tuning run with its own
  // schedule. Empty: from scratch.
  std::string init_from;
  int hard_negatives_per_image = 8;     // ring proposals kept per image for hard-negative windows
  double time_budget_s = 0.0;           // stop (with a checkpoint) after this long; 0: no limit
  int64_t max_steps = 0;                // stop (with a checkpoint) after this many steps here; 0: no limit
  double checkpoint_interval_s = 300.0; // also checkpoint this often
  uint64_t seed = 1;
  int threads = 2;                      // libtorch intra-op threads
  int batch = 8;
  int64_t images = 60000;               // training images over the whole run
  int64_t epoch_images = 2000;          // validation and a checkpoint after this many
  // Table 6: SGD, momentum 0.9, decay 0.0005; the paper's schedule keeps the
  // rate for the first third, then halves it each third. The rate is for
  // the Darknet-style loss (summed over the grid, averaged over the batch).
  double learning_rate = 1e-4;
  double momentum = 0.9;
  double weight_decay = 5e-4;
  int burn_in_steps = 100;              // Darknet's burn-in: rate x (step/burn_in)^4
  std::string objectness = "bce";       // bce, or mse (Darknet, the paper): see yolo_loss.h and docs/training.md
  std::string anchors = "kmeans";       // kmeans (on the training samples' boxes) or yolov2
  std::string curriculum = "128,160@0.8;320@0.2/0.5";
  tracker::NetworkSpec network;         // the paper's by default; anchors and gray_input are set here
  SamplerOptions sampler;
  int val_images = 64;                  // validation images (evenly spread over the split's positives)
  int val_size = 320;                   // full-frame validation input size
  int val_crop_size = 160;              // crop validation input size
  bool quiet = false;

  void check() const;  // throws std::invalid_argument naming the option
};

struct ValidationFigures {
  int images = 0;
  double recall = 0.0;             // top box with IoU >= 0.5 and confidence >= 0.1
  double mean_iou = 0.0;           // of the top box, whatever its confidence
  double mean_confidence = 0.0;    // of the top box
  double median_center_error_px = 0.0;
  double mean_center_error_px = 0.0;  // over images with a box
};

struct TrainResult {
  int64_t images_seen = 0;
  int64_t steps = 0;
  bool finished = false;           // all `images` done (else stopped by budget or signal)
  double wall_s = 0.0;             // this invocation
  double first_loss = 0.0, last_loss = 0.0;  // mean loss of the first and the last epoch
  ValidationFigures frame, crop;   // the last validation
};

// Throws std::runtime_error naming the file for bad data, checkpoints, or
// options that do not match the run being resumed.
TrainResult run_train(const TrainOptions& options);

struct ExportOptions {
  std::string run_dir;        // a run folder of ldy train
  std::string out_path;       // model.onnx
  int opset = 11;
  int input_size = 320;       // the declared input; the graph is fully convolutional
};

void run_export(const ExportOptions& options);

// k-means anchors (YOLO v2's 1 - IoU distance) on the boxes of `samples`
// training samples drawn over the whole run, each at its step's input size:
// the boxes as the network sees them. Also gives their mean IoU.
std::vector<tracker::Anchor> compute_kmeans_anchors(const TrainOptions& options, int samples, double* mean_iou);

// Mean best IoU of the same boxes against given anchors.
double anchor_mean_iou(const TrainOptions& options, int samples, const std::vector<tracker::Anchor>& anchors);

}  // namespace ldy::training
