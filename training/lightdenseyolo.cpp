#include "training/lightdenseyolo.h"

#include "training/onnx_graph.h"

namespace ldy::training {

namespace nn = torch::nn;

namespace {

std::vector<float> to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

std::array<int64_t, 4> shape4(const torch::Tensor& t) { return {t.size(0), t.size(1), t.size(2), t.size(3)}; }

std::string export_bn(OnnxGraphBuilder& graph, const std::string& name, nn::BatchNorm2d& bn,
                      const std::string& input) {
  return graph.batch_norm(name, input, to_vector(bn->weight), to_vector(bn->bias), to_vector(bn->running_mean),
                          to_vector(bn->running_var), bn->options.eps());
}

std::string export_conv(OnnxGraphBuilder& graph, const std::string& name, nn::Conv2d& conv,
                        const std::string& input) {
  const auto& o = conv->options;
  const std::vector<float> bias = conv->bias.defined() ? to_vector(conv->bias) : std::vector<float>{};
  const int pad = static_cast<int>(conv->weight.size(2) / 2);  // make_conv pads by kernel / 2
  return graph.conv(name, input, to_vector(conv->weight), shape4(conv->weight), bias,
                    static_cast<int>(o.stride()->at(0)), pad);
}

nn::Conv2d make_conv(int in, int out, int kernel, int stride, bool bias) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(bias));
}

}  // namespace

BottleneckImpl::BottleneckImpl(int in_channels, int width, int out_channels)
    : bn1(register_module("bn1", nn::BatchNorm2d(in_channels))),
      bn2(register_module("bn2", nn::BatchNorm2d(width))),
      conv1(register_module("conv1", make_conv(in_channels, width, 1, 1, false))),
      conv2(register_module("conv2", make_conv(width, out_channels, 3, 1, false))) {}

torch::Tensor BottleneckImpl::forward(const torch::Tensor& x) {
  return conv2(torch::relu(bn2(conv1(torch::relu(bn1(x))))));
}

std::string BottleneckImpl::export_to(OnnxGraphBuilder& g, const std::string& name, const std::string& input) {
  std::string t = g.relu(name + ".relu1", export_bn(g, name + ".bn1", bn1, input));
  t = export_conv(g, name + ".conv1", conv1, t);
  t = g.relu(name + ".relu2", export_bn(g, name + ".bn2", bn2, t));
  return export_conv(g, name + ".conv2", conv2, t);
}

TransitionImpl::TransitionImpl(int in_channels, int out_channels)
    : bn(register_module("bn", nn::BatchNorm2d(in_channels))),
      conv(register_module("conv", make_conv(in_channels, out_channels, 1, 1, false))) {}

torch::Tensor TransitionImpl::forward(const torch::Tensor& x) {
  return torch::avg_pool2d(conv(torch::relu(bn(x))), 2, 2);
}

std::string TransitionImpl::export_to(OnnxGraphBuilder& g, const std::string& name, const std::string& input) {
  std::string t = g.relu(name + ".relu", export_bn(g, name + ".bn", bn, input));
  t = export_conv(g, name + ".conv", conv, t);
  return g.avg_pool(name + ".pool", t, 2, 2);
}

HeadConvImpl::HeadConvImpl(int in_channels, int out_channels, bool bias)
    : bn(register_module("bn", nn::BatchNorm2d(in_channels))),
      conv(register_module("conv", make_conv(in_channels, out_channels, 3, 1, bias))) {}

torch::Tensor HeadConvImpl::forward(const torch::Tensor& x) { return conv(torch::relu(bn(x))); }

std::string HeadConvImpl::export_to(OnnxGraphBuilder& g, const std::string& name, const std::string& input) {
  const std::string t = g.relu(name + ".relu", export_bn(g, name + ".bn", bn, input));
  return export_conv(g, name + ".conv", conv, t);
}

LightDenseYoloImpl::LightDenseYoloImpl(const tracker::NetworkSpec& s) : spec(s) {
  spec.check();
  stem = register_module("stem", make_conv(3, spec.stem_channels, 7, 2, false));
  stem_bn = register_module("stem_bn", nn::BatchNorm2d(spec.stem_channels));
  block1 = register_module("block1", nn::ModuleList());
  for (int i = 0; i < spec.block1_layers; ++i)
    block1->push_back(Bottleneck(spec.stem_channels + i * spec.growth, spec.bottleneck_width, spec.growth));
  transition1 = register_module("transition1", Transition(spec.block1_out_channels(), spec.transition1_channels));
  block2 = register_module("block2", nn::ModuleList());
  for (int i = 0; i < spec.block2_layers; ++i)
    block2->push_back(Bottleneck(spec.transition1_channels + i * spec.growth, spec.bottleneck_width, spec.growth));
  transition2 = register_module("transition2", Transition(spec.block2_out_channels(), spec.transition2_channels));
  // Lateral connections: block 1's middle is 4x finer than the output grid,
  // block 2's 2x; space-to-depth brings both to the grid.
  lateral1 = register_module(
      "lateral1", Bottleneck(spec.block1_middle_channels() * 16, spec.bottleneck_width, spec.lateral_channels));
  lateral2 = register_module(
      "lateral2", Bottleneck(spec.block2_middle_channels() * 4, spec.bottleneck_width, spec.lateral_channels));
  head1 = register_module("head1", HeadConv(spec.concat_channels(), spec.head_channels, false));
  head2 = register_module("head2", HeadConv(spec.head_channels, spec.head_channels, false));
  head3 = register_module("head3", HeadConv(spec.head_channels, spec.output_channels(), true));

  torch::NoGradGuard no_grad;
  for (auto& module : modules(/*include_self=*/false)) {
    if (auto* conv = module->as<nn::Conv2d>()) {
      nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
    } else if (auto* bn = module->as<nn::BatchNorm2d>()) {
      nn::init::ones_(bn->weight);
      nn::init::zeros_(bn->bias);
    }
  }
  // The output layer starts small, with objectness near 0 (sigm(-4) = 0.018):
  // almost every anchor is background, and a 0.5 start floods the no-object loss.
  nn::init::normal_(head3->conv->weight, 0.0, 0.01);
  nn::init::zeros_(head3->conv->bias);
  for (size_t a = 0; a < spec.anchors.size(); ++a) head3->conv->bias[a * spec.outputs_per_anchor() + 4].fill_(-4.0);
}

torch::Tensor LightDenseYoloImpl::forward(const torch::Tensor& input) {
  torch::Tensor x = torch::max_pool2d(torch::relu(stem_bn(stem(input))), 2, 2);
  torch::Tensor middle1, middle2;
  for (int i = 0; i < spec.block1_layers; ++i) {
    x = torch::cat({x, block1[i]->as<BottleneckImpl>()->forward(x)}, 1);
    if (i + 1 == spec.block1_lateral()) middle1 = x;
  }
  x = transition1(x);
  for (int i = 0; i < spec.block2_layers; ++i) {
    x = torch::cat({x, block2[i]->as<BottleneckImpl>()->forward(x)}, 1);
    if (i + 1 == spec.block2_lateral()) middle2 = x;
  }
  x = transition2(x);
  const torch::Tensor l1 = lateral1(torch::pixel_unshuffle(middle1, 4));
  const torch::Tensor l2 = lateral2(torch::pixel_unshuffle(middle2, 2));
  x = torch::cat({l2, l1, x}, 1);
  return head3(head2(head1(x)));
}

std::string LightDenseYoloImpl::export_to(OnnxGraphBuilder& g) {
  torch::NoGradGuard no_grad;
  std::string x = g.conv("stem", OnnxGraphBuilder::input_name(), to_vector(stem->weight), shape4(stem->weight), {},
                         2, 3);
  x = g.relu("stem.relu", export_bn(g, "stem_bn", stem_bn, x));
  x = g.max_pool("stem.pool", x, 2, 2);
  std::string middle1, middle2;
  for (int i = 0; i < spec.block1_layers; ++i) {
    const std::string name = "block1." + std::to_string(i);
    x = g.concat(name + ".concat", {x, block1[i]->as<BottleneckImpl>()->export_to(g, name, x)});
    if (i + 1 == spec.block1_lateral()) middle1 = x;
  }
  x = transition1->export_to(g, "transition1", x);
  for (int i = 0; i < spec.block2_layers; ++i) {
    const std::string name = "block2." + std::to_string(i);
    x = g.concat(name + ".concat", {x, block2[i]->as<BottleneckImpl>()->export_to(g, name, x)});
    if (i + 1 == spec.block2_lateral()) middle2 = x;
  }
  x = transition2->export_to(g, "transition2", x);
  const std::string l1 = lateral1->export_to(
      g, "lateral1", g.space_to_depth("lateral1.reshape", middle1, spec.block1_middle_channels(), 4));
  const std::string l2 = lateral2->export_to(
      g, "lateral2", g.space_to_depth("lateral2.reshape", middle2, spec.block2_middle_channels(), 2));
  x = g.concat("concat", {l2, l1, x});
  x = head1->export_to(g, "head1", x);
  x = head2->export_to(g, "head2", x);
  return head3->export_to(g, "head3", x);
}

int64_t parameter_count(torch::nn::Module& module) {
  int64_t count = 0;
  for (const auto& p : module.parameters()) count += p.numel();
  return count;
}

}  // namespace ldy::training
