// The lightDenseYOLO network in libtorch (Nguyen et al. 2018, Table 3).
// Internal to training/: the tracker runs the exported ONNX in OpenCV DNN.
//
// Every convolution is BN - ReLU - conv (the table's note), except the stem,
// which is conv - BN - ReLU as in DenseNet (a BN - ReLU on raw pixels would
// discard half of them). Pooling after the stem is 2 x 2 max, stride 2.
#pragma once

#include <string>

#include <torch/torch.h>

#include "tracker/network_spec.h"

namespace ldy::training {

class OnnxGraphBuilder;

// BN - ReLU - 1x1 conv - BN - ReLU - 3x3 conv (a DenseNet bottleneck).
struct BottleneckImpl : torch::nn::Module {
  BottleneckImpl(int in_channels, int width, int out_channels);
  torch::Tensor forward(const torch::Tensor& x);
  std::string export_to(OnnxGraphBuilder& graph, const std::string& name, const std::string& input);
  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr};
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};
};
TORCH_MODULE(Bottleneck);

// BN - ReLU - 1x1 conv - 2x2 average pooling.
struct TransitionImpl : torch::nn::Module {
  TransitionImpl(int in_channels, int out_channels);
  torch::Tensor forward(const torch::Tensor& x);
  std::string export_to(OnnxGraphBuilder& graph, const std::string& name, const std::string& input);
  torch::nn::BatchNorm2d bn{nullptr};
  torch::nn::Conv2d conv{nullptr};
};
TORCH_MODULE(Transition);

// BN - ReLU - 3x3 conv.
struct HeadConvImpl : torch::nn::Module {
  HeadConvImpl(int in_channels, int out_channels, bool bias);
  torch::Tensor forward(const torch::Tensor& x);
  std::string export_to(OnnxGraphBuilder& graph, const std::string& name, const std::string& input);
  torch::nn::BatchNorm2d bn{nullptr};
  torch::nn::Conv2d conv{nullptr};
};
TORCH_MODULE(HeadConv);

struct LightDenseYoloImpl : torch::nn::Module {
  explicit LightDenseYoloImpl(const tracker::NetworkSpec& spec);

  // N x 3 x S x S in [0, 1] -> N x anchors*(5+classes) x S/16 x S/16 raw outputs.
  torch::Tensor forward(const torch::Tensor& x);

  // Writes the graph (the model must be in eval mode); returns the output name.
  std::string export_to(OnnxGraphBuilder& graph);

  tracker::NetworkSpec spec;
  torch::nn::Conv2d stem{nullptr};
  torch::nn::BatchNorm2d stem_bn{nullptr};
  torch::nn::ModuleList block1, block2;
  Transition transition1{nullptr}, transition2{nullptr};
  Bottleneck lateral1{nullptr}, lateral2{nullptr};
  HeadConv head1{nullptr}, head2{nullptr}, head3{nullptr};
};
TORCH_MODULE(LightDenseYolo);

// Number of trainable parameters.
int64_t parameter_count(torch::nn::Module& module);

}  // namespace ldy::training
