// Builds an ONNX graph node by node from plain float weights (no libtorch or
// protobuf type here), checks it with onnx::checker and writes it atomically.
// Only the operators OpenCV 4.6's importer takes at opset 11-13: Conv,
// BatchNormalization, Relu, MaxPool, AveragePool, Concat.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ldy::training {

class OnnxGraphBuilder {
 public:
  // The input is batch x 3 x height x width (all three symbolic), float,
  // named `input`; input_size (a multiple of 32) is checked, not recorded.
  OnnxGraphBuilder(int input_size, int opset);
  ~OnnxGraphBuilder();

  static const char* input_name() { return "input"; }

  // Each returns the name of the node's output.
  std::string conv(const std::string& name, const std::string& input, const std::vector<float>& weight,
                   const std::array<int64_t, 4>& shape, const std::vector<float>& bias, int stride, int pad,
                   int group = 1);
  std::string batch_norm(const std::string& name, const std::string& input, const std::vector<float>& scale,
                         const std::vector<float>& shift, const std::vector<float>& mean,
                         const std::vector<float>& variance, double epsilon);
  std::string relu(const std::string& name, const std::string& input);
  std::string max_pool(const std::string& name, const std::string& input, int kernel, int stride);
  std::string avg_pool(const std::string& name, const std::string& input, int kernel, int stride);
  std::string concat(const std::string& name, const std::vector<std::string>& inputs);
  // Space-to-depth by `factor` (channel c * f^2 + dy * f + dx, as
  // torch.pixel_unshuffle), as a grouped convolution with one-hot weights:
  // fully convolutional, so the model takes any input size.
  std::string space_to_depth(const std::string& name, const std::string& input, int channels, int factor);

  // Marks `output` as the graph's output (1 x output_channels x S/16 x S/16),
  // runs onnx::checker and writes the file atomically. Throws
  // std::runtime_error naming the file.
  void write(const std::string& path, const std::string& output, int output_channels,
             const std::vector<std::pair<std::string, std::string>>& metadata);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ldy::training
