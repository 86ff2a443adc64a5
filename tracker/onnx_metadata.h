// Reads the metadata_props of an ONNX file (a protobuf ModelProto) without
// protobuf or onnx at run time: the tracker needs only OpenCV. It walks the
// top-level wire format, so a truncated or corrupt file is reported here,
// with the byte offset, before OpenCV's importer sees it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ldy::tracker {

struct OnnxSummary {
  long long ir_version = 0;
  bool has_graph = false;
  std::vector<std::pair<std::string, std::string>> metadata;
};

// Throws std::runtime_error naming the file (and the byte offset of a defect).
OnnxSummary read_onnx_summary(const std::string& path);

}  // namespace ldy::tracker
