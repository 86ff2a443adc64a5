#include "training/onnx_graph.h"

#include <cstring>
#include <stdexcept>

#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include "annotations/atomic_file.h"

namespace ldy::training {

struct OnnxGraphBuilder::Impl {
  onnx::ModelProto model;
  onnx::GraphProto* graph = nullptr;
  int input_size = 0;

  onnx::NodeProto* node(const std::string& op, const std::string& name, const std::vector<std::string>& inputs) {
    onnx::NodeProto* n = graph->add_node();
    n->set_op_type(op);
    n->set_name(name);
    for (const std::string& input : inputs) n->add_input(input);
    n->add_output(name);
    return n;
  }

  void initializer(const std::string& name, const std::vector<float>& values, const std::vector<int64_t>& dims) {
    int64_t count = 1;
    for (int64_t d : dims) count *= d;
    if (count != static_cast<int64_t>(values.size()))
      throw std::logic_error("onnx export: initializer " + name + " has the wrong size");
    onnx::TensorProto* t = graph->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->add_dims(d);
    std::string raw(values.size() * sizeof(float), '\0');
    std::memcpy(raw.data(), values.data(), raw.size());  // ONNX raw data is little-endian, as is x86
    t->set_raw_data(raw);
  }
};

namespace {

void set_ints(onnx::NodeProto* n, const std::string& name, const std::vector<int64_t>& values) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (int64_t v : values) a->add_ints(v);
}

void set_int(onnx::NodeProto* n, const std::string& name, int64_t value) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

void set_float(onnx::NodeProto* n, const std::string& name, float value) {
  onnx::AttributeProto* a = n->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::FLOAT);
  a->set_f(value);
}

// A dimension is a number, or a name for one the file leaves open.
struct Dim {
  Dim(int64_t v) : value(v) {}  // NOLINT: numbers and names mix in one list
  Dim(const char* n) : name(n) {}  // NOLINT
  int64_t value = 0;
  std::string name;
};

void set_shape(onnx::ValueInfoProto* v, const std::string& name, const std::vector<Dim>& dims) {
  v->set_name(name);
  auto* tensor = v->mutable_type()->mutable_tensor_type();
  tensor->set_elem_type(onnx::TensorProto::FLOAT);
  for (const Dim& d : dims) {
    auto* dim = tensor->mutable_shape()->add_dim();
    if (d.name.empty()) dim->set_dim_value(d.value);
    else dim->set_dim_param(d.name);
  }
}

}  // namespace

OnnxGraphBuilder::OnnxGraphBuilder(int input_size, int opset) : impl_(std::make_unique<Impl>()) {
  if (opset < 11 || opset > 13) throw std::invalid_argument("onnx export: opset must be 11, 12 or 13 (OpenCV 4.6)");
  if (input_size <= 0 || input_size % 32)
    throw std::invalid_argument("onnx export: input size must be a positive multiple of 32");
  impl_->input_size = input_size;
  impl_->model.set_ir_version(7);  // the IR of opsets 12-13; OpenCV 4.6 reads it
  impl_->model.set_producer_name("ldy");
  impl_->model.set_producer_version(LDY_VERSION);
  auto* op = impl_->model.add_opset_import();
  op->set_domain("");
  op->set_version(opset);
  impl_->graph = impl_->model.mutable_graph();
  impl_->graph->set_name("lightDenseYOLO");
  // Batch, height and width are symbolic: the network is fully convolutional
  // and the tracker feeds it crops of several sizes (onnxruntime refuses
  // any size but a fixed one).
  set_shape(impl_->graph->add_input(), input_name(), {"batch", 3, "height", "width"});
}

OnnxGraphBuilder::~OnnxGraphBuilder() = default;

std::string OnnxGraphBuilder::conv(const std::string& name, const std::string& input, const std::vector<float>& weight,
                                   const std::array<int64_t, 4>& shape, const std::vector<float>& bias, int stride,
                                   int pad, int group) {
  impl_->initializer(name + ".weight", weight, {shape[0], shape[1], shape[2], shape[3]});
  std::vector<std::string> inputs = {input, name + ".weight"};
  if (!bias.empty()) {
    impl_->initializer(name + ".bias", bias, {shape[0]});
    inputs.push_back(name + ".bias");
  }
  onnx::NodeProto* n = impl_->node("Conv", name, inputs);
  set_ints(n, "kernel_shape", {shape[2], shape[3]});  // OpenCV 4.6 requires it
  set_ints(n, "strides", {stride, stride});
  set_ints(n, "pads", {pad, pad, pad, pad});
  set_ints(n, "dilations", {1, 1});
  set_int(n, "group", group);
  return name;
}

std::string OnnxGraphBuilder::batch_norm(const std::string& name, const std::string& input,
                                         const std::vector<float>& scale, const std::vector<float>& shift,
                                         const std::vector<float>& mean, const std::vector<float>& variance,
                                         double epsilon) {
  const int64_t c = static_cast<int64_t>(scale.size());
  impl_->initializer(name + ".scale", scale, {c});
  impl_->initializer(name + ".shift", shift, {c});
  impl_->initializer(name + ".mean", mean, {c});
  impl_->initializer(name + ".var", variance, {c});
  onnx::NodeProto* n = impl_->node("BatchNormalization", name,
                                   {input, name + ".scale", name + ".shift", name + ".mean", name + ".var"});
  set_float(n, "epsilon", static_cast<float>(epsilon));
  return name;
}

std::string OnnxGraphBuilder::relu(const std::string& name, const std::string& input) {
  impl_->node("Relu", name, {input});
  return name;
}

std::string OnnxGraphBuilder::max_pool(const std::string& name, const std::string& input, int kernel, int stride) {
  onnx::NodeProto* n = impl_->node("MaxPool", name, {input});
  set_ints(n, "kernel_shape", {kernel, kernel});
  set_ints(n, "strides", {stride, stride});
  return name;
}

std::string OnnxGraphBuilder::avg_pool(const std::string& name, const std::string& input, int kernel, int stride) {
  onnx::NodeProto* n = impl_->node("AveragePool", name, {input});
  set_ints(n, "kernel_shape", {kernel, kernel});
  set_ints(n, "strides", {stride, stride});
  return name;
}

std::string OnnxGraphBuilder::concat(const std::string& name, const std::vector<std::string>& inputs) {
  onnx::NodeProto* n = impl_->node("Concat", name, inputs);
  set_int(n, "axis", 1);
  return name;
}

std::string OnnxGraphBuilder::space_to_depth(const std::string& name, const std::string& input, int channels,
                                             int factor) {
  const int64_t f2 = static_cast<int64_t>(factor) * factor;
  std::vector<float> weight(static_cast<size_t>(channels) * f2 * f2, 0.0f);
  // Output channel c * f^2 + k takes pixel k = dy * f + dx of its block.
  for (int64_t c = 0; c < channels; ++c)
    for (int64_t k = 0; k < f2; ++k) weight[((c * f2 + k) * f2) + k] = 1.0f;
  return conv(name, input, weight, {channels * f2, 1, factor, factor}, {}, factor, 0, channels);
}

void OnnxGraphBuilder::write(const std::string& path, const std::string& output, int output_channels,
                             const std::vector<std::pair<std::string, std::string>>& metadata) {
  set_shape(impl_->graph->add_output(), output, {"batch", output_channels, "grid_height", "grid_width"});
  for (const auto& [key, value] : metadata) {
    auto* entry = impl_->model.add_metadata_props();
    entry->set_key(key);
    entry->set_value(value);
  }
  try {
    onnx::checker::check_model(impl_->model);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": the exported graph fails onnx::checker: " + e.what());
  }
  std::string bytes;
  if (!impl_->model.SerializeToString(&bytes)) throw std::runtime_error(path + ": cannot serialise the ONNX model");
  annotations::write_text_atomically(path, bytes);
}

}  // namespace ldy::training
