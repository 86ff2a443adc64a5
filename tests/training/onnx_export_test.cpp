// The exported ONNX file: onnx::checker passes (inside the writer), OpenCV DNN
// loads it, and its output equals libtorch's within 1e-4 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>

#include "tests/test_files.h"
#include "tracker/detector.h"
#include "training/lightdenseyolo.h"
#include "training/onnx_graph.h"

namespace ldy::training {
namespace {

tracker::NetworkSpec small_spec() {
  tracker::NetworkSpec spec;
  spec.stem_channels = 16;
  spec.growth = 8;
  spec.bottleneck_width = 32;
  spec.block1_layers = 3;
  spec.block2_layers = 4;
  spec.transition1_channels = 24;
  spec.transition2_channels = 32;
  spec.lateral_channels = 8;
  spec.head_channels = 32;
  return spec;
}

// Non-trivial batch-norm statistics, so that eval-mode BN is really tested.
void randomise_batch_norm(LightDenseYolo& model) {
  torch::NoGradGuard no_grad;
  for (auto& module : model->modules(false))
    if (auto* bn = module->as<torch::nn::BatchNorm2d>()) {
      bn->running_mean.uniform_(-0.5, 0.5);
      bn->running_var.uniform_(0.5, 2.0);
      bn->weight.uniform_(0.5, 1.5);
      bn->bias.uniform_(-0.2, 0.2);
    }
}

void export_model(LightDenseYolo& model, const std::string& path, int opset) {
  model->eval();
  OnnxGraphBuilder graph(320, opset);
  const std::string output = model->export_to(graph);
  graph.write(path, output, model->spec.output_channels(), model->spec.to_metadata());
}

double max_relative_error(const torch::Tensor& reference, const cv::Mat& output) {
  const torch::Tensor r = reference.contiguous();
  EXPECT_EQ(static_cast<int64_t>(output.total()), r.numel());
  const float* a = r.data_ptr<float>();
  const float* b = output.ptr<float>();
  double scale = 0.0;
  for (int64_t i = 0; i < r.numel(); ++i) scale = std::max(scale, std::abs(static_cast<double>(a[i])));
  double worst = 0.0;
  for (int64_t i = 0; i < r.numel(); ++i) worst = std::max(worst, std::abs(static_cast<double>(a[i]) - b[i]) / scale);
  return worst;
}

class OnnxExport : public ::testing::TestWithParam<int> {};

TEST_P(OnnxExport, OpenCvMatchesLibtorchAtSeveralInputSizes) {
  torch::manual_seed(3);
  LightDenseYolo model(small_spec());
  randomise_batch_norm(model);
  const std::string path = ldy::testing::fresh_path("model.onnx").string();
  export_model(model, path, GetParam());
  tracker::Detector detector(path);
  EXPECT_EQ(detector.spec().growth, 8);
  EXPECT_EQ(detector.spec().anchors.size(), 5u);
  for (int size : {320, 160, 96}) {
    const torch::Tensor input = torch::rand({1, 3, size, size});
    torch::Tensor reference;
    {
      torch::NoGradGuard no_grad;
      reference = model->forward(input);
    }
    const int shape[4] = {1, 3, size, size};
    cv::Mat blob(4, shape, CV_32F, input.data_ptr<float>());
    const cv::Mat output = detector.forward(blob.clone());
    EXPECT_LT(max_relative_error(reference, output), 1e-4) << "input " << size;
  }
}

INSTANTIATE_TEST_SUITE_P(Opsets, OnnxExport, ::testing::Values(11, 13));

TEST(OnnxExport, TheFullTable3NetworkHasThePapersShape) {
  torch::manual_seed(1);
  LightDenseYolo model{tracker::NetworkSpec{}};
  // 3.87 M parameters (measurements.md) for Table 3.
  EXPECT_NEAR(static_cast<double>(parameter_count(*model)), 3.87e6, 0.02e6);
  model->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor out = model->forward(torch::rand({1, 3, 320, 320}));
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{1, 30, 20, 20}));
}

TEST(OnnxExport, SpaceToDepthMatchesPixelUnshuffleOrder) {
  // The lateral connections' reshape: exported as a one-hot grouped
  // convolution, it must order channels exactly as torch::pixel_unshuffle.
  torch::manual_seed(5);
  LightDenseYolo model(small_spec());
  randomise_batch_norm(model);
  const std::string path = ldy::testing::fresh_path("model.onnx").string();
  export_model(model, path, 11);
  tracker::Detector detector(path);
  // A structured input (a ramp) makes a wrong channel order visible.
  torch::Tensor input = torch::arange(3 * 64 * 64, torch::kFloat32).view({1, 3, 64, 64}) / (3 * 64 * 64);
  torch::NoGradGuard no_grad;
  const torch::Tensor reference = model->forward(input);
  const int shape[4] = {1, 3, 64, 64};
  const cv::Mat output = detector.forward(cv::Mat(4, shape, CV_32F, input.data_ptr<float>()).clone());
  EXPECT_LT(max_relative_error(reference, output), 1e-4);
}

}  // namespace
}  // namespace ldy::training
