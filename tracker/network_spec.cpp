#include "tracker/network_spec.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ldy::tracker {

std::vector<Anchor> yolo_v2_voc_anchors() {
  // yolo-voc.cfg, in cells of its 13 x 13 grid; the same share of the image
  // on our 20 x 20 grid.
  const double voc[5][2] = {{1.3221, 1.73145}, {3.19275, 4.00944}, {5.05587, 8.09892},
                            {9.47112, 4.84053}, {11.2364, 10.0071}};
  std::vector<Anchor> anchors;
  for (const auto& a : voc) anchors.push_back({a[0] * 20.0 / 13.0, a[1] * 20.0 / 13.0});
  return anchors;
}

void NetworkSpec::check() const {
  auto positive = [](int value, const char* field) {
    if (value <= 0) throw std::invalid_argument(std::string("network: ") + field + " must be positive");
  };
  positive(stem_channels, "stem_channels");
  positive(growth, "growth");
  positive(bottleneck_width, "bottleneck_width");
  positive(block1_layers, "block1_layers");
  positive(block2_layers, "block2_layers");
  positive(transition1_channels, "transition1_channels");
  positive(transition2_channels, "transition2_channels");
  positive(lateral_channels, "lateral_channels");
  positive(head_channels, "head_channels");
  positive(classes, "classes");
  if (block1_lateral_after < 0 || block1_lateral() > block1_layers)
    throw std::invalid_argument("network: block1_lateral_after must be in 0..block1_layers");
  if (block2_lateral_after < 0 || block2_lateral() > block2_layers)
    throw std::invalid_argument("network: block2_lateral_after must be in 0..block2_layers");
  if (anchors.empty()) throw std::invalid_argument("network: anchors must not be empty");
  for (const Anchor& a : anchors)
    if (!(a.width_cells > 0.0) || !(a.height_cells > 0.0))
      throw std::invalid_argument("network: anchors must have positive width and height");
}

namespace {

std::string format_double(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> NetworkSpec::to_metadata() const {
  std::string anchor_text;
  for (size_t i = 0; i < anchors.size(); ++i) {
    if (i) anchor_text += ";";
    anchor_text += format_double(anchors[i].width_cells) + "," + format_double(anchors[i].height_cells);
  }
  return {
      {kModelTypeKey, kModelTypeValue},
      {"ldy.stem_channels", std::to_string(stem_channels)},
      {"ldy.growth", std::to_string(growth)},
      {"ldy.bottleneck_width", std::to_string(bottleneck_width)},
      {"ldy.block1_layers", std::to_string(block1_layers)},
      {"ldy.block2_layers", std::to_string(block2_layers)},
      {"ldy.block1_lateral_after", std::to_string(block1_lateral())},
      {"ldy.block2_lateral_after", std::to_string(block2_lateral())},
      {"ldy.transition1_channels", std::to_string(transition1_channels)},
      {"ldy.transition2_channels", std::to_string(transition2_channels)},
      {"ldy.lateral_channels", std::to_string(lateral_channels)},
      {"ldy.head_channels", std::to_string(head_channels)},
      {"ldy.classes", std::to_string(classes)},
      {"ldy.anchors_cells", anchor_text},
      {"ldy.gray_input", gray_input ? "1" : "0"},
      {"ldy.stride", std::to_string(kStride)},
  };
}

std::vector<std::pair<std::string, std::string>> NetworkSpec::io_metadata() const {
  return {
      {"ldy.input_layout", "NCHW float32; H and W any multiple of 32"},
      {"ldy.input_channels", gray_input ? "gray: the mean of R, G and B, the same in all three channels"
                                        : "R, G, B"},
      {"ldy.input_scale", "x = pixel / 255 (pixels 0..255, x in [0, 1]); no mean subtracted"},
      {"ldy.output_layout", "N x " + std::to_string(output_channels()) + " x H/16 x W/16: per anchor tx, ty, tw, th, "
                            "objectness logit, then " + std::to_string(classes) + " class logit(s) (YOLO v2)"},
  };
}

NetworkSpec NetworkSpec::from_metadata(const std::vector<std::pair<std::string, std::string>>& metadata,
                                       const std::string& source) {
  std::map<std::string, std::string> values(metadata.begin(), metadata.end());
  auto type = values.find(kModelTypeKey);
  if (type == values.end() || type->second != kModelTypeValue)
    throw std::runtime_error(source + ": not a lightDenseYOLO model (metadata key '" +
                             std::string(kModelTypeKey) + "' missing or not '" + kModelTypeValue + "')");
  auto get = [&](const std::string& key) -> const std::string& {
    auto it = values.find(key);
    if (it == values.end()) throw std::runtime_error(source + ": metadata key '" + key + "' missing");
    return it->second;
  };
  auto get_int = [&](const std::string& key) {
    const std::string& text = get(key);
    size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size())
      throw std::runtime_error(source + ": metadata key '" + key + "' is not an integer: '" + text + "'");
    return value;
  };
  NetworkSpec spec;
  spec.stem_channels = get_int("ldy.stem_channels");
  spec.growth = get_int("ldy.growth");
  spec.bottleneck_width = get_int("ldy.bottleneck_width");
  spec.block1_layers = get_int("ldy.block1_layers");
  spec.block2_layers = get_int("ldy.block2_layers");
  spec.block1_lateral_after = get_int("ldy.block1_lateral_after");
  spec.block2_lateral_after = get_int("ldy.block2_lateral_after");
  spec.transition1_channels = get_int("ldy.transition1_channels");
  spec.transition2_channels = get_int("ldy.transition2_channels");
  spec.lateral_channels = get_int("ldy.lateral_channels");
  spec.head_channels = get_int("ldy.head_channels");
  spec.classes = get_int("ldy.classes");
  spec.gray_input = get_int("ldy.gray_input") != 0;
  if (get_int("ldy.stride") != kStride)
    throw std::runtime_error(source + ": metadata key 'ldy.stride' is not " + std::to_string(kStride));
  spec.anchors.clear();
  std::stringstream anchors(get("ldy.anchors_cells"));
  std::string pair;
  while (std::getline(anchors, pair, ';')) {
    Anchor anchor;
    if (std::sscanf(pair.c_str(), "%lf,%lf", &anchor.width_cells, &anchor.height_cells) != 2)
      throw std::runtime_error(source + ": metadata key 'ldy.anchors_cells' has a bad entry '" + pair + "'");
    spec.anchors.push_back(anchor);
  }
  try {
    spec.check();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
  return spec;
}

}  // namespace ldy::tracker
