// The ONNX wire-format reader that checks a model before OpenCV sees it.
#include "fuzz/fuzz_input.h"
#include "tracker/onnx_metadata.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "model.onnx");
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::tracker::read_onnx_summary(path); }, path);
  return 0;
}
