// The shape of a lightDenseYOLO network (Nguyen et al. 2018, Table 3), shared
// by training (libtorch), export (ONNX) and inference (OpenCV DNN). The
// defaults are the paper's; tests shrink growth and block depth.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace ldy::tracker {

// A prior box in grid cells (one cell = `kStride` input pixels).
struct Anchor {
  double width_cells = 1.0;
  double height_cells = 1.0;
};

// The five YOLO v2 VOC priors (yolo-voc.cfg), in 13 x 13-grid cells; the paper
// trained with these. Rescaled to our grid they are much larger than a
// far-away marker, which is why the default is k-means on the dataset.
std::vector<Anchor> yolo_v2_voc_anchors();

struct NetworkSpec {
  int stem_channels = 64;        // 7x7/2 convolution
  int growth = 32;               // channels each bottleneck layer adds
  int bottleneck_width = 128;    // 1x1 convolution width inside a bottleneck (4 x growth in the paper)
  int block1_layers = 6;
  int block2_layers = 12;
  // Where each lateral connection leaves its block, in layers from the block's
  // start; 0 picks a third of block 1 and half of block 2, which Table 3's
  // sizes fix: 64 + 2 x 32 = 128 channels at 80 x 80, 128 + 6 x 32 = 320 at 40 x 40.
  int block1_lateral_after = 0;
  int block2_lateral_after = 0;
  int transition1_channels = 128;
  int transition2_channels = 256;
  int lateral_channels = 32;     // each lateral connection's bottleneck output
  int head_channels = 320;       // the two inner 3x3 head convolutions
  int classes = 1;               // "marker"
  std::vector<Anchor> anchors = yolo_v2_voc_anchors();
  bool gray_input = false;       // input is the mean of R, G, B replicated to 3 channels

  // Output stride: the 20 x 20 grid of a 320 x 320 input.
  static constexpr int kStride = 16;
  static constexpr int kInputChannels = 3;

  int outputs_per_anchor() const { return 5 + classes; }
  int output_channels() const { return static_cast<int>(anchors.size()) * outputs_per_anchor(); }
  // Channels where the lateral connections leave the dense blocks.
  int block1_lateral() const { return block1_lateral_after > 0 ? block1_lateral_after : std::max(1, block1_layers / 3); }
  int block2_lateral() const { return block2_lateral_after > 0 ? block2_lateral_after : std::max(1, block2_layers / 2); }
  int block1_middle_channels() const { return stem_channels + block1_lateral() * growth; }
  int block2_middle_channels() const { return transition1_channels + block2_lateral() * growth; }
  int block1_out_channels() const { return stem_channels + block1_layers * growth; }
  int block2_out_channels() const { return transition1_channels + block2_layers * growth; }
  int concat_channels() const { return transition2_channels + 2 * lateral_channels; }

  // Throws std::invalid_argument naming the field.
  void check() const;

  // Key/value form, kept in the ONNX file's metadata and in checkpoints.
  std::vector<std::pair<std::string, std::string>> to_metadata() const;
  // How the exported file's input and output are laid out and scaled
  // (network_input.h), for readers other than ldy: ldy.input_*, ldy.output_*.
  std::vector<std::pair<std::string, std::string>> io_metadata() const;
  // Throws std::runtime_error naming `source` and the key.
  static NetworkSpec from_metadata(const std::vector<std::pair<std::string, std::string>>& metadata,
                                   const std::string& source);
};

// The metadata key that marks an ONNX file as ours, and its value.
inline constexpr const char* kModelTypeKey = "ldy.model";
inline constexpr const char* kModelTypeValue = "lightDenseYOLO";

}  // namespace ldy::tracker
