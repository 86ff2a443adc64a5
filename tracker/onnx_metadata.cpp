#include "tracker/onnx_metadata.h"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace ldy::tracker {

namespace {

// ModelProto field numbers (onnx.proto).
constexpr int kIrVersion = 1;
constexpr int kGraph = 7;
constexpr int kMetadataProps = 14;

class WireReader {
 public:
  WireReader(const std::string& data, size_t begin, size_t end, const std::string& path)
      : data_(data), at_(begin), end_(end), path_(path) {}

  bool done() const { return at_ >= end_; }
  size_t offset() const { return at_; }

  uint64_t varint() {
    uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at_ >= end_) fail("truncated varint");
      const uint8_t byte = static_cast<uint8_t>(data_[at_++]);
      value |= static_cast<uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return value;
    }
    fail("varint longer than 10 bytes");
  }

  // Returns [begin, end) of a length-delimited field's payload and skips it.
  std::pair<size_t, size_t> bytes() {
    const uint64_t length = varint();
    if (length > end_ - at_) fail("field runs past the end of the file (truncated?)");
    const size_t begin = at_;
    at_ += length;
    return {begin, at_};
  }

  void skip(int wire_type) {
    switch (wire_type) {
      case 0: varint(); break;
      case 1: advance(8); break;
      case 2: bytes(); break;
      case 5: advance(4); break;
      default: fail("unknown protobuf wire type " + std::to_string(wire_type));
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": not a valid ONNX file: " + what + " at byte " + std::to_string(at_));
  }

 private:
  void advance(size_t n) {
    if (n > end_ - at_) fail("truncated fixed-width field");
    at_ += n;
  }
  const std::string& data_;
  size_t at_, end_;
  const std::string& path_;
};

}  // namespace

OnnxSummary read_onnx_summary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the model file");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.empty()) throw std::runtime_error(path + ": the model file is empty");
  OnnxSummary summary;
  WireReader reader(data, 0, data.size(), path);
  while (!reader.done()) {
    const uint64_t key = reader.varint();
    const int field = static_cast<int>(key >> 3), wire_type = static_cast<int>(key & 7);
    if (field == 0) reader.fail("field number 0");
    if (field == kIrVersion && wire_type == 0) {
      summary.ir_version = static_cast<long long>(reader.varint());
    } else if (field == kGraph && wire_type == 2) {
      reader.bytes();
      summary.has_graph = true;
    } else if (field == kMetadataProps && wire_type == 2) {
      const auto [begin, end] = reader.bytes();
      WireReader entry(data, begin, end, path);
      std::string k, v;
      while (!entry.done()) {
        const uint64_t entry_key = entry.varint();
        const int entry_field = static_cast<int>(entry_key >> 3), entry_type = static_cast<int>(entry_key & 7);
        if ((entry_field == 1 || entry_field == 2) && entry_type == 2) {
          const auto [b, e] = entry.bytes();
          (entry_field == 1 ? k : v) = data.substr(b, e - b);
        } else {
          entry.skip(entry_type);
        }
      }
      summary.metadata.emplace_back(k, v);
    } else {
      reader.skip(wire_type);
    }
  }
  if (summary.ir_version <= 0) throw std::runtime_error(path + ": not a valid ONNX file: no ir_version");
  if (!summary.has_graph) throw std::runtime_error(path + ": not a valid ONNX file: no graph");
  return summary;
}

}  // namespace ldy::tracker
